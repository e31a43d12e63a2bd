#pragma once

#include <optional>
#include <string>

#include <visualization_msgs/MarkerArray.h>

#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem::node
{
/// Checks bond parameters against the paper's ranges; returns the one-line reason of the first
/// bad field ("strength_pa: 2e+10 is outside [1000, 1e+09]"), or nothing when all are valid.
std::optional<std::string> checkBondParams(const BondParams& params);

/// rviz markers of the world: particles as SPHERE_LIST binned by radius, bonds as LINE_LIST
/// (green intact, yellow softening; broken bonds red where they were), the geometry as cylinders.
visualization_msgs::MarkerArray worldMarkers(const World& world, const ros::Time& stamp, const std::string& frame,
                                             int radius_bins = 5);
}  // namespace ice_ridge_dem::node

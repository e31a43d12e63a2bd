#pragma once

#include <string>
#include <vector>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "ice_ridge_dem/engine/world.h"
#include "section.h"

/// rviz markers of the node's world: pure functions of the world, tested without a master
/// (test/node/test_conversions.cpp).
namespace ice_ridge_dem::node
{
/// rviz markers of the whole world (~markers, the full 3-D view): the blocks as SPHERE_LISTs
/// binned by radius (namespace "particles"), the bonds as three LINE_LISTs ("bonds": green
/// intact, yellow softening, red broken where they broke, `broken` from appendBreakPlaces), the
/// geometry ("geometry") clipped to the domain: the consolidated layer as the ring it is, with
/// its hole, the indenter as a disk in it, the domain wall as an outline. A solid vertical cylinder
/// (the indenter, the structure of a structure run) is drawn where its axis is now.
visualization_msgs::MarkerArray worldMarkers(const World& world, const std::vector<BondPlace>& broken,
                                             const ros::Time& stamp, const std::string& frame, int radius_bins = 5);

/// rviz markers of the section (~section/markers, paper Figure 2 live): what lies in the slab
/// (both ends of a bond, the centre of a block): the blocks translucent ("section_blocks"), the
/// bonds as in worldMarkers ("section_bonds"), and the geometry's cut ("section_geometry"): the
/// layer either side of its hole, the indenter, the domain wall, as boxes the slab's width deep.
visualization_msgs::MarkerArray sectionMarkers(const World& world, const std::vector<BondPlace>& broken,
                                               const Section& section, const ros::Time& stamp,
                                               const std::string& frame, int radius_bins = 5);
}  // namespace ice_ridge_dem::node

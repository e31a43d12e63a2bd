#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ice_ridge_dem
{
/// Three-vector in SI units; z points up and z = 0 is the still-water level.
using Vec3 = Eigen::Vector3d;
}  // namespace ice_ridge_dem

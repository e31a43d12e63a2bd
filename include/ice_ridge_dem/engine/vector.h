#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ice_ridge_dem/engine/lane_math.h"

namespace ice_ridge_dem
{
/// Three-vector in SI units; z points up and z = 0 is the still-water level.
using Vec3 = Eigen::Vector3d;

/// A Vec3 as the laws' components (lane_math.h), and back.
inline Vec3Of<double> componentsOf(const Vec3& v)
{
  return { v.x(), v.y(), v.z() };
}
inline Vec3 vec3Of(const Vec3Of<double>& v)
{
  return Vec3(v.x, v.y, v.z);
}
}  // namespace ice_ridge_dem

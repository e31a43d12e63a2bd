#include "ice_ridge_dem/engine/walls.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ice_ridge_dem
{
double domainRadiusM(const std::vector<WallSpec>& walls)
{
  double radius_m = std::numeric_limits<double>::infinity();
  for (const WallSpec& wall : walls)
    if (wall.type == WallType::Cylinder && wall.inside)
      radius_m = std::min(radius_m, wall.radius_m);
  return radius_m;
}

WallProximity wallProximity(const WallSpec& wall, const Vec3& offset_m, const Vec3& centre_m)
{
  WallProximity out;
  const Vec3 rel = centre_m - (wall.point_m + offset_m);
  switch (wall.type)
  {
    case WallType::Plane:
      out.distance_m = rel.dot(wall.axis);
      out.normal = wall.axis;
      break;
    case WallType::Cylinder:
    {
      const Vec3 radial = rel - rel.dot(wall.axis) * wall.axis;
      const double rho = radial.norm();
      // On the axis any radial direction is as good; pick one orthogonal to the axis.
      const Vec3 outward = rho > 0.0 ? Vec3(radial / rho) : wall.axis.unitOrthogonal();
      out.distance_m = wall.inside ? wall.radius_m - rho : rho - wall.radius_m;
      out.normal = wall.inside ? Vec3(-outward) : outward;
      break;
    }
    case WallType::Ring:
    {
      // In the half-plane (rho, z) through the axis the ring is the rectangle
      // [inner, outer] x [bottom, top]: closest point by clamping, or the nearest face inside.
      const double z = rel.dot(wall.axis);
      const Vec3 radial = rel - z * wall.axis;
      const double rho = radial.norm();
      const Vec3 outward = rho > 0.0 ? Vec3(radial / rho) : wall.axis.unitOrthogonal();
      const double c_rho = std::clamp(rho, wall.inner_radius_m, wall.radius_m);
      const double c_z = std::clamp(z, wall.bottom_m, wall.top_m);
      const double d_rho = rho - c_rho, d_z = z - c_z;
      if (d_rho != 0.0 || d_z != 0.0)
      {
        out.distance_m = std::hypot(d_rho, d_z);
        out.normal = (d_rho * outward + d_z * wall.axis) / out.distance_m;
        break;
      }
      // Inside the solid: leave through the nearest face (distance negative).
      double depth = z - wall.bottom_m;
      out.normal = -wall.axis;
      if (wall.top_m - z < depth)
      {
        depth = wall.top_m - z;
        out.normal = wall.axis;
      }
      if (wall.radius_m - rho < depth)
      {
        depth = wall.radius_m - rho;
        out.normal = outward;
      }
      if (wall.inner_radius_m > 0.0 && rho - wall.inner_radius_m < depth)
      {
        depth = rho - wall.inner_radius_m;
        out.normal = -outward;
      }
      out.distance_m = -depth;
      break;
    }
  }
  return out;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/engine/walls.h"

#include <cmath>

namespace ice_ridge_dem
{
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
  }
  return out;
}
}  // namespace ice_ridge_dem

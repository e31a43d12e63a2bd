#include "ice_ridge_dem/engine/velocity_schedule.h"

namespace ice_ridge_dem
{
Vec3 VelocitySchedule::velocityAt(double time_s) const
{
  if (segments.empty())
    return initial_mps;
  for (const Segment& segment : segments)
    if (time_s < segment.until_s)
      return segment.velocity_mps;
  return Vec3::Zero();
}
}  // namespace ice_ridge_dem

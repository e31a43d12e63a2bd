#pragma once

#include <vector>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Prescribed velocity of a kinematic body: `initial_mps` when there are no segments; otherwise
/// piecewise constant, segment k holding until its `until_s`, and at rest after the last one.
struct VelocitySchedule
{
  struct Segment
  {
    double until_s = 0.0;
    Vec3 velocity_mps = Vec3::Zero();
  };
  Vec3 initial_mps = Vec3::Zero();
  std::vector<Segment> segments;  ///< strictly increasing until_s

  Vec3 velocityAt(double time_s) const;
};
}  // namespace ice_ridge_dem

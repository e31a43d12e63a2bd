#pragma once

#include <cmath>
#include <vector>

#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem::node
{
/// A hand-made keel for the node's tests: `count` blocks of radius `radius_m` on a ring of radius
/// `ring_m` about the indenter axis, touching the layer's underside (bonded to it), apart from
/// each other; with `under_indenter`, one more on the axis, pushed down by the indenter.
inline std::vector<ParticleSpec> ringOfBlocks(const PunchSpec& spec, int count, double ring_m, double radius_m,
                                              bool under_indenter = false)
{
  const double z = layerUndersideZM(spec) - radius_m;
  std::vector<ParticleSpec> blocks;
  for (int k = 0; k < count; ++k)
  {
    ParticleSpec p;
    p.id = k;
    p.radius_m = radius_m;
    const double a = 2.0 * kPi * k / count;
    p.position_m = Vec3(ring_m * std::cos(a), ring_m * std::sin(a), z);
    blocks.push_back(p);
  }
  if (under_indenter)
  {
    ParticleSpec p;
    p.id = count;
    p.radius_m = radius_m;
    p.position_m = Vec3(0.0, 0.0, z);
    blocks.push_back(p);
  }
  return blocks;
}
}  // namespace ice_ridge_dem::node

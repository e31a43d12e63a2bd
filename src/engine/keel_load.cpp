#include "ice_ridge_dem/engine/keel_load.h"

#include <cmath>

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
KeelLoad dolgopolovKeelLoad(const KeelLoadInputs& in)
{
  KeelLoad out;
  out.passive_factor = std::tan(kPi / 4.0 + 0.5 * in.friction_angle_deg * kPi / 180.0);
  out.effective_buoyancy_npm3 = (1.0 - in.porosity) * (in.water_density_kgpm3 - in.ice_density_kgpm3) * in.gravity_mps2;
  const double h = in.keel_thickness_m, w = in.width_m, mu = out.passive_factor;
  if (h <= 0.0 || w <= 0.0)
    return out;
  out.load_n = mu * h * w * (0.5 * h * mu * out.effective_buoyancy_npm3 + 2.0 * in.cohesion_pa) * (1.0 + h / (6.0 * w));
  return out;
}
}  // namespace ice_ridge_dem

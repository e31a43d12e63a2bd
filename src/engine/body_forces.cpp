#include "ice_ridge_dem/engine/body_forces.h"

#include <algorithm>

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
double buoyancyPotentialJ(const Water& water, double gravity_mps2, double centre_z_m, double radius_m)
{
  // Integral of V_s(h) dh = pi (R h^3 / 3 - h^4 / 12) up to h = 2R; beyond it V_s = V.
  const double unclamped = water.level_m - (centre_z_m - radius_m);
  const double h = std::clamp(unclamped, 0.0, 2.0 * radius_m);
  double integral = kPi * (radius_m * h * h * h / 3.0 - h * h * h * h / 12.0);
  if (unclamped > 2.0 * radius_m)
    integral += 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m * (unclamped - 2.0 * radius_m);
  return water.density_kgpm3 * gravity_mps2 * integral;
}

Vec3 dragForceN(const Water& water, double centre_z_m, double radius_m, const Vec3& velocity_mps)
{
  if (water.drag_coefficient == 0.0)
    return Vec3::Zero();
  return quadraticDragN(water, radius_m, submergedFraction(water, centre_z_m, radius_m), velocity_mps);
}

Vec3 dragTorqueNm(const Water& water, double centre_z_m, double radius_m, const Vec3& angular_velocity_radps)
{
  if (water.drag_coefficient == 0.0)
    return Vec3::Zero();
  return rotationalDragNm(water, radius_m, submergedFraction(water, centre_z_m, radius_m), angular_velocity_radps);
}
}  // namespace ice_ridge_dem

#pragma once

#include <algorithm>

#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Still water: a horizontal free surface with optional quadratic drag on submerged spheres.
struct Water
{
  double level_m = 0.0;
  double density_kgpm3 = 1028.0;
  double drag_coefficient = 0.0;  ///< C_d; 0 disables drag (the paper names only buoyancy)
};

// The first three run for every particle in every step: inline.
/// Submerged depth h = clamp(z_w - (z_c - R), 0, 2R) of a sphere, m.
inline double submergedDepthM(double water_level_m, double centre_z_m, double radius_m)
{
  return std::clamp(water_level_m - (centre_z_m - radius_m), 0.0, 2.0 * radius_m);
}
/// Spherical-cap volume pi h^2 (3R - h) / 3, m^3.
inline double sphericalCapVolumeM3(double radius_m, double depth_m)
{
  return kPi * depth_m * depth_m * (3.0 * radius_m - depth_m) / 3.0;
}
/// Buoyancy rho_w g V_s (upward, acting at the centre: no torque), N. `gravity_mps2` > 0.
inline double buoyancyForceN(const Water& water, double gravity_mps2, double centre_z_m, double radius_m)
{
  const double depth = submergedDepthM(water.level_m, centre_z_m, radius_m);
  return water.density_kgpm3 * gravity_mps2 * sphericalCapVolumeM3(radius_m, depth);
}
/// Potential of the buoyancy force, rho_w g * integral of V_s dh, so that F_b = -dU/dz, J.
double buoyancyPotentialJ(const Water& water, double gravity_mps2, double centre_z_m, double radius_m);
/// The drag law, once: quadratic drag -1/2 rho_w C_d (pi R^2 f) |v| v on a body of radius R
/// whose fraction f = V_s/V is under water, N.
Vec3 quadraticDragN(const Water& water, double radius_m, double wet_fraction, const Vec3& velocity_mps);
/// Its rotational analogue -1/2 rho_w C_d f R^5 |omega| omega, N m (a documented choice).
Vec3 rotationalDragNm(const Water& water, double radius_m, double wet_fraction, const Vec3& angular_velocity_radps);
/// quadraticDragN on a sphere, f from its submerged cap, N.
Vec3 dragForceN(const Water& water, double centre_z_m, double radius_m, const Vec3& velocity_mps);
/// rotationalDragNm on a sphere, f from its submerged cap, N m.
Vec3 dragTorqueNm(const Water& water, double centre_z_m, double radius_m, const Vec3& angular_velocity_radps);
}  // namespace ice_ridge_dem

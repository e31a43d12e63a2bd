#pragma once

#include <algorithm>
#include <cmath>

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

// The laws the step runs for every particle are inline.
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
/// The wet fraction f = V_s / V of a sphere, from its submerged cap.
inline double submergedFraction(const Water& water, double centre_z_m, double radius_m)
{
  const double depth = submergedDepthM(water.level_m, centre_z_m, radius_m);
  return sphericalCapVolumeM3(radius_m, depth) / (4.0 / 3.0 * kPi * radius_m * radius_m * radius_m);
}
/// The drag law, once: quadratic drag -1/2 rho_w C_d (pi R^2 f) |v| v on a body of radius R
/// whose fraction f = V_s/V is under water, N.
inline Vec3 quadraticDragN(const Water& water, double radius_m, double wet_fraction, const Vec3& velocity_mps)
{
  const double area = kPi * radius_m * radius_m * wet_fraction;
  return (-0.5 * water.density_kgpm3 * water.drag_coefficient * area * velocity_mps.norm()) * velocity_mps;
}
/// Its rotational analogue -1/2 rho_w C_d f R^5 |omega| omega, N m (a documented choice), with
/// R^5 given: the step keeps it per particle, since std::pow costs more than the rest of the law.
inline Vec3 rotationalDragOfFifthPowerNm(const Water& water, double radius_pow5_m5, double wet_fraction,
                                         const Vec3& angular_velocity_radps)
{
  return (-0.5 * water.density_kgpm3 * water.drag_coefficient * wet_fraction * radius_pow5_m5 *
          angular_velocity_radps.norm()) *
         angular_velocity_radps;
}
/// The same law with R^5 formed here.
inline Vec3 rotationalDragNm(const Water& water, double radius_m, double wet_fraction, const Vec3& angular_velocity_radps)
{
  return rotationalDragOfFifthPowerNm(water, std::pow(radius_m, 5), wet_fraction, angular_velocity_radps);
}
/// quadraticDragN on a sphere, f from its submerged cap, N.
Vec3 dragForceN(const Water& water, double centre_z_m, double radius_m, const Vec3& velocity_mps);
/// rotationalDragNm on a sphere, f from its submerged cap, N m.
Vec3 dragTorqueNm(const Water& water, double centre_z_m, double radius_m, const Vec3& angular_velocity_radps);
/// Both on one sphere, of one wet fraction, with R^5 given (rotationalDragOfFifthPowerNm): what
/// the step's body loads use (water.drag_coefficient > 0).
struct SphereDrag
{
  Vec3 force_n, torque_nm;
};
inline SphereDrag sphereDrag(const Water& water, double centre_z_m, double radius_m, double radius_pow5_m5,
                             const Vec3& velocity_mps, const Vec3& angular_velocity_radps)
{
  const double fraction = submergedFraction(water, centre_z_m, radius_m);
  return { quadraticDragN(water, radius_m, fraction, velocity_mps),
           rotationalDragOfFifthPowerNm(water, radius_pow5_m5, fraction, angular_velocity_radps) };
}
}  // namespace ice_ridge_dem

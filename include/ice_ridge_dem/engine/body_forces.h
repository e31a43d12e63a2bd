#pragma once

#include <algorithm>
#include <cmath>

#include "ice_ridge_dem/engine/lane_math.h"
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

// The laws the step runs for every particle are inline, each one template over `Real` (lane_math.h):
// the scalar callers instantiate it with a double, and so does the step's body-load pass on its
// SIMD lanes (step_integration.cpp).
/// Submerged depth h = clamp(z_w - (z_c - R), 0, 2R) of a sphere, m (std::clamp's comparisons,
/// as selects).
template <typename Real>
inline Real submergedDepthM(double water_level_m, Real centre_z_m, Real radius_m)
{
  const Real depth = water_level_m - (centre_z_m - radius_m), full = 2.0 * radius_m;
  return select(depth < 0.0, Real(0.0), select(full < depth, full, depth));
}
/// Spherical-cap volume pi h^2 (3R - h) / 3, m^3.
template <typename Real>
inline Real sphericalCapVolumeM3(Real radius_m, Real depth_m)
{
  return kPi * depth_m * depth_m * (3.0 * radius_m - depth_m) / 3.0;
}
/// Buoyancy rho_w g V_s (upward, acting at the centre: no torque), N. `gravity_mps2` > 0.
template <typename Real>
inline Real buoyancyForceN(const Water& water, double gravity_mps2, Real centre_z_m, Real radius_m)
{
  const Real depth = submergedDepthM(water.level_m, centre_z_m, radius_m);
  return water.density_kgpm3 * gravity_mps2 * sphericalCapVolumeM3(radius_m, depth);
}
/// Potential of the buoyancy force, rho_w g * integral of V_s dh, so that F_b = -dU/dz, J.
double buoyancyPotentialJ(const Water& water, double gravity_mps2, double centre_z_m, double radius_m);
/// The wet fraction f = V_s / V of a sphere, from its submerged cap.
template <typename Real>
inline Real submergedFraction(const Water& water, Real centre_z_m, Real radius_m)
{
  const Real depth = submergedDepthM(water.level_m, centre_z_m, radius_m);
  return sphericalCapVolumeM3(radius_m, depth) / (4.0 / 3.0 * kPi * radius_m * radius_m * radius_m);
}
/// The drag law, once: quadratic drag -1/2 rho_w C_d (pi R^2 f) |v| v on a body of radius R
/// whose fraction f = V_s/V is under water, N.
template <typename Real>
inline Vec3Of<Real> quadraticDragN(const Water& water, Real radius_m, Real wet_fraction, Vec3Of<Real> velocity_mps)
{
  using std::sqrt;
  const Real area = kPi * radius_m * radius_m * wet_fraction;
  const Real k = -0.5 * water.density_kgpm3 * water.drag_coefficient * area * sqrt(dot(velocity_mps, velocity_mps));
  return { k * velocity_mps.x, k * velocity_mps.y, k * velocity_mps.z };
}
inline Vec3 quadraticDragN(const Water& water, double radius_m, double wet_fraction, const Vec3& velocity_mps)
{
  return vec3Of(quadraticDragN(water, radius_m, wet_fraction, componentsOf(velocity_mps)));
}
/// Its rotational analogue -1/2 rho_w C_d f R^5 |omega| omega, N m (a documented choice), with
/// R^5 given: the step keeps it per particle, since std::pow costs more than the rest of the law.
template <typename Real>
inline Vec3Of<Real> rotationalDragOfFifthPowerNm(const Water& water, Real radius_pow5_m5, Real wet_fraction,
                                                 Vec3Of<Real> angular_velocity_radps)
{
  using std::sqrt;
  const Vec3Of<Real>& w = angular_velocity_radps;
  const Real k = -0.5 * water.density_kgpm3 * water.drag_coefficient * wet_fraction * radius_pow5_m5 * sqrt(dot(w, w));
  return { k * w.x, k * w.y, k * w.z };
}
inline Vec3 rotationalDragOfFifthPowerNm(const Water& water, double radius_pow5_m5, double wet_fraction,
                                         const Vec3& angular_velocity_radps)
{
  return vec3Of(rotationalDragOfFifthPowerNm(water, radius_pow5_m5, wet_fraction, componentsOf(angular_velocity_radps)));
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
template <typename Real>
struct SphereDragOf
{
  Vec3Of<Real> force_n, torque_nm;
};
template <typename Real>
inline SphereDragOf<Real> sphereDrag(const Water& water, Real centre_z_m, Real radius_m, Real radius_pow5_m5,
                                     Vec3Of<Real> velocity_mps, Vec3Of<Real> angular_velocity_radps)
{
  const Real fraction = submergedFraction(water, centre_z_m, radius_m);
  return { quadraticDragN(water, radius_m, fraction, velocity_mps),
           rotationalDragOfFifthPowerNm(water, radius_pow5_m5, fraction, angular_velocity_radps) };
}
struct SphereDrag
{
  Vec3 force_n, torque_nm;
};
inline SphereDrag sphereDrag(const Water& water, double centre_z_m, double radius_m, double radius_pow5_m5,
                             const Vec3& velocity_mps, const Vec3& angular_velocity_radps)
{
  const SphereDragOf<double> drag = sphereDrag(water, centre_z_m, radius_m, radius_pow5_m5,
                                               componentsOf(velocity_mps), componentsOf(angular_velocity_radps));
  return { vec3Of(drag.force_n), vec3Of(drag.torque_nm) };
}
}  // namespace ice_ridge_dem

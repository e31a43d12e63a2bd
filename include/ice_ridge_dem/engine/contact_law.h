#pragma once

#include <algorithm>
#include <cmath>

#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Hertz-Mindlin (no slip) contact law, as documented by EDEM and implemented by LIGGGHTS
/// (normal_model_hertz.h, tangential_model_history.h). Every function is pure; the contact
/// loops in World call hertzMindlinContact() and nothing else of the law.

/// Parameters of one material pair, computed once at setup.
struct HertzMindlinParams
{
  double youngs_modulus_eff_pa = 0.0;  ///< E*
  double shear_modulus_eff_pa = 0.0;   ///< G*
  double damping_factor = 0.0;         ///< -2 sqrt(5/6) beta_e, >= 0
  double friction = 0.0;               ///< mu_s
  double rolling_friction = 0.0;       ///< mu_r
  bool clamp_normal_force = false;     ///< true: the total normal force is never attractive
  double tangential_damping_ratio = 0.0;  ///< c_t / c_n = sqrt(S_t / S_n) = sqrt(4 G* / E*)
};

/// E*: 1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b. An infinite modulus contributes nothing.
double effectiveYoungsModulusPa(const Material& a, const Material& b);
/// G*: 1/G* = 2 (2 - nu_a)(1 + nu_a)/E_a + 2 (2 - nu_b)(1 + nu_b)/E_b (LIGGGHTS global_properties).
double effectiveShearModulusPa(const Material& a, const Material& b);
/// R* = (1/R_i + 1/R_j)^-1.
double effectiveRadiusM(double radius_i_m, double radius_j_m);
/// m* = (1/m_i + 1/m_j)^-1.
double effectiveMassKg(double mass_i_kg, double mass_j_kg);
/// beta_e = ln(e) / sqrt(ln(e)^2 + pi^2); zero for e = 1.
double dampingRatio(double restitution);

/// Interaction of `particle` with `other`: moduli from both, restitution and friction
/// coefficients from `other` (for particle pairs both are the same material).
HertzMindlinParams makeHertzMindlinParams(const Material& particle, const Material& other,
                                          bool clamp_normal_force);

/// F_n = 4/3 E* sqrt(R*) delta^1.5, N.
double hertzNormalForceN(double youngs_modulus_eff_pa, double radius_eff_m, double overlap_m);
/// S_n = 2 E* sqrt(R* delta), N/m.
double hertzNormalStiffnessNpm(double youngs_modulus_eff_pa, double radius_eff_m, double overlap_m);
/// S_t = 8 G* sqrt(R* delta), N/m.
double mindlinTangentialStiffnessNpm(double shear_modulus_eff_pa, double radius_eff_m, double overlap_m);
/// c = -2 sqrt(5/6) beta_e sqrt(S m*), N s/m.
double dampingCoefficientNspm(double damping_factor, double stiffness_npm, double mass_eff_kg);
/// Elastic energy stored in a Hertz contact: 2/5 F_n delta, J.
inline double hertzElasticEnergyJ(double normal_force_n, double overlap_m)
{
  return 0.4 * normal_force_n * overlap_m;
}

/// Rotates a tangential history rigidly into the plane normal to `normal`, keeping its magnitude.
inline Vec3 rotateIntoTangentPlane(const Vec3& history_m, const Vec3& normal);

/// EDEM type A rolling friction of one contact on one particle is -mu_r F_n r omega/|omega|
/// (F_n elastic, r the centre-to-contact distance). All contacts of a particle push along the
/// same -omega/|omega|, so the loops sum the magnitudes mu_r F_n r ...
inline double rollingResistanceNm(double rolling_friction, double elastic_normal_force_n, double lever_arm_m)
{
  return elastic_normal_force_n > 0.0 ? rolling_friction * elastic_normal_force_n * lever_arm_m : 0.0;
}
/// ... and this gives the particle's torque from the sum: -M omega/|omega|, limited so that it
/// cannot reverse omega within one step (anti-chatter guard: |tau| dt / I <= |omega|).
inline Vec3 rollingFrictionTorqueNm(double resistance_nm, const Vec3& angular_velocity_radps,
                                    double spin_stop_nms)
{
  const double omega_sq = angular_velocity_radps.squaredNorm();
  if (omega_sq == 0.0 || resistance_nm <= 0.0)
    return Vec3::Zero();
  // min(M, I |omega| / dt) / |omega| with one square root and one division on the chain.
  const double inverse_omega = 1.0 / std::sqrt(omega_sq);
  return -std::min(resistance_nm * inverse_omega, spin_stop_nms) * angular_velocity_radps;
}
/// The same with I / dt (the torque per rad/s that stops a spin within one step, `spin_stop_nms`
/// above, which the step keeps per particle) formed here.
inline Vec3 rollingFrictionTorqueNm(double resistance_nm, const Vec3& angular_velocity_radps, double inertia_kgm2,
                                    double time_step_s)
{
  return rollingFrictionTorqueNm(resistance_nm, angular_velocity_radps, inertia_kgm2 / time_step_s);
}

/// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766), s.
double rayleighTimeStepS(double radius_m, const Material& material);

/// Kinematics of one contact as the contact loops see it.
struct ContactInput
{
  Vec3 normal;                  ///< unit normal from j (or the wall) to i
  double overlap_m = 0.0;       ///< delta_n > 0
  Vec3 relative_velocity_mps;   ///< velocity of i relative to j at the contact point
  double radius_eff_m = 0.0;    ///< R*
  double mass_eff_kg = 0.0;     ///< m*
};

/// Result of one contact evaluation; forces act on i (j receives the opposite).
struct ContactOutput
{
  double normal_force_n = 0.0;          ///< F_N, elastic plus damping, along normal
  double elastic_normal_force_n = 0.0;  ///< F_n, used by rolling friction
  Vec3 tangential_force_n = Vec3::Zero();
  double elastic_energy_j = 0.0;        ///< normal plus tangential spring energy
  double damping_power_w = 0.0;         ///< dissipated by the viscous dampers, >= 0
  double friction_power_w = 0.0;        ///< dissipated by Coulomb sliding, >= 0
  bool sliding = false;
};

/// Evaluates the Hertz-Mindlin (no slip) law for one contact and advances the tangential history
/// (total form: rotated into the tangent plane, then incremented by v_t dt, capped by Coulomb).
[[gnu::always_inline]] inline ContactOutput hertzMindlinContact(const HertzMindlinParams& params, const ContactInput& input,
                                         Vec3& tangential_history_m, double time_step_s);

// The two functions of the contact loops are defined here so that they inline into them.
inline Vec3 rotateIntoTangentPlane(const Vec3& history_m, const Vec3& normal)
{
  const double magnitude_sq = history_m.squaredNorm();
  if (magnitude_sq == 0.0)
    return history_m;
  const Vec3 projected = history_m - history_m.dot(normal) * normal;
  const double projected_sq = projected.squaredNorm();
  if (projected_sq == 0.0)
    return Vec3::Zero();
  return projected * std::sqrt(magnitude_sq / projected_sq);
}

[[gnu::always_inline]] inline ContactOutput hertzMindlinContact(const HertzMindlinParams& params, const ContactInput& input,
                                  Vec3& tangential_history_m, double time_step_s)
{
  ContactOutput out;
  const double delta = input.overlap_m;
  const double sqrt_r_delta = std::sqrt(input.radius_eff_m * delta);
  const double s_n = 2.0 * params.youngs_modulus_eff_pa * sqrt_r_delta;
  const double s_t = 8.0 * params.shear_modulus_eff_pa * sqrt_r_delta;
  const double c_n = params.damping_factor * std::sqrt(s_n * input.mass_eff_kg);
  const double c_t = c_n * params.tangential_damping_ratio;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)

  const double v_n = input.relative_velocity_mps.dot(input.normal);
  const Vec3 v_t = input.relative_velocity_mps - v_n * input.normal;

  out.elastic_normal_force_n = (2.0 / 3.0) * s_n * delta;  // = 4/3 E* sqrt(R*) delta^1.5
  out.normal_force_n = out.elastic_normal_force_n - c_n * v_n;
  double damping_power = c_n * v_n * v_n;
  if (params.clamp_normal_force && out.normal_force_n < 0.0)
  {
    out.normal_force_n = 0.0;
    damping_power = out.elastic_normal_force_n * v_n;  // the damper absorbs what the spring returns
  }

  tangential_history_m = rotateIntoTangentPlane(tangential_history_m, input.normal) + v_t * time_step_s;
  Vec3 f_t = -s_t * tangential_history_m;
  const double f_cap = params.friction * std::abs(out.normal_force_n);
  const double f_spring_sq = f_t.squaredNorm();
  if (f_spring_sq > f_cap * f_cap)
  {
    // Coulomb: cap the spring force, reset the history to match (-f_t / s_t, the same scale),
    // no tangential damping.
    const double to_cap = f_cap / std::sqrt(f_spring_sq);
    f_t *= to_cap;
    tangential_history_m *= to_cap;
    out.sliding = true;
    out.damping_power_w = damping_power;
    out.friction_power_w = -f_t.dot(v_t);
    out.elastic_energy_j = hertzElasticEnergyJ(out.elastic_normal_force_n, delta) + 0.5 * s_t * tangential_history_m.squaredNorm();
  }
  else
  {
    out.elastic_energy_j = hertzElasticEnergyJ(out.elastic_normal_force_n, delta) + 0.5 * s_t * tangential_history_m.squaredNorm();
    f_t -= c_t * v_t;
    out.damping_power_w = damping_power + c_t * v_t.squaredNorm();
  }
  out.tangential_force_n = f_t;
  return out;
}
}  // namespace ice_ridge_dem

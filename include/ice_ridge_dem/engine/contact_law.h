#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "ice_ridge_dem/engine/lane_math.h"
#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Hertz-Mindlin (no slip) contact law, as documented by EDEM and implemented by LIGGGHTS
/// (normal_model_hertz.h, tangential_model_history.h). Every function is pure and written once:
/// hertzMindlinLaw is the law, a template over the number type (lane_math.h) that the SIMD
/// kernels run on their lanes and hertzMindlinContact wraps for one contact in Vec3 form.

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
template <typename Real>
inline Real effectiveRadiusM(Real radius_i_m, Real radius_j_m)
{
  return radius_i_m * radius_j_m / (radius_i_m + radius_j_m);
}
/// m* = (1/m_i + 1/m_j)^-1 from the inverse masses (a kinematic body's is 0: infinitely heavy).
template <typename Real>
inline Real pairMassEffKg(Real inv_mass_i_per_kg, Real inv_mass_j_per_kg)
{
  return 1.0 / (inv_mass_i_per_kg + inv_mass_j_per_kg);
}
/// beta_e = ln(e) / sqrt(ln(e)^2 + pi^2); zero for e = 1.
double dampingRatio(double restitution);

/// Interaction of `particle` with `other`: moduli from both, restitution and friction
/// coefficients from `other` (for particle pairs both are the same material).
HertzMindlinParams makeHertzMindlinParams(const Material& particle, const Material& other,
                                          bool clamp_normal_force);

/// S_n = 2 E* sqrt(R* delta), N/m.
template <typename Real>
inline Real hertzNormalStiffnessNpm(double youngs_modulus_eff_pa, Real radius_eff_m, Real overlap_m)
{
  using std::sqrt;
  return 2.0 * youngs_modulus_eff_pa * sqrt(radius_eff_m * overlap_m);
}
/// S_t = 8 G* sqrt(R* delta), N/m.
template <typename Real>
inline Real mindlinTangentialStiffnessNpm(double shear_modulus_eff_pa, Real radius_eff_m, Real overlap_m)
{
  using std::sqrt;
  return 8.0 * shear_modulus_eff_pa * sqrt(radius_eff_m * overlap_m);
}
/// F_n = 2/3 S_n delta = 4/3 E* sqrt(R*) delta^1.5, N (elastic; the law forms it from S_n).
template <typename Real>
inline Real hertzNormalForceFromStiffnessN(Real normal_stiffness_npm, Real overlap_m)
{
  return (2.0 / 3.0) * normal_stiffness_npm * overlap_m;
}
/// F_n = 4/3 E* sqrt(R*) delta^1.5, N.
inline double hertzNormalForceN(double youngs_modulus_eff_pa, double radius_eff_m, double overlap_m)
{
  return hertzNormalForceFromStiffnessN(hertzNormalStiffnessNpm(youngs_modulus_eff_pa, radius_eff_m, overlap_m),
                                        overlap_m);
}
/// c = -2 sqrt(5/6) beta_e sqrt(S m*), N s/m (`damping_factor` is -2 sqrt(5/6) beta_e).
template <typename Real>
inline Real dampingCoefficientNspm(double damping_factor, Real stiffness_npm, Real mass_eff_kg)
{
  using std::sqrt;
  return damping_factor * sqrt(stiffness_npm * mass_eff_kg);
}
/// Elastic energy stored in a Hertz contact: 2/5 F_n delta, J.
template <typename Real>
inline Real hertzElasticEnergyJ(Real normal_force_n, Real overlap_m)
{
  return 0.4 * normal_force_n * overlap_m;
}

/// EDEM type A rolling friction of one contact on one particle is -mu_r F_n r omega/|omega|
/// (F_n elastic, r the centre-to-contact distance). All contacts of a particle push along the
/// same -omega/|omega|, so the loops sum the magnitudes mu_r F_n r: this is mu_r F_n (0 unless
/// the elastic force pushes), to be multiplied by each side's lever arm ...
template <typename Real>
inline Real rollingResistancePerArmN(double rolling_friction, Real elastic_normal_force_n)
{
  return select(elastic_normal_force_n > 0.0, rolling_friction * elastic_normal_force_n, Real(0.0));
}
inline double rollingResistanceNm(double rolling_friction, double elastic_normal_force_n, double lever_arm_m)
{
  return rollingResistancePerArmN(rolling_friction, elastic_normal_force_n) * lever_arm_m;
}
/// ... and this gives the particle's torque from the sum: -M omega/|omega|, limited so that it
/// cannot reverse omega within one step (anti-chatter guard: |tau| dt / I <= |omega|).
template <typename Real>
inline Vec3Of<Real> rollingFrictionTorqueNm(Real resistance_nm, Vec3Of<Real> angular_velocity_radps, Real spin_stop_nms)
{
  using std::sqrt;
  const Real omega_sq = dot(angular_velocity_radps, angular_velocity_radps);
  // (| rather than ||: no branch, so that the body-load pass vectorises)
  const auto none = (omega_sq == 0.0) | (resistance_nm <= 0.0);
  // min(M, I |omega| / dt) / |omega| with one square root and one division on the chain (std::min's
  // comparison, as a select).
  const Real inverse_omega = 1.0 / sqrt(select(none, Real(1.0), omega_sq));
  const Real limited = resistance_nm * inverse_omega;
  const Real k = -select(spin_stop_nms < limited, spin_stop_nms, limited);
  return { select(none, Real(0.0), k * angular_velocity_radps.x), select(none, Real(0.0), k * angular_velocity_radps.y),
           select(none, Real(0.0), k * angular_velocity_radps.z) };
}
inline Vec3 rollingFrictionTorqueNm(double resistance_nm, const Vec3& angular_velocity_radps, double spin_stop_nms)
{
  return vec3Of(rollingFrictionTorqueNm(resistance_nm, componentsOf(angular_velocity_radps), spin_stop_nms));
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

/// Rotates a tangential history rigidly into the plane normal to the unit `normal`, keeping its
/// magnitude (zero when it lies along the normal).
template <typename Real>
[[gnu::always_inline]] inline Vec3Of<Real> rotateIntoTangentPlane(Vec3Of<Real> history_m,
                                                                  Vec3Of<Real> normal)
{
  using std::sqrt;
  const Real h_sq = dot(history_m, history_m);
  const Real h_n = dot(history_m, normal);
  const Vec3Of<Real> p{ history_m.x - h_n * normal.x, history_m.y - h_n * normal.y, history_m.z - h_n * normal.z };
  const Real p_sq = dot(p, p);
  const Real keep = select(p_sq > 0.0, sqrt(h_sq / select(p_sq > 0.0, p_sq, Real(1.0))), Real(0.0));
  return { p.x * keep, p.y * keep, p.z * keep };
}
inline Vec3 rotateIntoTangentPlane(const Vec3& history_m, const Vec3& normal)
{
  const Vec3Of<double> r = rotateIntoTangentPlane(Vec3Of<double>{ history_m.x(), history_m.y(), history_m.z() },
                                                  Vec3Of<double>{ normal.x(), normal.y(), normal.z() });
  return Vec3(r.x, r.y, r.z);
}

/// One contact's Hertz-Mindlin (no slip) law, the one definition every path instantiates
/// (docs/model.md section 1; LIGGGHTS normal_model_hertz.h, tangential_model_history.h): the unit
/// normal n from j to i, the overlap, the relative velocity of i at the contact point split into
/// v_n and v_t, R*, m* and the tangential history (total form: rotated into the tangent plane,
/// then incremented by v_t dt, capped by Coulomb with the history reset to match and no
/// tangential damping while sliding). Everything is zero, the history forgotten, when `touch`
/// is false.
template <typename Real, typename Mask>
struct HertzMindlinResult
{
  Real normal_force_n;          ///< F_N, elastic plus damping, along n
  Real elastic_normal_force_n;  ///< F_n, for rolling friction
  Vec3Of<Real> tangential_force_n;
  Vec3Of<Real> history_m;       ///< after this step
  Real elastic_energy_j;        ///< normal plus tangential spring energy
  Real damping_power_w;         ///< dissipated by the viscous dampers, >= 0
  Real friction_power_w;        ///< dissipated by Coulomb sliding, >= 0
  Mask sliding;                 ///< the Coulomb cap binds
};

template <typename Real, typename Mask>
[[gnu::always_inline]] inline HertzMindlinResult<Real, Mask> hertzMindlinLaw(
    const HertzMindlinParams& params, Mask touch, Real overlap_m, Vec3Of<Real> normal,
    Real normal_velocity_mps, Vec3Of<Real> tangential_velocity_mps, Real radius_eff_m,
    Real mass_eff_kg, Vec3Of<Real> history_m, double time_step_s)
{
  using std::abs;
  using std::sqrt;
  const Real zero(0.0);
  Real vn = normal_velocity_mps;
  Vec3Of<Real> vt = tangential_velocity_mps;
  const Real delta = select(touch, overlap_m, zero);
  const Real stiff_n = hertzNormalStiffnessNpm(params.youngs_modulus_eff_pa, radius_eff_m, delta);
  const Real stiff_t = mindlinTangentialStiffnessNpm(params.shear_modulus_eff_pa, radius_eff_m, delta);
  const Real c_n = dampingCoefficientNspm(params.damping_factor, stiff_n, mass_eff_kg);
  const Real c_t = c_n * params.tangential_damping_ratio;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
  const Real f_elastic = hertzNormalForceFromStiffnessN(stiff_n, delta);
  const Real f_damped = f_elastic - c_n * vn;
  // The switch as a bound: the normal force is clamped below 0, or below -inf (never).
  const double clamp_below = params.clamp_normal_force ? 0.0 : -std::numeric_limits<double>::infinity();
  const auto clamped = f_damped < clamp_below;
  const Real f_normal = select(clamped, zero, f_damped);
  // Clamped: the damper absorbs what the spring returns.
  const Real normal_damping_power = select(clamped, f_elastic * vn, c_n * vn * vn);

  const Vec3Of<Real> rotated = rotateIntoTangentPlane(history_m, normal);
  Vec3Of<Real> h{ rotated.x + vt.x * time_step_s, rotated.y + vt.y * time_step_s, rotated.z + vt.z * time_step_s };
  Vec3Of<Real> ft{ -stiff_t * h.x, -stiff_t * h.y, -stiff_t * h.z };
  const Real cap = params.friction * abs(f_normal);
  const Real ft_sq = dot(ft, ft);
  const auto sliding = ft_sq > cap * cap;
  // Sliding: the capped spring force and the history that gives it (the same scale).
  const Real to_cap = select(sliding, cap / sqrt(select(sliding, ft_sq, Real(1.0))), Real(1.0));
  ft = { ft.x * to_cap, ft.y * to_cap, ft.z * to_cap };
  h = { h.x * to_cap, h.y * to_cap, h.z * to_cap };

  HertzMindlinResult<Real, Mask> out;
  const Real elastic = hertzElasticEnergyJ(f_elastic, delta) + 0.5 * stiff_t * dot(h, h);
  const Real friction_power = select(sliding, -dot(ft, vt), zero);
  const Real damping_power = select(sliding, normal_damping_power, normal_damping_power + c_t * dot(vt, vt));
  ft = { select(sliding, ft.x, ft.x - c_t * vt.x), select(sliding, ft.y, ft.y - c_t * vt.y),
         select(sliding, ft.z, ft.z - c_t * vt.z) };
  out.normal_force_n = select(touch, f_normal, zero);
  out.elastic_normal_force_n = select(touch, f_elastic, zero);
  out.tangential_force_n = { select(touch, ft.x, zero), select(touch, ft.y, zero), select(touch, ft.z, zero) };
  out.history_m = { select(touch, h.x, zero), select(touch, h.y, zero), select(touch, h.z, zero) };
  out.elastic_energy_j = select(touch, elastic, zero);
  out.damping_power_w = select(touch, damping_power, zero);
  out.friction_power_w = select(touch, friction_power, zero);
  out.sliding = touch & sliding;
  return out;
}

/// Kinematics of one contact as the scalar contact loops see it.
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

/// hertzMindlinLaw for one touching contact in Vec3 form, advancing its tangential history.
[[gnu::always_inline]] inline ContactOutput hertzMindlinContact(const HertzMindlinParams& params,
                                                                const ContactInput& input, Vec3& tangential_history_m,
                                                                double time_step_s)
{
  const Vec3& n = input.normal;
  const double v_n = input.relative_velocity_mps.dot(n);
  const Vec3 v_t = input.relative_velocity_mps - v_n * n;
  const HertzMindlinResult<double, bool> r =
      hertzMindlinLaw(params, true, input.overlap_m, Vec3Of<double>{ n.x(), n.y(), n.z() }, v_n,
                      Vec3Of<double>{ v_t.x(), v_t.y(), v_t.z() }, input.radius_eff_m, input.mass_eff_kg,
                      Vec3Of<double>{ tangential_history_m.x(), tangential_history_m.y(), tangential_history_m.z() },
                      time_step_s);
  tangential_history_m = Vec3(r.history_m.x, r.history_m.y, r.history_m.z);
  ContactOutput out;
  out.normal_force_n = r.normal_force_n;
  out.elastic_normal_force_n = r.elastic_normal_force_n;
  out.tangential_force_n = Vec3(r.tangential_force_n.x, r.tangential_force_n.y, r.tangential_force_n.z);
  out.elastic_energy_j = r.elastic_energy_j;
  out.damping_power_w = r.damping_power_w;
  out.friction_power_w = r.friction_power_w;
  out.sliding = r.sliding;
  return out;
}
}  // namespace ice_ridge_dem

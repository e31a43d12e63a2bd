#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ice_ridge_dem/engine/lane_math.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Freeze-bond parameters (paper section 2; docs/model.md section 2). SI units.
struct BondParams
{
  double normal_stiffness_npm3 = 1.0e8;  ///< S_Bn, stiffness per unit area
  double shear_factor = 1.0;              ///< beta: S_Bt = beta S_Bn, pure-shear strength beta sigma_cr
  double strength_pa = 1.0e5;             ///< sigma_cr of particle-particle bonds
  double geometry_strength_factor = 2.0;  ///< particle-geometry strength = factor * strength_pa
  double disk_scale = 0.5;                ///< BDS: r_B = BDS min(R_i, R_j), or BDS R_i to geometry
  double dissipation_distance_m = 2.0e-5; ///< delta_diss: separation from the peak to failure
  bool compression_counts = true;         ///< paper-literal |F_Bn|: compression loads the bond too
};

/// Cross-section of a bond disk of radius r_B.
struct BondSection
{
  double radius_m = 0.0;
  double area_m2 = 0.0;               ///< A_B = pi r_B^2
  double bending_inertia_m4 = 0.0;    ///< J_tt = pi r_B^4 / 4
  double polar_inertia_m4 = 0.0;      ///< J_nn = pi r_B^4 / 2
  double inverse_area_per_m2 = 0.0;   ///< 1 / A_B, for the stress evaluation
  double inverse_area_radius_per_m3 = 0.0;  ///< 1 / (A_B r_B)
};

/// The section of a disk of radius r_B (the one formula: the bond table keeps r_B only, and the
/// SIMD kernel forms the section per lane; its two divisions cost no more than streaming two
/// more columns per bond did).
[[gnu::always_inline]] inline BondSection bondSection(double bond_radius_m)
{
  BondSection s;
  const double r2 = bond_radius_m * bond_radius_m;
  s.radius_m = bond_radius_m;
  s.area_m2 = kPi * r2;
  s.bending_inertia_m4 = kPi * r2 * r2 / 4.0;
  s.polar_inertia_m4 = kPi * r2 * r2 / 2.0;
  s.inverse_area_per_m2 = 1.0 / s.area_m2;
  s.inverse_area_radius_per_m3 = 1.0 / (s.area_m2 * bond_radius_m);
  return s;
}

/// The bonded stability bound of docs/model.md section 2, written once (World::bondStableTimeStepS
/// and the config's step-count check use it): a bond of area A adds k = (S_Bn + 3.5 S_Bt) A to
/// the stiffness its blocks feel, and a block of inverse mass 1/m on summed stiffness k has
/// omega^2 = 2 k / m; the step is stable below 2 / omega_max.
inline double bondStabilityStiffnessNpm(const BondParams& params, double area_m2)
{
  const double s_n = params.normal_stiffness_npm3, s_t = params.shear_factor * s_n;
  return (s_n + 3.5 * s_t) * area_m2;
}
inline double bondedOmegaSqPerS2(double inv_mass_per_kg, double stiffness_npm)
{
  return 2.0 * inv_mass_per_kg * stiffness_npm;
}

enum class BondStatus : std::uint8_t
{
  Intact,     ///< elastic, no damage
  Softening,  ///< past the peak, damaged (1 - D scales the transmitted loads)
  Broken,     ///< failed; the pair interacts by Hertz-Mindlin alone
};

const char* bondStatusName(BondStatus state);

/// Undamaged ("trial") loads of a bond on particle i, in the current contact frame: the normal
/// force as a scalar (tension positive; the force on i is -normal_force_n * n), the rest vectors.
struct BondTrial
{
  double normal_force_n = 0.0;
  Vec3 shear_force_n = Vec3::Zero();      ///< in the tangent plane
  double twist_moment_nm = 0.0;           ///< about n
  Vec3 bending_moment_nm = Vec3::Zero();  ///< in the tangent plane
};

/// Rotates the stored shear force and bending moment rigidly (the smallest rotation taking
/// `old_normal` to `new_normal`), keeping their magnitudes; scalars along n stay as they are.
inline void rotateBondTrial(BondTrial& trial, const Vec3& old_normal, const Vec3& new_normal);

/// Potyondy-Cundall increment over one step: v_rel is the velocity of i relative to j at the bond
/// centre, w_rel = omega_i - omega_j; the bond resists both.
inline void incrementBondTrial(BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                        double shear_stiffness_npm3, const Vec3& normal, const Vec3& relative_velocity_mps,
                        const Vec3& relative_angular_velocity_radps, double time_step_s);

/// Effective stress sigma* = sqrt(sigma^2 + tau^2 / beta^2) of the trial loads (paper eqs. 2-4);
/// sigma = |F_n|/A + |M_t| r/J_tt, tau = |F_t|/A + |M_n| r/J_nn. With beta = 0, sigma* = sigma.
/// Without `compression_counts`, a compressive normal force adds no stress.
inline double bondEffectiveStressPa(const BondTrial& trial, const BondSection& section, double shear_factor,
                             bool compression_counts);

/// State of the cohesive law of one bond: the largest effective separation reached and damage.
struct BondDamage
{
  double max_separation_m = 0.0;  ///< delta_max once past the onset delta0 (0 before), never decreases
  double damage = 0.0;            ///< D in [0, 1), never decreases
  BondStatus state = BondStatus::Intact;
};

/// Linear cohesive softening with secant unloading: delta* = sigma*/S_Bn, onset delta0 =
/// sigma_cr/S_Bn, failure at delta0 + delta_diss; D = 1 - sigma_env/(S_Bn delta_max). Below the
/// onset the bond is elastic and remembers nothing, so delta_max is kept from the onset on.
inline BondDamage updateBondDamage(const BondDamage& previous, double effective_stress_pa, double normal_stiffness_npm3,
                            double strength_pa, double dissipation_distance_m);

/// Effective stress below which `damage` does not change: max(S_Bn delta_max, sigma_cr), Pa.
inline double bondDamageThresholdPa(const BondDamage& damage, double normal_stiffness_npm3, double strength_pa);

/// 1 - 16 ulp: see bondStressSurelyAtMost.
constexpr double kBondBoundMargin = 1.0 - 16.0 * 2.220446049250313e-16;

/// True when sigma* of the trial loads is surely at most `threshold_pa`, found without a square
/// root: the 1-norm bounds each vector's length (|v| <= |v|_1 <= sqrt(3) |v|). False means
/// "evaluate sigma* exactly", never "above". `inverse_shear_factor_sq` is 1/beta^2 (0 for beta = 0).
inline bool bondStressSurelyAtMost(const BondTrial& trial, const BondSection& section, double inverse_shear_factor_sq,
                                   bool compression_counts, double threshold_pa);

/// Energy stored in a bond with damage D: (1 - D)/2 times the trial loads over their stiffnesses.
double bondElasticEnergyJ(const BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                          double shear_stiffness_npm3, double damage);

// The bond pipeline, written once as templates over the number type (lane_math.h): the SIMD
// kernel (pair_bond_kernel.cpp) runs them on its lanes, and the BondTrial functions above wrap
// them for one bond. Loads by component: the normal force (tension positive; on i it is
// -normal_force n), the shear force and bending moment in the tangent plane, the twist about n.
template <typename Real>
struct BondLoadsOf
{
  Real normal_force_n;
  Vec3Of<Real> shear_force_n;
  Real twist_moment_nm;
  Vec3Of<Real> bending_moment_nm;
};

inline BondLoadsOf<double> bondLoadsOf(const BondTrial& t)
{
  const Vec3& s = t.shear_force_n;
  const Vec3& b = t.bending_moment_nm;
  return { t.normal_force_n, { s.x(), s.y(), s.z() }, t.twist_moment_nm, { b.x(), b.y(), b.z() } };
}

inline BondTrial bondTrialOf(const BondLoadsOf<double>& l)
{
  BondTrial t;
  t.normal_force_n = l.normal_force_n;
  t.shear_force_n = Vec3(l.shear_force_n.x, l.shear_force_n.y, l.shear_force_n.z);
  t.twist_moment_nm = l.twist_moment_nm;
  t.bending_moment_nm = Vec3(l.bending_moment_nm.x, l.bending_moment_nm.y, l.bending_moment_nm.z);
  return t;
}

/// The rigid rotation of rotateBondTrial. Rodrigues for unit vectors a -> b without a square root:
/// with w = a x b and c = a.b, v' = c v + w x v + w (w.v) / (1 + c); unchanged when a = b (and
/// for antiparallel normals, which cannot occur between two steps).
template <typename Real, typename Mask>
[[gnu::always_inline]] inline Vec3Of<Real> rodriguesTurn(Vec3Of<Real> v, Vec3Of<Real> w, Real c,
                                                         Real f, Mask rotate)
{
  const Real wv = f * dot(w, v);
  const Vec3Of<Real> wxv = cross(w, v);
  return { select(rotate, c * v.x + wxv.x + wv * w.x, v.x), select(rotate, c * v.y + wxv.y + wv * w.y, v.y),
           select(rotate, c * v.z + wxv.z + wv * w.z, v.z) };
}

template <typename Real>
[[gnu::always_inline]] inline BondLoadsOf<Real> rotatedBondLoads(BondLoadsOf<Real> loads,
                                                                 Vec3Of<Real> old_normal,
                                                                 Vec3Of<Real> new_normal)
{
  const Vec3Of<Real> w = cross(old_normal, new_normal);
  const Real c = dot(old_normal, new_normal);
  const bool rotate = (dot(w, w) != 0.0) & (c > -1.0);
  const Real f = 1.0 / select(rotate, 1.0 + c, Real(1.0));
  return { loads.normal_force_n, rodriguesTurn(loads.shear_force_n, w, c, f, rotate), loads.twist_moment_nm,
           rodriguesTurn(loads.bending_moment_nm, w, c, f, rotate) };
}

/// The Potyondy-Cundall increment of incrementBondTrial: v_n, v_t the relative velocity of i at
/// the bond split along n, w_rel = omega_i - omega_j; the section's A_B, J_tt, J_nn.
template <typename Real>
[[gnu::always_inline]] inline BondLoadsOf<Real> incrementedBondLoads(
    BondLoadsOf<Real> loads, Real area_m2, Real bending_inertia_m4, Real polar_inertia_m4,
    double normal_stiffness_npm3, double shear_stiffness_npm3, Vec3Of<Real> normal,
    Real normal_velocity_mps, Vec3Of<Real> tangential_velocity_mps,
    Vec3Of<Real> relative_angular_velocity_radps, double time_step_s)
{
  Vec3Of<Real> r = relative_angular_velocity_radps;
  Vec3Of<Real> vt = tangential_velocity_mps;
  Vec3Of<Real> s = loads.shear_force_n;
  Vec3Of<Real> b = loads.bending_moment_nm;
  const Real rn = dot(r, normal);
  const Vec3Of<Real> rt{ r.x - rn * normal.x, r.y - rn * normal.y, r.z - rn * normal.z };
  const Real shear_step = shear_stiffness_npm3 * area_m2 * time_step_s;
  const Real bend_step = normal_stiffness_npm3 * bending_inertia_m4 * time_step_s;
  return { loads.normal_force_n + normal_stiffness_npm3 * area_m2 * normal_velocity_mps * time_step_s,
           { s.x - shear_step * vt.x, s.y - shear_step * vt.y, s.z - shear_step * vt.z },
           loads.twist_moment_nm - shear_stiffness_npm3 * polar_inertia_m4 * rn * time_step_s,
           { b.x - bend_step * rt.x, b.y - bend_step * rt.y, b.z - bend_step * rt.z } };
}

/// Effective stress below which the damage does not change: max(S_Bn delta_max, sigma_cr), Pa.
template <typename Real>
inline Real bondDamageThresholdPa(Real max_separation_m, double normal_stiffness_npm3, Real strength_pa)
{
  const Real onset_or_max = normal_stiffness_npm3 * max_separation_m;
  return select(onset_or_max > strength_pa, onset_or_max, strength_pa);
}

/// The square of the cheap bound of bondStressSurelyAtMost: (sigma_1^2 + tau_1^2 / beta^2) with
/// the 1-norms of the vectors (|v| <= |v|_1 <= sqrt(3) |v|); `compression_sign` 1 counts a
/// compressive normal force (|F_n|), 0 does not (max(F_n, 0)).
template <typename Real>
[[gnu::always_inline]] inline Real bondStressBoundSqPa2(BondLoadsOf<Real> loads, Real inverse_area_per_m2,
                                                        Real inverse_area_radius_per_m3,
                                                        double inverse_shear_factor_sq, double compression_sign)
{
  using std::abs;
  const auto norm1 = [](Vec3Of<Real> v) { return abs(v.x) + abs(v.y) + abs(v.z); };
  const Real f = loads.normal_force_n;
  const Real counted_compression = -compression_sign * f;
  const Real normal = select(f > counted_compression, f, counted_compression);
  // J_tt = A r^2 / 4 and J_nn = A r^2 / 2, so r/J_tt = 4/(A r) and r/J_nn = 2/(A r).
  const Real sigma = inverse_area_per_m2 * normal + 4.0 * inverse_area_radius_per_m3 * norm1(loads.bending_moment_nm);
  const Real tau = inverse_area_per_m2 * norm1(loads.shear_force_n) + 2.0 * inverse_area_radius_per_m3 * abs(loads.twist_moment_nm);
  return sigma * sigma + inverse_shear_factor_sq * tau * tau;
}

/// The loads a bond with damage D transmits to i, (1 - D) times the trial loads: the force at the
/// bond centre and the pure moment.
template <typename Real>
struct TransmittedBondLoads
{
  Vec3Of<Real> force_n, moment_nm;
};

template <typename Real>
[[gnu::always_inline]] inline TransmittedBondLoads<Real> transmittedBondLoads(BondLoadsOf<Real> loads,
                                                                              Vec3Of<Real> normal,
                                                                              Real damage)
{
  const Real intact = 1.0 - damage;
  Vec3Of<Real> s = loads.shear_force_n;
  Vec3Of<Real> b = loads.bending_moment_nm;
  const Real f = loads.normal_force_n, t = loads.twist_moment_nm;
  return { { intact * (s.x - f * normal.x), intact * (s.y - f * normal.y), intact * (s.z - f * normal.z) },
           { intact * (t * normal.x + b.x), intact * (t * normal.y + b.y), intact * (t * normal.z + b.z) } };
}

inline void rotateBondTrial(BondTrial& trial, const Vec3& old_normal, const Vec3& new_normal)
{
  trial = bondTrialOf(rotatedBondLoads(bondLoadsOf(trial), componentsOf(old_normal), componentsOf(new_normal)));
}

inline void incrementBondTrial(BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                               double shear_stiffness_npm3, const Vec3& normal, const Vec3& relative_velocity_mps,
                               const Vec3& relative_angular_velocity_radps, double time_step_s)
{
  const double v_n = relative_velocity_mps.dot(normal);
  const Vec3 v_t = relative_velocity_mps - v_n * normal;
  trial = bondTrialOf(incrementedBondLoads(bondLoadsOf(trial), section.area_m2, section.bending_inertia_m4,
                                            section.polar_inertia_m4, normal_stiffness_npm3, shear_stiffness_npm3,
                                            componentsOf(normal), v_n, componentsOf(v_t),
                                            componentsOf(relative_angular_velocity_radps), time_step_s));
}

inline double bondDamageThresholdPa(const BondDamage& damage, double normal_stiffness_npm3, double strength_pa)
{
  return bondDamageThresholdPa(damage.max_separation_m, normal_stiffness_npm3, strength_pa);
}

inline bool bondStressSurelyAtMost(const BondTrial& trial, const BondSection& section, double inverse_shear_factor_sq,
                                   bool compression_counts, double threshold_pa)
{
  // The margin covers the rounding of the bound itself (1/beta^2 rounded, a 1-norm as tight as the
  // 2-norm for loads along an axis): "at most" never rests on the last bits.
  return bondStressBoundSqPa2(bondLoadsOf(trial), section.inverse_area_per_m2, section.inverse_area_radius_per_m3,
                              inverse_shear_factor_sq, compression_counts ? 1.0 : 0.0) <=
         kBondBoundMargin * threshold_pa * threshold_pa;
}

inline double bondEffectiveStressPa(const BondTrial& trial, const BondSection& section, double shear_factor,
                                    bool compression_counts)
{
  const double normal = compression_counts ? std::abs(trial.normal_force_n) : std::max(trial.normal_force_n, 0.0);
  // J_tt = A r^2 / 4 and J_nn = A r^2 / 2, so r/J_tt = 4/(A r) and r/J_nn = 2/(A r).
  const double per_area = section.inverse_area_per_m2;
  const double per_area_radius = section.inverse_area_radius_per_m3;
  const double sigma = per_area * normal + 4.0 * per_area_radius * trial.bending_moment_nm.norm();
  if (shear_factor == 0.0)
    return sigma;  // S_Bt = 0: no shear load and no division
  const double tau = per_area * trial.shear_force_n.norm() + 2.0 * per_area_radius * std::abs(trial.twist_moment_nm);
  const double tau_over_beta = tau / shear_factor;
  return std::sqrt(sigma * sigma + tau_over_beta * tau_over_beta);
}

inline BondDamage updateBondDamage(const BondDamage& previous, double effective_stress_pa,
                                   double normal_stiffness_npm3, double strength_pa, double dissipation_distance_m)
{
  // Elastic below the onset, or un/reloading on the secant below the maximum: nothing changes.
  if (effective_stress_pa <= bondDamageThresholdPa(previous, normal_stiffness_npm3, strength_pa))
    return previous;
  const double separation = effective_stress_pa / normal_stiffness_npm3;  // delta* (paper eq. 5), > delta0
  BondDamage next = previous;
  const double onset = strength_pa / normal_stiffness_npm3;  // delta0
  next.max_separation_m = separation;
  if (separation >= onset + dissipation_distance_m)
  {
    next.state = BondStatus::Broken;
    next.damage = 1.0;
    return next;
  }
  const double envelope = strength_pa * (1.0 - (separation - onset) / dissipation_distance_m);
  next.damage = std::max(previous.damage, 1.0 - envelope / (normal_stiffness_npm3 * separation));
  next.state = next.damage > 0.0 ? BondStatus::Softening : BondStatus::Intact;  // D can round to 0 at the onset
  return next;
}
}  // namespace ice_ridge_dem

#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Freeze-bond parameters (paper section 2; physics.md section 2). SI units.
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
  double inverse_area_per_m2 = 0.0;   ///< 1 / A_B, kept for the step's stress evaluation
  double inverse_area_radius_per_m3 = 0.0;  ///< 1 / (A_B r_B)
};

BondSection bondSection(double bond_radius_m);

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
inline double bondDamageThresholdPa(const BondDamage& damage, double normal_stiffness_npm3, double strength_pa)
{
  return std::max(normal_stiffness_npm3 * damage.max_separation_m, strength_pa);
}

/// 1 - 16 ulp: see bondStressSurelyAtMost.
constexpr double kBondBoundMargin = 1.0 - 16.0 * 2.220446049250313e-16;

/// True when sigma* of the trial loads is surely at most `threshold_pa`, found without a square
/// root: the 1-norm bounds each vector's length (|v| <= |v|_1 <= sqrt(3) |v|). False means
/// "evaluate sigma* exactly", never "above". `inverse_shear_factor_sq` is 1/beta^2 (0 for beta = 0).
inline bool bondStressSurelyAtMost(const BondTrial& trial, const BondSection& section, double inverse_shear_factor_sq,
                                   bool compression_counts, double threshold_pa)
{
  const auto norm1 = [](const Vec3& v) { return std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z()); };
  const double normal = compression_counts ? std::abs(trial.normal_force_n) : std::max(trial.normal_force_n, 0.0);
  const double sigma = section.inverse_area_per_m2 * normal +
                       4.0 * section.inverse_area_radius_per_m3 * norm1(trial.bending_moment_nm);
  const double tau = section.inverse_area_per_m2 * norm1(trial.shear_force_n) +
                     2.0 * section.inverse_area_radius_per_m3 * std::abs(trial.twist_moment_nm);
  // The margin covers the rounding of the bound itself (1/beta^2 rounded, a 1-norm as tight as the
  // 2-norm for loads along an axis): "at most" never rests on the last bits.
  return sigma * sigma + inverse_shear_factor_sq * tau * tau <= kBondBoundMargin * threshold_pa * threshold_pa;
}

/// Energy stored in a bond with damage D: (1 - D)/2 times the trial loads over their stiffnesses.
double bondElasticEnergyJ(const BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                          double shear_stiffness_npm3, double damage);

// The bond pipeline of the step loops is defined here so that it inlines into them.
inline void rotateBondTrial(BondTrial& trial, const Vec3& old_normal, const Vec3& new_normal)
{
  // Rodrigues for unit vectors a -> b without a square root: with w = a x b and c = a.b,
  // v' = c v + w x v + w (w.v) / (1 + c).
  const Vec3 w = old_normal.cross(new_normal);
  const double c = old_normal.dot(new_normal);
  if (w.squaredNorm() == 0.0 || c <= -1.0)
    return;  // unchanged (antiparallel normals cannot occur between two steps)
  const double f = 1.0 / (1.0 + c);
  trial.shear_force_n = c * trial.shear_force_n + w.cross(trial.shear_force_n) + (f * w.dot(trial.shear_force_n)) * w;
  trial.bending_moment_nm =
      c * trial.bending_moment_nm + w.cross(trial.bending_moment_nm) + (f * w.dot(trial.bending_moment_nm)) * w;
}

inline void incrementBondTrial(BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                               double shear_stiffness_npm3, const Vec3& normal, const Vec3& relative_velocity_mps,
                               const Vec3& relative_angular_velocity_radps, double time_step_s)
{
  const double v_n = relative_velocity_mps.dot(normal);
  const Vec3 v_t = relative_velocity_mps - v_n * normal;
  const double w_n = relative_angular_velocity_radps.dot(normal);
  const Vec3 w_t = relative_angular_velocity_radps - w_n * normal;
  trial.normal_force_n += normal_stiffness_npm3 * section.area_m2 * v_n * time_step_s;  // tension > 0
  trial.shear_force_n -= (shear_stiffness_npm3 * section.area_m2 * time_step_s) * v_t;
  trial.twist_moment_nm -= shear_stiffness_npm3 * section.polar_inertia_m4 * w_n * time_step_s;
  trial.bending_moment_nm -= (normal_stiffness_npm3 * section.bending_inertia_m4 * time_step_s) * w_t;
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

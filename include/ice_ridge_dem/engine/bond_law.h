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
};

BondSection bondSection(double bond_radius_m);

enum class BondState : std::uint8_t
{
  Intact,     ///< elastic, no damage
  Softening,  ///< past the peak, damaged (1 - D scales the transmitted loads)
  Broken,     ///< failed; the pair interacts by Hertz-Mindlin alone
};

const char* bondStateName(BondState state);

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
void rotateBondTrial(BondTrial& trial, const Vec3& old_normal, const Vec3& new_normal);

/// Potyondy-Cundall increment over one step: v_rel is the velocity of i relative to j at the bond
/// centre, w_rel = omega_i - omega_j; the bond resists both.
void incrementBondTrial(BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                        double shear_stiffness_npm3, const Vec3& normal, const Vec3& relative_velocity_mps,
                        const Vec3& relative_angular_velocity_radps, double time_step_s);

/// Effective stress sigma* = sqrt(sigma^2 + tau^2 / beta^2) of the trial loads (paper eqs. 2-4);
/// sigma = |F_n|/A + |M_t| r/J_tt, tau = |F_t|/A + |M_n| r/J_nn. With beta = 0, sigma* = sigma.
/// Without `compression_counts`, a compressive normal force adds no stress.
double bondEffectiveStressPa(const BondTrial& trial, const BondSection& section, double shear_factor,
                             bool compression_counts);

/// State of the cohesive law of one bond: the largest effective separation reached and damage.
struct BondDamage
{
  double max_separation_m = 0.0;  ///< delta_max, never decreases
  double damage = 0.0;            ///< D in [0, 1), never decreases
  BondState state = BondState::Intact;
};

/// Linear cohesive softening with secant unloading: delta* = sigma*/S_Bn, onset delta0 =
/// sigma_cr/S_Bn, failure at delta0 + delta_diss; D = 1 - sigma_env/(S_Bn delta_max).
BondDamage updateBondDamage(const BondDamage& previous, double effective_stress_pa, double normal_stiffness_npm3,
                            double strength_pa, double dissipation_distance_m);

/// Energy stored in a bond with damage D: (1 - D)/2 times the trial loads over their stiffnesses.
double bondElasticEnergyJ(const BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                          double shear_stiffness_npm3, double damage);
}  // namespace ice_ridge_dem

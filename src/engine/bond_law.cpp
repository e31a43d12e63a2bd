#include "ice_ridge_dem/engine/bond_law.h"

namespace ice_ridge_dem
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

/// Rodrigues rotation of v by the smallest rotation taking unit a to unit b.
Vec3 rotateLike(const Vec3& v, const Vec3& a, const Vec3& b)
{
  const Vec3 axis = a.cross(b);
  const double s = axis.norm(), c = a.dot(b);
  if (s < 1e-300)
    return v;  // parallel (or, never in practice, antiparallel): nothing to rotate
  const Vec3 k = axis / s;
  return v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c));
}
}  // namespace

BondSection bondSection(double bond_radius_m)
{
  BondSection s;
  const double r2 = bond_radius_m * bond_radius_m;
  s.radius_m = bond_radius_m;
  s.area_m2 = kPi * r2;
  s.bending_inertia_m4 = kPi * r2 * r2 / 4.0;
  s.polar_inertia_m4 = kPi * r2 * r2 / 2.0;
  return s;
}

const char* bondStateName(BondState state)
{
  switch (state)
  {
    case BondState::Intact:
      return "intact";
    case BondState::Softening:
      return "softening";
    case BondState::Broken:
      return "broken";
  }
  return "unknown";
}

void rotateBondTrial(BondTrial& trial, const Vec3& old_normal, const Vec3& new_normal)
{
  trial.shear_force_n = rotateLike(trial.shear_force_n, old_normal, new_normal);
  trial.bending_moment_nm = rotateLike(trial.bending_moment_nm, old_normal, new_normal);
}

void incrementBondTrial(BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                        double shear_stiffness_npm3, const Vec3& normal, const Vec3& relative_velocity_mps,
                        const Vec3& relative_angular_velocity_radps, double time_step_s)
{
  const double v_n = relative_velocity_mps.dot(normal);
  const Vec3 v_t = relative_velocity_mps - v_n * normal;
  const double w_n = relative_angular_velocity_radps.dot(normal);
  const Vec3 w_t = relative_angular_velocity_radps - w_n * normal;
  trial.normal_force_n += normal_stiffness_npm3 * section.area_m2 * v_n * time_step_s;  // tension > 0
  trial.shear_force_n -= shear_stiffness_npm3 * section.area_m2 * time_step_s * v_t;
  trial.twist_moment_nm -= shear_stiffness_npm3 * section.polar_inertia_m4 * w_n * time_step_s;
  trial.bending_moment_nm -= normal_stiffness_npm3 * section.bending_inertia_m4 * time_step_s * w_t;
}

double bondEffectiveStressPa(const BondTrial& trial, const BondSection& section, double shear_factor,
                             bool compression_counts)
{
  const double normal = compression_counts ? std::abs(trial.normal_force_n) : std::max(trial.normal_force_n, 0.0);
  const double sigma = normal / section.area_m2 +
                       trial.bending_moment_nm.norm() * section.radius_m / section.bending_inertia_m4;
  if (shear_factor == 0.0)
    return sigma;  // S_Bt = 0: no shear load and no division
  const double tau = trial.shear_force_n.norm() / section.area_m2 +
                     std::abs(trial.twist_moment_nm) * section.radius_m / section.polar_inertia_m4;
  return std::sqrt(sigma * sigma + tau * tau / (shear_factor * shear_factor));
}

BondDamage updateBondDamage(const BondDamage& previous, double effective_stress_pa, double normal_stiffness_npm3,
                            double strength_pa, double dissipation_distance_m)
{
  BondDamage next = previous;
  const double separation = effective_stress_pa / normal_stiffness_npm3;  // delta* (paper eq. 5)
  const double onset = strength_pa / normal_stiffness_npm3;               // delta0
  next.max_separation_m = std::max(previous.max_separation_m, separation);
  if (next.max_separation_m >= onset + dissipation_distance_m)
  {
    next.state = BondState::Broken;
    next.damage = 1.0;
    return next;
  }
  if (next.max_separation_m > onset)
  {
    const double envelope = strength_pa * (1.0 - (next.max_separation_m - onset) / dissipation_distance_m);
    next.damage = std::max(previous.damage, 1.0 - envelope / (normal_stiffness_npm3 * next.max_separation_m));
  }
  next.state = next.damage > 0.0 ? BondState::Softening : BondState::Intact;
  return next;
}

double bondElasticEnergyJ(const BondTrial& trial, const BondSection& section, double normal_stiffness_npm3,
                          double shear_stiffness_npm3, double damage)
{
  double e = trial.normal_force_n * trial.normal_force_n / (normal_stiffness_npm3 * section.area_m2) +
             trial.bending_moment_nm.squaredNorm() / (normal_stiffness_npm3 * section.bending_inertia_m4);
  if (shear_stiffness_npm3 > 0.0)
    e += trial.shear_force_n.squaredNorm() / (shear_stiffness_npm3 * section.area_m2) +
         trial.twist_moment_nm * trial.twist_moment_nm / (shear_stiffness_npm3 * section.polar_inertia_m4);
  return 0.5 * (1.0 - damage) * e;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/engine/bond_law.h"

namespace ice_ridge_dem
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
}  // namespace

BondSection bondSection(double bond_radius_m)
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

const char* bondStatusName(BondStatus status)
{
  switch (status)
  {
    case BondStatus::Intact:
      return "intact";
    case BondStatus::Softening:
      return "softening";
    case BondStatus::Broken:
      return "broken";
  }
  return "unknown";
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

#include "ice_ridge_dem/engine/bond_law.h"

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{
}  // namespace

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

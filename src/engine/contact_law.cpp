#include "ice_ridge_dem/engine/contact_law.h"

#include <algorithm>
#include <cmath>

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

/// Compliance term of one body; a perfectly rigid body (E = inf) has none.
double normalCompliance(const Material& m)
{
  return std::isinf(m.youngs_modulus_pa) ? 0.0 : (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus_pa;
}

double shearCompliance(const Material& m)
{
  return std::isinf(m.youngs_modulus_pa)
             ? 0.0
             : 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus_pa;
}
}  // namespace

double shearModulusPa(const Material& material)
{
  return material.youngs_modulus_pa / (2.0 * (1.0 + material.poisson_ratio));
}

double effectiveYoungsModulusPa(const Material& a, const Material& b)
{
  return 1.0 / (normalCompliance(a) + normalCompliance(b));
}

double effectiveShearModulusPa(const Material& a, const Material& b)
{
  return 1.0 / (shearCompliance(a) + shearCompliance(b));
}

double dampingRatio(double restitution)
{
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + kPi * kPi);
}

HertzMindlinParams makeHertzMindlinParams(const Material& particle, const Material& other,
                                          bool clamp_normal_force)
{
  HertzMindlinParams p;
  p.youngs_modulus_eff_pa = effectiveYoungsModulusPa(particle, other);
  p.shear_modulus_eff_pa = effectiveShearModulusPa(particle, other);
  // EDEM Hertz-Mindlin (no slip): c = -2 sqrt(5/6) beta_e sqrt(S m*).
  p.damping_factor = -2.0 * std::sqrt(5.0 / 6.0) * dampingRatio(other.restitution);
  p.friction = other.friction;
  p.rolling_friction = other.rolling_friction;
  p.clamp_normal_force = clamp_normal_force;
  p.tangential_damping_ratio = std::sqrt(4.0 * p.shear_modulus_eff_pa / p.youngs_modulus_eff_pa);
  return p;
}

double rayleighTimeStepS(double radius_m, const Material& material)
{
  return kPi * radius_m * std::sqrt(material.density_kgpm3 / shearModulusPa(material)) /
         (0.1631 * material.poisson_ratio + 0.8766);
}

}  // namespace ice_ridge_dem

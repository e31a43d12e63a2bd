#include "ice_ridge_dem/engine/contact_law.h"

#include <cmath>

namespace ice_ridge_dem
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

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

double effectiveRadiusM(double radius_i_m, double radius_j_m)
{
  return radius_i_m * radius_j_m / (radius_i_m + radius_j_m);
}

double effectiveMassKg(double mass_i_kg, double mass_j_kg)
{
  return mass_i_kg * mass_j_kg / (mass_i_kg + mass_j_kg);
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
  return p;
}

double hertzNormalForceN(double youngs_modulus_eff_pa, double radius_eff_m, double overlap_m)
{
  return 4.0 / 3.0 * youngs_modulus_eff_pa * std::sqrt(radius_eff_m) * overlap_m * std::sqrt(overlap_m);
}

double hertzNormalStiffnessNpm(double youngs_modulus_eff_pa, double radius_eff_m, double overlap_m)
{
  return 2.0 * youngs_modulus_eff_pa * std::sqrt(radius_eff_m * overlap_m);
}

double mindlinTangentialStiffnessNpm(double shear_modulus_eff_pa, double radius_eff_m, double overlap_m)
{
  return 8.0 * shear_modulus_eff_pa * std::sqrt(radius_eff_m * overlap_m);
}

double dampingCoefficientNspm(double damping_factor, double stiffness_npm, double mass_eff_kg)
{
  return damping_factor * std::sqrt(stiffness_npm * mass_eff_kg);
}

double hertzElasticEnergyJ(double normal_force_n, double overlap_m)
{
  return 0.4 * normal_force_n * overlap_m;
}

Vec3 rotateIntoTangentPlane(const Vec3& history_m, const Vec3& normal)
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

Vec3 rollingFrictionTorqueNm(double rolling_friction, double elastic_normal_force_n, double lever_arm_m,
                             const Vec3& angular_velocity_radps)
{
  const double omega = angular_velocity_radps.norm();
  if (omega == 0.0 || elastic_normal_force_n <= 0.0)
    return Vec3::Zero();
  return (-rolling_friction * elastic_normal_force_n * lever_arm_m / omega) * angular_velocity_radps;
}

double rayleighTimeStepS(double radius_m, const Material& material)
{
  return kPi * radius_m * std::sqrt(material.density_kgpm3 / shearModulusPa(material)) /
         (0.1631 * material.poisson_ratio + 0.8766);
}

ContactOutput hertzMindlinContact(const HertzMindlinParams& params, const ContactInput& input,
                                  Vec3& tangential_history_m, double time_step_s)
{
  ContactOutput out;
  const double delta = input.overlap_m;
  const double sqrt_r_delta = std::sqrt(input.radius_eff_m * delta);
  const double s_n = 2.0 * params.youngs_modulus_eff_pa * sqrt_r_delta;
  const double s_t = 8.0 * params.shear_modulus_eff_pa * sqrt_r_delta;
  const double c_n = params.damping_factor * std::sqrt(s_n * input.mass_eff_kg);
  const double c_t = params.damping_factor * std::sqrt(s_t * input.mass_eff_kg);

  const double v_n = input.relative_velocity_mps.dot(input.normal);
  const Vec3 v_t = input.relative_velocity_mps - v_n * input.normal;

  out.elastic_normal_force_n = s_n * delta / 1.5;  // = 4/3 E* sqrt(R*) delta^1.5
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
    // Coulomb: cap the spring force, reset the history to match, no tangential damping.
    f_t *= f_cap / std::sqrt(f_spring_sq);
    tangential_history_m = -f_t / s_t;
    out.sliding = true;
    out.damping_power_w = damping_power;
    out.friction_power_w = -f_t.dot(v_t);
    out.elastic_energy_j = hertzElasticEnergyJ(out.elastic_normal_force_n, delta) + 0.5 * f_cap * f_cap / s_t;
  }
  else
  {
    out.elastic_energy_j = hertzElasticEnergyJ(out.elastic_normal_force_n, delta) + 0.5 * f_spring_sq / s_t;
    f_t -= c_t * v_t;
    out.damping_power_w = damping_power + c_t * v_t.squaredNorm();
  }
  out.tangential_force_n = f_t;
  return out;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/engine/particles.h"

#include <algorithm>
#include <numeric>

namespace ice_ridge_dem
{
std::vector<std::size_t> orderAlongX(const std::vector<ParticleSpec>& specs)
{
  std::vector<std::size_t> order(specs.size());
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const ParticleSpec &pa = specs[a], &pb = specs[b];
    return pa.position_m.x() != pb.position_m.x() ? pa.position_m.x() < pb.position_m.x() : pa.id < pb.id;
  });
  return order;
}

std::vector<ParticleSpec> orderedAlongX(std::vector<ParticleSpec> specs)
{
  std::vector<ParticleSpec> ordered;
  ordered.reserve(specs.size());
  for (std::size_t k : orderAlongX(specs))
    ordered.push_back(std::move(specs[k]));
  return ordered;
}

std::size_t ParticleStore::add(const ParticleSpec& spec, double density_kgpm3)
{
  constexpr double kPi = 3.14159265358979323846;
  const double r = spec.radius_m;
  const double mass = density_kgpm3 * 4.0 / 3.0 * kPi * r * r * r;
  const double inertia = 0.4 * mass * r * r;
  id.push_back(spec.id);
  radius_m.push_back(r);
  mass_kg.push_back(mass);
  inertia_kgm2.push_back(inertia);
  inv_mass_per_kg.push_back(spec.kinematic ? 0.0 : 1.0 / mass);
  inv_inertia_per_kgm2.push_back(spec.kinematic ? 0.0 : 1.0 / inertia);
  x_m.push_back(spec.position_m);
  v_mps.push_back(spec.velocity_mps);
  omega_radps.push_back(spec.angular_velocity_radps);
  force_n.push_back(Vec3::Zero());
  torque_nm.push_back(Vec3::Zero());
  rolling_resistance_nm.push_back(0.0);
  body_force_n.push_back(Vec3::Zero());
  body_torque_nm.push_back(Vec3::Zero());
  external_force_n.push_back(spec.external_force_n);
  kinematic.push_back(spec.kinematic ? 1 : 0);
  if (spec.kinematic)
  {
    VelocitySchedule schedule = spec.schedule;
    schedule.initial_mps = spec.velocity_mps;
    schedule_index.push_back(static_cast<int>(schedules.size()));
    schedules.push_back(schedule);
  }
  else
  {
    schedule_index.push_back(-1);
  }
  return id.size() - 1;
}
}  // namespace ice_ridge_dem

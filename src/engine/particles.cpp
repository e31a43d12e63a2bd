#include "ice_ridge_dem/engine/particles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <type_traits>

#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/table_rows.h"

namespace ice_ridge_dem
{
namespace
{
/// The low 32 bits of a spread to the even bit positions of the result.
std::uint64_t spreadBits(std::uint32_t a)
{
  std::uint64_t v = a;
  v = (v | (v << 16)) & 0x0000FFFF0000FFFFULL;
  v = (v | (v << 8)) & 0x00FF00FF00FF00FFULL;
  v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0FULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}
}  // namespace

std::vector<std::size_t> orderInSlabs(const std::vector<ParticleSpec>& specs)
{
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<int> id;
  for (const ParticleSpec& p : specs)
  {
    x.push_back(p.position_m);
    r.push_back(p.radius_m);
    id.push_back(p.id);
  }
  return orderInSlabs(x, r, id);
}

std::vector<std::size_t> orderInSlabs(const std::vector<Vec3>& x_m, const std::vector<double>& radius_m,
                                      const std::vector<int>& id)
{
  const std::size_t n = x_m.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  if (n == 0)
    return order;
  Vec3 lo = x_m[0];
  double r_max = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    lo = lo.cwiseMin(x_m[k]);
    r_max = std::max(r_max, radius_m[k]);
  }
  // Cells of the largest radius: slabs along x, each walked along a Z-order curve in y-z.
  const double cell = r_max > 0.0 ? r_max : 1.0;
  const auto cellIndex = [&](double x, double x0) {
    return static_cast<std::uint32_t>(std::min(65535.0, std::floor((x - x0) / cell)));
  };
  struct Key
  {
    std::uint32_t slab;
    std::uint64_t curve;
  };
  std::vector<Key> keys(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec3& x = x_m[k];
    keys[k].slab = cellIndex(x.x(), lo.x());
    keys[k].curve = spreadBits(cellIndex(x.y(), lo.y())) | (spreadBits(cellIndex(x.z(), lo.z())) << 1);
  }
  // A total order (ties by x, then id; ids are unique): any permutation of the same particles
  // comes out in the same order.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Key &ka = keys[a], &kb = keys[b];
    if (ka.slab != kb.slab)
      return ka.slab < kb.slab;
    if (ka.curve != kb.curve)
      return ka.curve < kb.curve;
    return x_m[a].x() != x_m[b].x() ? x_m[a].x() < x_m[b].x() : id[a] < id[b];
  });
  return order;
}

std::vector<ParticleSpec> orderedInSlabs(std::vector<ParticleSpec> specs)
{
  std::vector<ParticleSpec> ordered;
  ordered.reserve(specs.size());
  for (std::size_t k : orderInSlabs(specs))
    ordered.push_back(std::move(specs[k]));
  return ordered;
}

void ParticleStore::reorder(const std::vector<std::size_t>& order)
{
  gatherRows([this](auto f) { forEachParticleColumn(*this, f); }, order);
}

std::size_t ParticleStore::add(const ParticleSpec& spec, double density_kgpm3)
{
  const double r = spec.radius_m;
  const double mass = sphereMassKg(r, density_kgpm3);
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
  clump_index.push_back(-1);
  return id.size() - 1;
}
}  // namespace ice_ridge_dem

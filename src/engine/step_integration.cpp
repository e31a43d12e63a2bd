// Stages "integration" (velocity Verlet: half kick and drift, then the closing half kick) and
// "body forces" (rolling friction's torque, gravity, buoyancy, drag, external loads): the first
// half kick and the drift in a pass of their own; the body loads and the closing half kick per
// chunk of particles, called by the interaction stage as soon as a chunk has every load.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
namespace
{
/// Gravity, buoyancy, drag and the external force on particle i, and the drag's power.
struct BodyLoads
{
  Vec3 force_n;
  Vec3 torque_nm = Vec3::Zero();
  double drag_power_w = 0.0;
};

/// `radius_pow5_m5`: R^5 per particle, read only while the water has drag.
[[gnu::always_inline]] inline BodyLoads bodyLoads(const WorldSettings& settings, const ParticleStore& p, std::size_t i,
                                                  const double* radius_pow5_m5)
{
  const Vec3& g = settings.gravity_mps2;
  BodyLoads out;
  out.force_n = p.mass_kg[i] * g + p.external_force_n[i];
  if (settings.water)
  {
    const Water& water = *settings.water;
    const double z = p.x_m[i].z(), r = p.radius_m[i];
    out.force_n.z() += buoyancyForceN(water, -g.z(), z, r);
    if (water.drag_coefficient > 0.0 && p.clump_index[i] < 0)  // a clump's drag is its own (step_clumps.cpp)
    {
      const SphereDrag drag = sphereDrag(water, z, r, radius_pow5_m5[i], p.v_mps[i], p.omega_radps[i]);
      out.torque_nm = drag.torque_nm;
      out.force_n += drag.force_n;
      out.drag_power_w = -(drag.force_n.dot(p.v_mps[i]) + out.torque_nm.dot(p.omega_radps[i]));
    }
  }
  return out;
}

/// v += h F / m and omega += h T / I for a dynamic particle.
[[gnu::always_inline]] inline void halfKick(Vec3& v, Vec3& omega, double h, double inv_mass_per_kg,
                                            double inv_inertia_per_kgm2, const Vec3& force_n, const Vec3& torque_nm)
{
  v += (h * inv_mass_per_kg) * force_n;
  omega += (h * inv_inertia_per_kgm2) * torque_nm;
}
}  // namespace

// The first half kick with the loads of the previous evaluation, the drift, and the loads
// cleared for the next evaluation (its loops add onto them).
void World::kickAndDrift()
{
  const double dt = settings_.time_step_s, h = 0.5 * dt;
  const double t_mid = time_s_ + h;
  ParticleStore& p = particles_;
  drift_.resize(static_cast<std::size_t>(settings_.work_chunks));
  forEachChunk(p.size(), settings_.work_chunks, settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    // The columns as local pointers: the rare schedule call below then forces no reload of them.
    Vec3* const x = p.x_m.data();
    Vec3* const v = p.v_mps.data();
    Vec3* const omega = p.omega_radps.data();
    Vec3* const force = p.force_n.data();
    Vec3* const torque = p.torque_nm.data();
    const Vec3* const body_force = p.body_force_n.data();
    const Vec3* const body_torque = p.body_torque_nm.data();
    const double* const inv_mass = p.inv_mass_per_kg.data();
    const double* const inv_inertia = p.inv_inertia_per_kgm2.data();
    const std::uint8_t* const kinematic = p.kinematic.data();
    double* const rolling = p.rolling_resistance_nm.data();
    // The rebuild test's displacements, while the positions are at hand.
    const Vec3* const at_build = neighbors_.positionsAtBuildFor(p.size());
    double max_sq_m2 = 0.0;
    for (std::size_t i = begin; i < end; ++i)
    {
      if (kinematic[i])
        v[i] = p.schedules[p.schedule_index[i]].velocityAt(t_mid);
      else
        halfKick(v[i], omega[i], h, inv_mass[i], inv_inertia[i], force[i] + body_force[i], torque[i] + body_torque[i]);
      x[i] += dt * v[i];
      if (at_build)
        max_sq_m2 = std::max(max_sq_m2, NeighborSearch::displacementSqM2(x[i], at_build[i]));
      force[i].setZero();
      torque[i].setZero();
      rolling[i] = 0.0;
    }
    drift_[chunk].max_sq_m2 = max_sq_m2;
  });
  drift_current_ = true;
  double max_travel = 0.0;
  for (std::size_t k = 0; k < walls_.size(); ++k)
  {
    wall_velocity_mps_[k] = walls_[k].motion.velocityAt(t_mid);
    wall_offset_m_[k] += dt * wall_velocity_mps_[k];
    max_travel = std::max(max_travel, dt * wall_velocity_mps_[k].norm());
  }
  wall_travel_since_build_m_ += max_travel;
  time_s_ += dt;
}

// Before the body loads of a step: I / dt per particle for the rolling friction's guard, and R^5
// while the water has drag.
void World::prepareBodyLoads()
{
  const ParticleStore& p = particles_;
  BodyLoadConstants& c = body_constants_;
  const double dt = settings_.time_step_s;
  if (c.spin_stop_nms.size() != p.size() || c.time_step_s != dt)
  {
    c.spin_stop_nms.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      c.spin_stop_nms[i] = p.inertia_kgm2[i] / dt;
    c.time_step_s = dt;
  }
  const bool drag = settings_.water && settings_.water->drag_coefficient > 0.0;
  if (drag && c.radius_pow5_m5.size() != p.size())
  {
    c.radius_pow5_m5.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      c.radius_pow5_m5[i] = std::pow(p.radius_m[i], 5);  // as rotationalDragNm forms it
  }
}

// Once a particle has every interaction load: the summed rolling resistance becomes a torque
// that cannot reverse the spin within a step (anti-chatter guard), the body loads are formed,
// and the closing half kick is given.
World::PassResult World::addBodyLoadsAndKick(std::size_t begin, std::size_t end, bool kick)
{
  ParticleStore& p = particles_;
  const double h = 0.5 * settings_.time_step_s;
  // The columns as local pointers, as in kickAndDrift: the stores through them then force no
  // reload of the store's vectors in every iteration.
  Vec3* const v = p.v_mps.data();
  Vec3* const omega = p.omega_radps.data();
  Vec3* const torque = p.torque_nm.data();
  Vec3* const body_force = p.body_force_n.data();
  Vec3* const body_torque = p.body_torque_nm.data();
  const Vec3* const x = p.x_m.data();
  const Vec3* const force = p.force_n.data();
  const double* const rolling = p.rolling_resistance_nm.data();
  const double* const spin_stop = body_constants_.spin_stop_nms.data();
  const double* const radius_pow5 = body_constants_.radius_pow5_m5.data();
  const double* const inv_mass = p.inv_mass_per_kg.data();
  const double* const inv_inertia = p.inv_inertia_per_kgm2.data();
  const std::uint8_t* const kinematic = p.kinematic.data();
  PassResult result;
  for (std::size_t i = begin; i < end; ++i)
  {
    if (rolling[i] > 0.0 && !kinematic[i])
    {
      const Vec3 tau = rollingFrictionTorqueNm(rolling[i], omega[i], spin_stop[i]);
      torque[i] += tau;
      result.rolling_power_w -= tau.dot(omega[i]);
    }
    const BodyLoads body = bodyLoads(settings_, p, i, radius_pow5);
    body_force[i] = body.force_n;
    body_torque[i] = body.torque_nm;
    if (kinematic[i])
    {
      // The work a kinematic body does on the rest, through its motion and its spin.
      result.boundary_power_w -= force[i].dot(v[i]) + torque[i].dot(omega[i]);
      continue;
    }
    result.drag_power_w += body.drag_power_w;
    if (kick)
      halfKick(v[i], omega[i], h, inv_mass[i], inv_inertia[i], force[i] + body.force_n, torque[i] + body.torque_nm);
    const double speed_sq = v[i].squaredNorm();
    result.finite = result.finite && std::isfinite(speed_sq) && x[i].allFinite() && omega[i].allFinite();
    result.max_speed_sq = std::max(result.max_speed_sq, speed_sq);
  }
  return result;
}

// The body-load pass's powers over the step, added up in chunk order.
void World::addBodyPowers()
{
  const double dt = settings_.time_step_s;
  double drag_power = 0.0, rolling_power = 0.0, boundary_power = 0.0;
  for (const PassResult& pass : passes_)
  {
    drag_power += pass.drag_power_w;
    rolling_power += pass.rolling_power_w;
    boundary_power += pass.boundary_power_w;
  }
  accumulated_.rolling_dissipated_j += rolling_power * dt;
  accumulated_.drag_dissipated_j += drag_power * dt;
  accumulated_.boundary_work_j += boundary_power * dt;
}
}  // namespace ice_ridge_dem

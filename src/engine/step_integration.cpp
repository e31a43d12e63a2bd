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
/// The body-load pass runs on SIMD lanes in blocks of this many particles: first their loads and
/// kicks, then their powers and checks added up in particle order (as one particle at a time would).
constexpr std::size_t kBodyBlock = 64;

/// One block of the pass on lanes, column by column: the particles' state and loads gathered in
/// (as in the pair kernels: a loop with the Vec3 columns' stride of three does not vectorise
/// here), the new state and loads scattered back, and per lane what the pass adds up after the
/// lanes: the rolling friction's power (where it acts), the drag's, a kinematic body's power, the
/// speed and whether the state is finite.
struct alignas(64) BodyLanes
{
  // In: spin, velocity, contact and bond loads, the external force, position; per-particle constants.
  double wx[kBodyBlock], wy[kBodyBlock], wz[kBodyBlock], vx[kBodyBlock], vy[kBodyBlock], vz[kBodyBlock];
  double tx[kBodyBlock], ty[kBodyBlock], tz[kBodyBlock], fx[kBodyBlock], fy[kBodyBlock], fz[kBodyBlock];
  double ex[kBodyBlock], ey[kBodyBlock], ez[kBodyBlock], px[kBodyBlock], py[kBodyBlock], pz[kBodyBlock];
  double dynamic[kBodyBlock], own_drag[kBodyBlock];  ///< 1 or 0
  // Out (wx ... tz updated in place): the body loads.
  double bfx[kBodyBlock], bfy[kBodyBlock], bfz[kBodyBlock], btx[kBodyBlock], bty[kBodyBlock], btz[kBodyBlock];
  double rolling_power_w[kBodyBlock], drag_power_w[kBodyBlock], boundary_power_w[kBodyBlock];
  double speed_sq[kBodyBlock];
  double rolls[kBodyBlock], finite[kBodyBlock];  ///< 1 or 0
};

/// The particles' scalar columns from the block's first particle on, read by the lanes in place.
struct BodyScalars
{
  const double *mass, *radius, *inv_mass, *inv_inertia, *rolling, *spin_stop, *radius_pow5;
};

inline void gatherVec(const Vec3& v, double* x, double* y, double* z, std::size_t q)
{
  x[q] = v.x(), y[q] = v.y(), z[q] = v.z();
}
inline Vec3Of<double> laneVec(const double* x, const double* y, const double* z, std::size_t q)
{
  return { x[q], y[q], z[q] };
}
inline void setLaneVec(double* x, double* y, double* z, std::size_t q, const Vec3Of<double>& v)
{
  x[q] = v.x, y[q] = v.y, z[q] = v.z;
}
/// v + s (a + b), by component: a half kick.
inline Vec3Of<double> kicked(const Vec3Of<double>& v, double s, const Vec3Of<double>& a, const Vec3Of<double>& b)
{
  return { v.x + s * (a.x + b.x), v.y + s * (a.y + b.y), v.z + s * (a.z + b.z) };
}
inline Vec3Of<double> selectVec(bool mask, const Vec3Of<double>& a, const Vec3Of<double>& b)
{
  return { select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z) };
}
/// Finite, as a test that vectorises: x - x is 0 for a finite x and NaN otherwise.
inline bool finiteVec(const Vec3Of<double>& v)
{
  return (v.x - v.x == 0.0) & (v.y - v.y == 0.0) & (v.z - v.z == 0.0);
}

/// Lane q of bodyLoadLanes. (A function of its own, so that its structs are not the simd loop's
/// privatised locals: they stay in registers and the loop vectorises.)
template <bool kWater, bool kDrag, bool kKick>
[[gnu::always_inline]] inline void bodyLoadLane(BodyLanes& b, const BodyScalars& c, std::size_t q,
                                                const Vec3Of<double>& g, const Water& water, double h)
{
  const bool dynamic = b.dynamic[q] != 0.0;
  Vec3Of<double> v = laneVec(b.vx, b.vy, b.vz, q), w = laneVec(b.wx, b.wy, b.wz, q);
  Vec3Of<double> torque = laneVec(b.tx, b.ty, b.tz, q);
  const bool rolls = (c.rolling[q] > 0.0) & dynamic;
  const Vec3Of<double> tau = rollingFrictionTorqueNm(c.rolling[q], w, c.spin_stop[q]);
  torque = selectVec(rolls, Vec3Of<double>{ torque.x + tau.x, torque.y + tau.y, torque.z + tau.z }, torque);
  b.rolling_power_w[q] = dot(tau, w);
  Vec3Of<double> body_force{ c.mass[q] * g.x + b.ex[q], c.mass[q] * g.y + b.ey[q], c.mass[q] * g.z + b.ez[q] };
  Vec3Of<double> body_torque{ 0.0, 0.0, 0.0 };
  double drag_power_w = 0.0;
  if constexpr (kWater)
  {
    const double z = b.pz[q], r = c.radius[q];
    body_force.z += buoyancyForceN(water, -g.z, z, r);
    if constexpr (kDrag)
    {
      const bool own = b.own_drag[q] != 0.0;
      const SphereDragOf<double> drag = sphereDrag(water, z, r, c.radius_pow5[q], v, w);
      body_force = selectVec(own,
                             Vec3Of<double>{ body_force.x + drag.force_n.x, body_force.y + drag.force_n.y,
                                             body_force.z + drag.force_n.z },
                             body_force);
      body_torque = selectVec(own, drag.torque_nm, body_torque);
      drag_power_w = select(own, -(dot(drag.force_n, v) + dot(drag.torque_nm, w)), 0.0);
    }
  }
  setLaneVec(b.bfx, b.bfy, b.bfz, q, body_force);
  setLaneVec(b.btx, b.bty, b.btz, q, body_torque);
  setLaneVec(b.tx, b.ty, b.tz, q, torque);
  const Vec3Of<double> load = laneVec(b.fx, b.fy, b.fz, q);
  // The work a kinematic body does on the rest, through its motion and its spin.
  b.boundary_power_w[q] = dot(load, v) + dot(torque, w);
  b.drag_power_w[q] = drag_power_w;
  if constexpr (kKick)
  {
    v = kicked(v, h * c.inv_mass[q], load, body_force);
    w = kicked(w, h * c.inv_inertia[q], torque, body_torque);
    setLaneVec(b.vx, b.vy, b.vz, q, v);
    setLaneVec(b.wx, b.wy, b.wz, q, w);
  }
  const double speed_sq = dot(v, v);
  b.speed_sq[q] = speed_sq;
  b.finite[q] = (speed_sq - speed_sq == 0.0) & finiteVec(laneVec(b.px, b.py, b.pz, q)) & finiteVec(w) ? 1.0 : 0.0;
  b.rolls[q] = rolls ? 1.0 : 0.0;
}

/// Lanes [0, count) of a gathered block: the rolling friction's torque of a dynamic particle with a
/// summed resistance (anti-chatter guard), gravity, buoyancy (`kWater`) and drag (`kDrag`, not on
/// clump members: a clump's drag is its own, step_clumps.cpp) with the external force as the body
/// loads, then (`kKick`) the closing half kick, which the pass keeps for dynamic particles only.
template <bool kWater, bool kDrag, bool kKick>
void bodyLoadLanes(const Vec3& gravity_mps2, const Water& water, double h, const BodyScalars& scalars,
                   std::size_t count, BodyLanes& b)
{
  const Vec3Of<double> g = componentsOf(gravity_mps2);
  const BodyScalars c = scalars;
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
    bodyLoadLane<kWater, kDrag, kKick>(b, c, q, g, water, h);
}

using BodyLanesFn = void (*)(const Vec3&, const Water&, double, const BodyScalars&, std::size_t, BodyLanes&);
template <bool kWater, bool kDrag>
BodyLanesFn bodyLanesWith(bool kick)
{
  return kick ? &bodyLoadLanes<kWater, kDrag, true> : &bodyLoadLanes<kWater, kDrag, false>;
}

/// v += h F / m and omega += h T / I for a dynamic particle (kicked, the lanes' half kick), with
/// F and T each the interaction loads plus the body loads.
[[gnu::always_inline]] inline void halfKick(Vec3& v, Vec3& omega, double h, double inv_mass_per_kg,
                                            double inv_inertia_per_kgm2, const Vec3& force_n, const Vec3& body_force_n,
                                            const Vec3& torque_nm, const Vec3& body_torque_nm)
{
  v = vec3Of(kicked(componentsOf(v), h * inv_mass_per_kg, componentsOf(force_n), componentsOf(body_force_n)));
  omega = vec3Of(
      kicked(componentsOf(omega), h * inv_inertia_per_kgm2, componentsOf(torque_nm), componentsOf(body_torque_nm)));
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
        halfKick(v[i], omega[i], h, inv_mass[i], inv_inertia[i], force[i], body_force[i], torque[i], body_torque[i]);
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
// and the closing half kick is given; on SIMD lanes, block by block (bodyLoadLanes).
World::PassResult World::addBodyLoadsAndKick(std::size_t begin, std::size_t end, bool kick)
{
  ParticleStore& p = particles_;
  const bool drag = settings_.water && settings_.water->drag_coefficient > 0.0;
  const BodyLanesFn lanes = !settings_.water ? bodyLanesWith<false, false>(kick)
                            : drag           ? bodyLanesWith<true, true>(kick)
                                             : bodyLanesWith<true, false>(kick);
  const Water water = settings_.water ? *settings_.water : Water{};
  const double h = 0.5 * settings_.time_step_s;
  const double* const spin_stop = body_constants_.spin_stop_nms.data();
  const double* const radius_pow5 = body_constants_.radius_pow5_m5.data();
  BodyLanes b;
  PassResult result;
  for (std::size_t start = begin; start < end; start += kBodyBlock)
  {
    const std::size_t count = std::min(kBodyBlock, end - start);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t i = start + q;
      gatherVec(p.omega_radps[i], b.wx, b.wy, b.wz, q);
      gatherVec(p.v_mps[i], b.vx, b.vy, b.vz, q);
      gatherVec(p.torque_nm[i], b.tx, b.ty, b.tz, q);
      gatherVec(p.force_n[i], b.fx, b.fy, b.fz, q);
      gatherVec(p.external_force_n[i], b.ex, b.ey, b.ez, q);
      gatherVec(p.x_m[i], b.px, b.py, b.pz, q);
      b.dynamic[q] = p.kinematic[i] ? 0.0 : 1.0;
      b.own_drag[q] = p.clump_index[i] < 0 ? 1.0 : 0.0;
    }
    const BodyScalars scalars{ p.mass_kg.data() + start,
                               p.radius_m.data() + start,
                               p.inv_mass_per_kg.data() + start,
                               p.inv_inertia_per_kgm2.data() + start,
                               p.rolling_resistance_nm.data() + start,
                               spin_stop + start,
                               drag ? radius_pow5 + start : nullptr };
    lanes(settings_.gravity_mps2, water, h, scalars, count, b);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t i = start + q;
      p.torque_nm[i] = vec3Of(laneVec(b.tx, b.ty, b.tz, q));
      p.body_force_n[i] = vec3Of(laneVec(b.bfx, b.bfy, b.bfz, q));
      p.body_torque_nm[i] = vec3Of(laneVec(b.btx, b.bty, b.btz, q));
      if (b.rolls[q] != 0.0)
        result.rolling_power_w -= b.rolling_power_w[q];
      if (b.dynamic[q] == 0.0)
      {
        result.boundary_power_w -= b.boundary_power_w[q];
        continue;
      }
      if (kick)
      {
        p.v_mps[i] = vec3Of(laneVec(b.vx, b.vy, b.vz, q));
        p.omega_radps[i] = vec3Of(laneVec(b.wx, b.wy, b.wz, q));
      }
      result.drag_power_w += b.drag_power_w[q];
      result.finite = result.finite && b.finite[q] != 0.0;
      result.max_speed_sq = std::max(result.max_speed_sq, b.speed_sq[q]);
    }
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

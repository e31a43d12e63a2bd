#include "ice_ridge_dem/engine/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "ice_ridge_dem/engine/pair_bond_kernel.h"
#include "ice_ridge_dem/engine/parallel.h"

namespace ice_ridge_dem
{
double recommendedTimeStepS(const std::vector<ParticleSpec>& particles, const Material& material, double fraction)
{
  if (particles.empty())
    return 0.0;
  const auto smallest = std::min_element(particles.begin(), particles.end(),
                                         [](const ParticleSpec& a, const ParticleSpec& b) { return a.radius_m < b.radius_m; });
  return fraction * rayleighTimeStepS(smallest->radius_m, material);
}

World::World(const WorldSettings& settings)
  : settings_(settings)
  , pair_params_(makeHertzMindlinParams(settings.particle_material, settings.particle_material,
                                        settings.clamp_normal_force))
  , neighbors_(settings.skin_m)
{
  if (!(settings_.time_step_s > 0.0))
    throw std::invalid_argument("World: time_step_s must be > 0");
}

std::size_t World::addParticle(const ParticleSpec& spec)
{
  forces_current_ = false;
  return particles_.add(spec, settings_.particle_material.density_kgpm3);
}

std::size_t World::addWall(const WallSpec& spec)
{
  WallSpec wall = spec;
  wall.axis.normalize();
  walls_.push_back(wall);
  wall_params_.push_back(
      makeHertzMindlinParams(settings_.particle_material, wall.material, settings_.clamp_normal_force));
  wall_offset_m_.push_back(Vec3::Zero());
  wall_velocity_mps_.push_back(Vec3::Zero());
  wall_force_n_.push_back(Vec3::Zero());
  wall_torque_nm_.push_back(Vec3::Zero());
  forces_current_ = false;
  wall_travel_since_build_m_ = 0.5 * settings_.skin_m;  // forces a rebuild
  return walls_.size() - 1;
}

// Velocity Verlet: half kick and drift, forces at the new positions, half kick.
void World::step()
{
  if (!forces_current_)
  {
    computeForces(false);
    if (!initial_energy_ && settings_.energy_check_interval > 0)
      initial_energy_ = energy();
  }
  kickAndDrift();
  computeForces(true);
  removeBrokenBonds();
  checkStability();
  ++step_count_;
}

void World::kickAndDrift()
{
  const double dt = settings_.time_step_s, h = 0.5 * dt;
  const double t_mid = time_s_ + h;
  ParticleStore& p = particles_;
  forEachChunk(p.size(), settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
    {
      if (p.kinematic[i])
      {
        p.v_mps[i] = p.schedules[p.schedule_index[i]].velocityAt(t_mid);
      }
      else
      {
        p.v_mps[i] += (h * p.inv_mass_per_kg[i]) * (p.force_n[i] + p.body_force_n[i]);
        p.omega_radps[i] += (h * p.inv_inertia_per_kgm2[i]) * (p.torque_nm[i] + p.body_torque_nm[i]);
      }
      p.x_m[i] += dt * p.v_mps[i];
    }
    // The rebuild test's displacements, while the positions are at hand in this thread's cache.
    drift_[chunk].max_sq_m2 = neighbors_.maxDisplacementSqM2(p, begin, end);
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

void World::computeForces(bool then_kick)
{
  updateNeighbors();
  const std::size_t n = particles_.size();
  // Chunk 1 covers particles from `first` on: its pairs and pair bonds have i (< j) there, its
  // wall contacts and wall bonds their particle. Every table is sorted by that particle.
  const std::size_t first = std::min(split_particle_, n);
  const auto split = [first](const std::vector<int>& sorted_particle) {
    const auto at = std::lower_bound(sorted_particle.begin(), sorted_particle.end(), static_cast<int>(first));
    return std::array<std::size_t, 3>{ 0, static_cast<std::size_t>(at - sorted_particle.begin()),
                                       sorted_particle.size() };
  };
  const auto pairs = split(contacts_.pairs.i), pair_bonds = split(pair_bonds_.i);
  const auto walls = split(contacts_.walls.particle), wall_bonds = split(wall_bonds_.i);
  // The first evaluation (t = 0) adds no history or bond increment: nothing has moved yet.
  const double increment_dt = then_kick ? settings_.time_step_s : 0.0;
  forEachChunk(kWorkChunks, settings_.threads, [&](int c, std::size_t, std::size_t) {
    LoadBuffer& out = loads_[c];
    out.reset(c == 0 ? 0 : first, n, walls_.size());
    addPairContacts(pairs[c], pairs[c + 1], out, increment_dt);
    addPairBonds(pair_bonds[c], pair_bonds[c + 1], out, increment_dt);
    addWallContacts(walls[c], walls[c + 1], out, increment_dt);
    addWallBonds(wall_bonds[c], wall_bonds[c + 1], out, increment_dt);
  });
  for (std::size_t w = 0; w < walls_.size(); ++w)
  {
    wall_force_n_[w] = loads_[0].wall_force_n[w] + loads_[1].wall_force_n[w];
    wall_torque_nm_[w] = loads_[0].wall_torque_nm[w] + loads_[1].wall_torque_nm[w];
  }
  gatherLoadsAndKick(then_kick);
  forces_current_ = true;
}

void World::LoadBuffer::reset(std::size_t first_particle, std::size_t particle_count, std::size_t wall_count)
{
  // gatherLoadsAndKick leaves the particle loads zero as it reads them: only a new layout (a
  // new split, new particles) needs filling.
  const std::size_t n = particle_count - first_particle;
  if (first != first_particle || force_n.size() != n)
  {
    first = first_particle;
    force_n.assign(n, Vec3::Zero());
    torque_nm.assign(n, Vec3::Zero());
    rolling_resistance_nm.assign(n, 0.0);
  }
  wall_force_n.assign(wall_count, Vec3::Zero());
  wall_torque_nm.assign(wall_count, Vec3::Zero());
  contact = ContactSums();
  bond_dissipated_j = 0.0;
  bonds_broken = 0;
}

void World::updateNeighbors()
{
  double max_drift_sq = 0.0;
  for (const Drift& drift : drift_)
    max_drift_sq = std::max(max_drift_sq, drift.max_sq_m2);
  const bool rebuild = drift_current_
                           ? neighbors_.needsRebuild(particles_.size(), max_drift_sq, wall_travel_since_build_m_)
                           : neighbors_.needsRebuild(particles_, wall_travel_since_build_m_);
  drift_current_ = false;
  if (!rebuild)
    return;
  neighbors_.proposePairs(particles_, proposed_);
  contacts_.replacePairs(proposed_, particles_);
  proposed_.clear();
  const double reach_extra = settings_.skin_m;
  for (std::size_t i = 0; i < particles_.size(); ++i)
  {
    if (particles_.kinematic[i])
      continue;
    for (std::size_t k = 0; k < walls_.size(); ++k)
    {
      const WallProximity w = wallProximity(walls_[k], wall_offset_m_[k], particles_.x_m[i]);
      if (w.distance_m < particles_.radius_m[i] + reach_extra)
        proposed_.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
  }
  contacts_.replaceWallCandidates(proposed_);
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  wall_travel_since_build_m_ = 0.0;

  // Chunk 1 starts at a particle such that its interactions (pairs and bonds by i < j, walls by
  // particle) touch only particles from that one on. The split halves the expected work, in
  // costs measured on the paper keel (units of an untouched candidate pair, about 1 ns): a
  // touching contact 6, a pair bond with its contact (SIMD kernel) 32, a geometry bond 45 (the
  // kernel plus the wall's proximity). It depends only on the state: deterministic.
  const PairContacts& pairs = contacts_.pairs;
  const WallContacts& wall_contacts = contacts_.walls;
  std::vector<double>& work = split_work_;
  work.assign(particles_.size() + 1, 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    work[pairs.i[k]] += pairs.bonded[k] ? 0.0 : pairs.touching[k] ? 6.0 : 1.0;
  for (std::size_t k = 0; k < wall_contacts.size(); ++k)
    work[wall_contacts.particle[k]] += wall_contacts.bonded[k] ? 0.0 : wall_contacts.touching[k] ? 6.0 : 1.5;
  for (int i : pair_bonds_.i)
    work[i] += 32.0;
  for (int i : wall_bonds_.i)
    work[i] += 45.0;
  double total = 0.0;
  for (double w : work)
    total += w;
  std::size_t split_particle = 0;
  for (double acc = 0.0; split_particle < particles_.size() && acc + work[split_particle] < 0.5 * total;)
    acc += work[split_particle++];
  split_particle_ = split_particle;
}

namespace
{
/// The loads on particle i summed in registers while consecutive bonds share it (the tables
/// are sorted by i), written once: no chain of read-modify-writes through one memory slot.
/// Plain doubles, filled from the kernel's columns: no vector built from scalars on the stack.
struct RunningLoads
{
  int particle = -1;
  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, rolling = 0.0;
  void add(const PairBondBlock& block, std::size_t q)
  {
    fx += block.fx[q], fy += block.fy[q], fz += block.fz[q];
    tx += block.tix[q], ty += block.tiy[q], tz += block.tiz[q];
    rolling += block.rolling_i[q];
  }
  template <typename Buffer>
  void flushInto(Buffer& out, std::size_t first, int next_particle)
  {
    if (particle >= 0)
    {
      const std::size_t a = static_cast<std::size_t>(particle) - first;
      double* force = out.force_n[a].data();
      double* torque = out.torque_nm[a].data();
      force[0] += fx, force[1] += fy, force[2] += fz;
      torque[0] += tx, torque[1] += ty, torque[2] += tz;
      out.rolling_resistance_nm[a] += rolling;
    }
    particle = next_particle;
    fx = fy = fz = tx = ty = tz = rolling = 0.0;
  }
};

/// A candidate that no longer touches forgets its tangential history.
inline void separate(std::vector<std::uint8_t>& touching, std::vector<Vec3>& tangential_history_m, std::size_t k)
{
  if (touching[k])
  {
    touching[k] = 0;
    tangential_history_m[k].setZero();
  }
}
}  // namespace

[[gnu::always_inline]] inline void World::LoadBuffer::addWallContact(std::size_t a, int w,
                                                                     const HertzMindlinParams& params,
                                                                     const ContactInput& input, double arm_m,
                                                                     const Vec3& lever_m, Vec3& tangential_history_m,
                                                                     double increment_dt, ContactSums& sums)
{
  const ContactOutput contact = hertzMindlinContact(params, input, tangential_history_m, increment_dt);
  const Vec3 force = contact.normal_force_n * input.normal + contact.tangential_force_n;
  force_n[a] += force;
  torque_nm[a] += arm_m * contact.tangential_force_n.cross(input.normal);
  rolling_resistance_nm[a] += rollingResistanceNm(params.rolling_friction, contact.elastic_normal_force_n, arm_m);
  wall_force_n[w] -= force;
  wall_torque_nm[w] -= lever_m.cross(force);
  sums.elastic_energy_j += contact.elastic_energy_j;
  sums.damping_power_w += contact.damping_power_w;
  sums.friction_power_w += contact.friction_power_w;
}

void World::addWallContacts(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  WallContacts& c = contacts_.walls;
  ContactSums sums;
  for (std::size_t k = begin; k < end; ++k)
  {
    if (c.bonded[k])
      continue;  // evaluated by the wall bond loop
    const int i = c.particle[k], w = c.wall[k];
    const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
    const double overlap = p.radius_m[i] - prox.distance_m;
    if (overlap <= 0.0)
    {
      separate(c.touching, c.tangential_history_m, k);
      continue;
    }
    c.touching[k] = 1;
    const double arm = p.radius_m[i] - 0.5 * overlap;
    const Vec3 v_rel = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(prox.normal);
    const ContactInput in{ prox.normal, overlap, v_rel, p.radius_m[i], p.mass_kg[i] };
    const Vec3 lever = p.x_m[i] - arm * prox.normal - (walls_[w].point_m + wall_offset_m_[w]);
    out.addWallContact(static_cast<std::size_t>(i) - out.first, w, wall_params_[w], in, arm, lever,
                       c.tangential_history_m[k], increment_dt, sums);
  }
  out.contact += sums;
}

// One pass per particle: sums the chunks' loads in chunk order, turns the rolling resistance into
// a torque that cannot reverse the spin within a step (anti-chatter guard), adds the body loads
// (gravity, buoyancy, drag, external force), and gives the closing half kick.
void World::gatherLoadsAndKick(bool kick)
{
  ParticleStore& p = particles_;
  const double dt = settings_.time_step_s, h = 0.5 * dt;
  const Vec3 g = settings_.gravity_mps2;
  const double g_down = -g.z();
  LoadBuffer &first = loads_[0], &second = loads_[1];
  if (spin_stop_nms_.size() != p.size() || spin_stop_time_step_s_ != dt)
  {
    spin_stop_nms_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      spin_stop_nms_[i] = p.inertia_kgm2[i] / dt;
    spin_stop_time_step_s_ = dt;
  }
  forEachChunk(p.size(), settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    PassResult result;
    for (std::size_t i = begin; i < end; ++i)
    {
      // Read and clear: the next evaluation starts from zero loads without a separate pass.
      Vec3 force = first.force_n[i], torque = first.torque_nm[i];
      double rolling = first.rolling_resistance_nm[i];
      first.force_n[i].setZero();
      first.torque_nm[i].setZero();
      first.rolling_resistance_nm[i] = 0.0;
      if (i >= second.first)
      {
        const std::size_t s = i - second.first;
        force += second.force_n[s];
        torque += second.torque_nm[s];
        rolling += second.rolling_resistance_nm[s];
        second.force_n[s].setZero();
        second.torque_nm[s].setZero();
        second.rolling_resistance_nm[s] = 0.0;
      }
      if (rolling > 0.0 && !p.kinematic[i])
      {
        const Vec3 tau = rollingFrictionTorqueNm(rolling, p.omega_radps[i], spin_stop_nms_[i]);
        torque += tau;
        result.rolling_power_w -= tau.dot(p.omega_radps[i]);
      }
      p.force_n[i] = force;
      p.torque_nm[i] = torque;
      p.rolling_resistance_nm[i] = rolling;

      Vec3 body_force = p.mass_kg[i] * g + p.external_force_n[i];
      Vec3 body_torque = Vec3::Zero();
      if (settings_.water)
      {
        const Water& water = *settings_.water;
        const double z = p.x_m[i].z(), r = p.radius_m[i];
        body_force.z() += buoyancyForceN(water, g_down, z, r);
        if (water.drag_coefficient > 0.0)
        {
          const Vec3 drag = dragForceN(water, z, r, p.v_mps[i]);
          body_torque = dragTorqueNm(water, z, r, p.omega_radps[i]);
          body_force += drag;
          if (!p.kinematic[i])
            result.drag_power_w -= drag.dot(p.v_mps[i]) + body_torque.dot(p.omega_radps[i]);
        }
      }
      p.body_force_n[i] = body_force;
      p.body_torque_nm[i] = body_torque;

      if (p.kinematic[i])
      {
        // The work a kinematic body does on the rest, through its motion and its spin.
        result.boundary_power_w -= force.dot(p.v_mps[i]) + torque.dot(p.omega_radps[i]);
        continue;
      }
      if (kick)
      {
        p.v_mps[i] += (h * p.inv_mass_per_kg[i]) * (force + body_force);
        p.omega_radps[i] += (h * p.inv_inertia_per_kgm2[i]) * (torque + body_torque);
      }
      const double speed_sq = p.v_mps[i].squaredNorm();
      result.finite = result.finite && std::isfinite(speed_sq) && p.x_m[i].allFinite() && p.omega_radps[i].allFinite();
      result.max_speed_sq = std::max(result.max_speed_sq, speed_sq);
    }
    passes_[chunk] = result;
  });

  double drag_power = 0.0, rolling_power = 0.0, boundary_power = 0.0;
  elastic_energy_j_ = 0.0;
  double damping_power = 0.0, friction_power = 0.0, bond_dissipated = 0.0;
  for (int c = 0; c < kWorkChunks; ++c)
  {
    bond_dissipated += loads_[c].bond_dissipated_j;
    drag_power += passes_[c].drag_power_w;
    rolling_power += passes_[c].rolling_power_w;
    boundary_power += passes_[c].boundary_power_w;
    elastic_energy_j_ += loads_[c].contact.elastic_energy_j;
    damping_power += loads_[c].contact.damping_power_w;
    friction_power += loads_[c].contact.friction_power_w;
  }
  // A moving wall does work on the particles: power = -(load on the wall) . its velocity.
  for (std::size_t w = 0; w < walls_.size(); ++w)
    boundary_power -= wall_force_n_[w].dot(wall_velocity_mps_[w]);
  if (!kick)
    return;  // the t = 0 evaluation: no step has passed, no energy has flowed
  accumulated_.bond_dissipated_j += bond_dissipated;
  accumulated_.damping_dissipated_j += damping_power * dt;
  accumulated_.friction_dissipated_j += friction_power * dt;
  accumulated_.rolling_dissipated_j += rolling_power * dt;
  accumulated_.drag_dissipated_j += drag_power * dt;
  accumulated_.boundary_work_j += boundary_power * dt;
}

void World::checkStability()
{
  const ParticleStore& p = particles_;
  const double max_sq = settings_.max_speed_mps * settings_.max_speed_mps;
  const bool ok = passes_[0].finite && passes_[1].finite && passes_[0].max_speed_sq <= max_sq &&
                  passes_[1].max_speed_sq <= max_sq;
  for (std::size_t i = 0; !ok && i < p.size(); ++i)
  {
    const double speed_sq = p.v_mps[i].squaredNorm();
    const bool finite = p.x_m[i].allFinite() && std::isfinite(speed_sq) && p.omega_radps[i].allFinite();
    if (finite && speed_sq <= max_sq)
      continue;
    std::ostringstream msg;
    msg << "unstable run at t = " << time_s_ << " s (step " << step_count_ << "): particle " << p.id[i];
    if (!finite)
      msg << " has a non-finite position or velocity";
    else
      msg << " moves at " << std::sqrt(speed_sq) << " m/s, above max_speed_mps = " << settings_.max_speed_mps;
    msg << "; the time step " << settings_.time_step_s << " s is probably too large for the stiffness";
    throw InstabilityError(msg.str());
  }
  if (settings_.energy_check_interval > 0 && step_count_ % settings_.energy_check_interval == 0)
    checkEnergyGrowth();
}

// An integrator that has gone unstable creates energy. The guard allows the ledger's balance to
// grow by at most every legitimate energy flow together (initial kinetic energy, potential energy
// released, energy dissipated, boundary work) plus 1 J: far beyond integration error and the
// small non-conservation of the total-form Mindlin spring, far below a blow-up.
void World::checkEnergyGrowth()
{
  const EnergyReport now = energy();
  if (!initial_energy_)
  {
    initial_energy_ = now;
    return;
  }
  const EnergyReport& e0 = *initial_energy_;
  const double created = now.balanceJ() - e0.balanceJ();
  const double dissipated = now.damping_dissipated_j + now.friction_dissipated_j + now.rolling_dissipated_j +
                            now.drag_dissipated_j;
  const double allowance =
      1.0 + e0.kinetic_j + std::abs(now.potential_j - e0.potential_j) + dissipated + std::abs(now.boundary_work_j);
  if (std::isfinite(created) && created <= allowance)
    return;
  std::ostringstream msg;
  msg << "unstable run at t = " << time_s_ << " s (step " << step_count_ << "): the energy grew by " << created
      << " J, more than the " << allowance << " J that entered or was released; the time step "
      << settings_.time_step_s << " s is probably too large for the stiffness";
  throw InstabilityError(msg.str());
}

namespace
{
/// Loads one bond transmits to particle i after this step's update.
struct BondLoads
{
  Vec3 force_n = Vec3::Zero();   ///< on i, at the bond centre
  Vec3 moment_nm = Vec3::Zero(); ///< pure moment on i (twist and bending)
  double dissipated_j = 0.0;     ///< released by this step's damage (all that was left on failure)
  bool broken = false;
};

/// What the bond pipeline needs of the parameters, computed once per loop.
struct BondConstants
{
  explicit BondConstants(const BondParams& p)
    : params(p)
    , s_n(p.normal_stiffness_npm3)
    , s_t(p.shear_factor * p.normal_stiffness_npm3)
    , inverse_shear_factor_sq(p.shear_factor > 0.0 ? 1.0 / (p.shear_factor * p.shear_factor) : 0.0)
  {
  }
  const BondParams& params;
  double s_n, s_t, inverse_shear_factor_sq;
};

/// The end of the bond pipeline once the trial loads have their increment: the effective stress
/// and cohesive damage, then the damaged loads the bond transmits along `normal`. The exact stress
/// (three square roots) is evaluated only when the cheap bound cannot rule out damage.
inline BondLoads finishBond(BondTable& table, std::size_t k, const BondConstants& bc, const BondTrial& trial,
                            const Vec3& normal)
{
  BondLoads out;
  const BondSection section = table.section(k);
  const BondParams& params = bc.params;
  const double threshold = bondDamageThresholdPa(table.damageState(k), bc.s_n, table.strength_pa[k]);
  if (!bondStressSurelyAtMost(trial, section, bc.inverse_shear_factor_sq, params.compression_counts, threshold))
  {
    const double stress = bondEffectiveStressPa(trial, section, params.shear_factor, params.compression_counts);
    const BondDamage before = table.damageState(k);
    const BondDamage after =
        updateBondDamage(before, stress, bc.s_n, table.strength_pa[k], params.dissipation_distance_m);
    table.setDamageState(k, after);
    // Secant damage at fixed deformation releases (D_new - D_old) of the undamaged energy.
    if (after.damage != before.damage)
      out.dissipated_j = (after.damage - before.damage) * bondElasticEnergyJ(trial, section, bc.s_n, bc.s_t, 0.0);
    if (after.state == BondStatus::Broken)
    {
      out.broken = true;
      return out;
    }
  }
  const double intact = 1.0 - table.damage[k];
  out.force_n = intact * (trial.shear_force_n - trial.normal_force_n * normal);
  out.moment_nm = intact * (trial.twist_moment_nm * normal + trial.bending_moment_nm);
  return out;
}

/// The whole bond pipeline of one bond (the scalar path, for geometry bonds): rotate the stored
/// loads with the contact, add this step's increment, then finishBond.
inline BondLoads updateBond(BondTable& table, std::size_t k, const BondConstants& bc, const Vec3& normal,
                            const Vec3& relative_velocity_mps, const Vec3& relative_angular_velocity_radps,
                            double increment_dt)
{
  BondTrial trial = table.trial(k);
  rotateBondTrial(trial, table.frameNormal(k), normal);
  table.setFrameNormal(k, normal);
  incrementBondTrial(trial, table.section(k), bc.s_n, bc.s_t, normal, relative_velocity_mps,
                     relative_angular_velocity_radps, increment_dt);
  table.setTrial(k, trial);
  return finishBond(table, k, bc, trial, normal);
}

/// The kernel's constants for contacts with `contact` parameters.
PairBondKernelParams kernelParams(const HertzMindlinParams& contact, const BondConstants& bc, double increment_dt)
{
  return PairBondKernelParams{ contact.youngs_modulus_eff_pa,
                               contact.shear_modulus_eff_pa,
                               contact.damping_factor,
                               contact.tangential_damping_ratio,
                               contact.friction,
                               contact.rolling_friction,
                               contact.clamp_normal_force,
                               bc.s_n,
                               bc.s_t,
                               bc.inverse_shear_factor_sq,
                               bc.params.compression_counts,
                               increment_dt,
                               kBondBoundMargin };
}

/// The bond table's columns from bond `start` on.
PairBondColumns bondColumns(BondTable& b, std::size_t start)
{
  // Field by field, by name: a column added to PairBondColumns cannot shift the others.
  PairBondColumns c{};
  c.normal_force = b.normal_force_n.data() + start, c.twist = b.twist_moment_nm.data() + start;
  c.shear_x = b.shear_force_x_n.data() + start, c.shear_y = b.shear_force_y_n.data() + start;
  c.shear_z = b.shear_force_z_n.data() + start;
  c.bend_x = b.bending_moment_x_nm.data() + start, c.bend_y = b.bending_moment_y_nm.data() + start;
  c.bend_z = b.bending_moment_z_nm.data() + start;
  c.frame_x = b.normal_x.data() + start, c.frame_y = b.normal_y.data() + start, c.frame_z = b.normal_z.data() + start;
  c.area = b.area_m2.data() + start, c.bending_inertia = b.bending_inertia_m4.data() + start;
  c.polar_inertia = b.polar_inertia_m4.data() + start, c.inverse_area = b.inverse_area_per_m2.data() + start;
  c.inverse_area_radius = b.inverse_area_radius_per_m3.data() + start;
  c.max_separation = b.max_separation_m.data() + start, c.damage = b.damage.data() + start;
  c.strength = b.strength_pa.data() + start;
  c.has_contact = b.has_contact.data() + start, c.radius_eff = b.contact_radius_eff_m.data() + start;
  c.mass_eff = b.contact_mass_eff_kg.data() + start;
  c.history_x = b.history_x_m.data() + start, c.history_y = b.history_y_m.data() + start;
  c.history_z = b.history_z_m.data() + start, c.touching = b.touching.data() + start;
  return c;
}

bool sameContactLaw(const HertzMindlinParams& a, const HertzMindlinParams& b)
{
  return a.youngs_modulus_eff_pa == b.youngs_modulus_eff_pa && a.shear_modulus_eff_pa == b.shear_modulus_eff_pa &&
         a.damping_factor == b.damping_factor && a.friction == b.friction &&
         a.rolling_friction == b.rolling_friction && a.clamp_normal_force == b.clamp_normal_force &&
         a.tangential_damping_ratio == b.tangential_damping_ratio;
}

/// Lane q after the kernel, where the bound asked for the exact stress: the damage update, and
/// the lane's bond loads and pair loads formed again from the damaged (or, broken, zero) bond.
inline void finishLaneExactly(PairBondBlock& block, std::size_t q, BondTable& b, std::size_t k,
                              const BondConstants& bc, double& dissipated_j, std::size_t& broken)
{
  const Vec3 n = b.frameNormal(k);
  const BondLoads loads = finishBond(b, k, bc, b.trial(k), n);
  dissipated_j += loads.dissipated_j;
  broken += loads.broken ? 1 : 0;
  block.fbx[q] = loads.force_n.x(), block.fby[q] = loads.force_n.y(), block.fbz[q] = loads.force_n.z();
  block.mx[q] = loads.moment_nm.x(), block.my[q] = loads.moment_nm.y(), block.mz[q] = loads.moment_nm.z();
  combinePairLoads(block, q, n.x(), n.y(), n.z());
}

/// Fills lane q of the kernel's block: the pair's offset, radii, relative velocity and spins.
template <typename Block>
inline void setLane(Block& block, std::size_t q, const Vec3& d, double radius_i_m, double radius_j_m, const Vec3& dv,
                    const Vec3& wi, const Vec3& wj)
{
  block.dx[q] = d.x(), block.dy[q] = d.y(), block.dz[q] = d.z();
  block.radius_i[q] = radius_i_m, block.radius_j[q] = radius_j_m;
  block.dvx[q] = dv.x(), block.dvy[q] = dv.y(), block.dvz[q] = dv.z();
  block.wix[q] = wi.x(), block.wiy[q] = wi.y(), block.wiz[q] = wi.z();
  block.wjx[q] = wj.x(), block.wjy[q] = wj.y(), block.wjz[q] = wj.z();
}

/// Lane q's contact energy terms into the sums.
template <typename Block, typename Sums>
inline void addLaneEnergy(const Block& block, std::size_t q, Sums& sums)
{
  sums.elastic_energy_j += block.elastic_energy[q];
  sums.damping_power_w += block.damping_power[q];
  sums.friction_power_w += block.friction_power[q];
}

/// Lane q's loads from a kernel's columns onto buffer slot a of particle i ...
template <typename Buffer, typename Block>
inline void addLaneLoadsOnI(Buffer& out, std::size_t a, const Block& block, std::size_t q)
{
  double* force = out.force_n[a].data();
  double* torque = out.torque_nm[a].data();
  force[0] += block.fx[q], force[1] += block.fy[q], force[2] += block.fz[q];
  torque[0] += block.tix[q], torque[1] += block.tiy[q], torque[2] += block.tiz[q];
  out.rolling_resistance_nm[a] += block.rolling_i[q];
}

/// ... and onto slot e of its partner j (the force reversed).
template <typename Buffer, typename Block>
inline void addLaneLoadsOnJ(Buffer& out, std::size_t e, const Block& block, std::size_t q)
{
  double* force = out.force_n[e].data();
  double* torque = out.torque_nm[e].data();
  force[0] -= block.fx[q], force[1] -= block.fy[q], force[2] -= block.fz[q];
  torque[0] += block.tjx[q], torque[1] += block.tjy[q], torque[2] += block.tjz[q];
  out.rolling_resistance_nm[e] += block.rolling_j[q];
}

/// A bond's contact state goes back to its pair's candidate (without one, the pair is beyond the
/// skin and its state is empty), and the candidate back to the contact loop.
template <typename Contacts>
void handContactBack(const BondTable& bonds, std::size_t k, Contacts& contacts)
{
  if (const int c = bonds.contact[k]; c >= 0)
  {
    contacts.bonded[c] = 0;
    contacts.touching[c] = bonds.touching[k] != 0.0 ? 1 : 0;
    contacts.tangential_history_m[c] = bonds.history(k);
  }
}

/// A new bond takes over the contact state of its pair's candidate (if any): a touching pair
/// keeps its Mindlin history across the formation.
void takeOverContacts(BondTable& bonds, const std::vector<std::uint8_t>& touching,
                      const std::vector<Vec3>& tangential_history_m)
{
  for (std::size_t k = 0; k < bonds.size(); ++k)
    if (const int c = bonds.contact[k]; c >= 0)
      bonds.setContactState(k, touching[c] != 0, tangential_history_m[c]);
}
}  // namespace

// Touching pairs go to the SIMD contact kernel (pair_bond_kernel.h) in blocks, and their loads
// are added in candidate order.
void World::addPairContacts(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  PairContacts& c = contacts_.pairs;
  const std::size_t first = out.first;
  const PairBondKernelParams kernel = kernelParams(pair_params_, BondConstants(bond_params_), increment_dt);
  if (out.contact_block.empty())
    out.contact_block.resize(1);
  PairContactBlock& block = out.contact_block.front();
  std::array<std::size_t, kBondBlock> candidate;
  std::size_t count = 0;
  ContactSums sums;
  const auto flush = [&]() {
    pairContactKernel(kernel, block, count);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = candidate[q];
      c.tangential_history_m[k] = Vec3(block.hx[q], block.hy[q], block.hz[q]);
      addLaneLoadsOnI(out, static_cast<std::size_t>(c.i[k]) - first, block, q);
      addLaneLoadsOnJ(out, static_cast<std::size_t>(c.j[k]) - first, block, q);
      addLaneEnergy(block, q, sums);
    }
    count = 0;
  };
  for (std::size_t k = begin; k < end; ++k)
  {
    if (c.bonded[k])
      continue;  // evaluated by the bond loop
    const int i = c.i[k], j = c.j[k];
    const Vec3 d = p.x_m[i] - p.x_m[j];
    const double r_sum = p.radius_m[i] + p.radius_m[j];
    if (d.squaredNorm() >= r_sum * r_sum)
    {
      separate(c.touching, c.tangential_history_m, k);
      continue;
    }
    c.touching[k] = 1;
    setLane(block, count, d, p.radius_m[i], p.radius_m[j], p.v_mps[i] - p.v_mps[j], p.omega_radps[i],
            p.omega_radps[j]);
    block.radius_eff[count] = c.radius_eff_m[k];
    block.mass_eff[count] = c.mass_eff_kg[k];
    const Vec3& h = c.tangential_history_m[k];
    block.hx[count] = h.x(), block.hy[count] = h.y(), block.hz[count] = h.z();
    candidate[count++] = k;
    if (count == kBondBlock)
      flush();
  }
  flush();
  out.contact += sums;
}

std::size_t World::formBonds(const BondParams& params, double gap_m)
{
  bond_params_ = params;
  // Bonds formed before hand their pairs' contacts back first (those bonded again take them over
  // again below).
  for (std::size_t k = 0; k < pair_bonds_.size(); ++k)
    handContactBack(pair_bonds_, k, contacts_.pairs);
  for (std::size_t k = 0; k < wall_bonds_.size(); ++k)
    handContactBack(wall_bonds_, k, contacts_.walls);
  pair_bonds_ = BondTable();
  wall_bonds_ = BondTable();
  const double tolerance_m = 1e-9;  // pairs placed exactly touching still bond despite round-off
  const ParticleStore& p = particles_;
  NeighborSearch search(gap_m + tolerance_m);
  std::vector<ParticlePair> pairs;
  search.proposePairs(p, pairs, true);
  for (const ParticlePair& pair : pairs)
  {
    const Vec3 d = p.x_m[pair.first] - p.x_m[pair.second];
    const double r_min = std::min(p.radius_m[pair.first], p.radius_m[pair.second]);
    pair_bonds_.add(pair.first, pair.second, bondSection(params.disk_scale * r_min), params.strength_pa, d.normalized(),
                    !(p.kinematic[pair.first] && p.kinematic[pair.second]),
                    effectiveRadiusM(p.radius_m[pair.first], p.radius_m[pair.second]),
                    pairMassEffKg(p.inv_mass_per_kg[pair.first], p.inv_mass_per_kg[pair.second]));
  }
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    for (std::size_t w = 0; w < walls_.size(); ++w)
    {
      if (!walls_[w].bonded)
        continue;
      const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
      if (prox.distance_m - p.radius_m[i] <= gap_m + tolerance_m)
        wall_bonds_.add(static_cast<int>(i), static_cast<int>(w), bondSection(params.disk_scale * p.radius_m[i]),
                        params.geometry_strength_factor * params.strength_pa, prox.normal, !p.kinematic[i],
                        p.radius_m[i], p.mass_kg[i]);
    }
  }
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  takeOverContacts(pair_bonds_, contacts_.pairs.touching, contacts_.pairs.tangential_history_m);
  takeOverContacts(wall_bonds_, contacts_.walls.touching, contacts_.walls.tangential_history_m);
  forces_current_ = false;
  return pair_bonds_.size() + wall_bonds_.size();
}

double World::bondStableTimeStepS() const
{
  const ParticleStore& p = particles_;
  const double s_n = bond_params_.normal_stiffness_npm3, s_t = bond_params_.shear_factor * s_n;
  std::vector<double> stiffness(p.size(), 0.0);
  const auto add = [&](const BondTable& table, bool pairs) {
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      const double k_sum = (s_n + 3.5 * s_t) * table.area_m2[k];
      stiffness[table.i[k]] += k_sum;
      if (pairs)
        stiffness[table.j[k]] += k_sum;
    }
  };
  add(pair_bonds_, true);
  add(wall_bonds_, false);
  double omega_sq_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    omega_sq_max = std::max(omega_sq_max, 2.0 * p.inv_mass_per_kg[i] * stiffness[i]);
  return omega_sq_max > 0.0 ? 2.0 / std::sqrt(omega_sq_max) : std::numeric_limits<double>::infinity();
}

void World::setTimeStepS(double time_step_s)
{
  if (!(time_step_s > 0.0))
    throw std::invalid_argument("World: time_step_s must be > 0");
  settings_.time_step_s = time_step_s;
}

// Particle pairs hold most bonds, so their loop runs the SIMD kernel (pair_bond_kernel.h) in
// blocks: gather the pairs' state, the kernel, then each bond finished and scattered in order.
void World::addPairBonds(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = pair_bonds_;
  const BondConstants constants(bond_params_);
  const PairBondKernelParams kernel = kernelParams(pair_params_, constants, increment_dt);
  if (out.bond_block.empty())
    out.bond_block.resize(1);
  PairBondBlock& block = out.bond_block.front();
  // Chunk sums live in locals: the buffers of the two threads may share a cache line.
  double dissipated_j = 0.0;
  std::size_t broken = 0;
  const std::size_t first = out.first;
  ContactSums sums;
  RunningLoads on_i;
  for (std::size_t start = begin; start < end; start += kBondBlock)
  {
    const std::size_t count = std::min(kBondBlock, end - start);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      const int i = b.i[k], j = b.j[k];
      const Vec3 d = p.x_m[i] - p.x_m[j], dv = p.v_mps[i] - p.v_mps[j];
      setLane(block, q, d, p.radius_m[i], p.radius_m[j], dv, p.omega_radps[i], p.omega_radps[j]);
    }
    pairBondKernel(kernel, block, bondColumns(b, start), count);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      if (block.needs_exact[q] != 0.0)
        finishLaneExactly(block, q, b, k, constants, dissipated_j, broken);
      addLaneEnergy(block, q, sums);
      if (b.i[k] != on_i.particle)
        on_i.flushInto(out, first, b.i[k]);
      on_i.add(block, q);
      addLaneLoadsOnJ(out, static_cast<std::size_t>(b.j[k]) - first, block, q);
    }
  }
  on_i.flushInto(out, first, -1);
  out.contact += sums;
  out.bond_dissipated_j += dissipated_j;
  out.bonds_broken += broken;
}

// Geometry bonds run the pair kernel too, with the wall as a partner of radius 0 at the centre's
// distance along the wall normal: runs of bonds with one contact law (one wall material) and the
// particle centre outside the wall. A centre inside the solid or within a micrometre of its surface
// (a wrecked run) takes the scalar path.
void World::addWallBonds(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = wall_bonds_;
  const BondConstants constants(bond_params_);
  if (out.bond_block.empty())
    out.bond_block.resize(1);
  PairBondBlock& block = out.bond_block.front();
  // Chunk sums live in locals: the buffers of the two threads may share a cache line.
  double dissipated_j = 0.0;
  std::size_t broken = 0;
  ContactSums sums;
  const auto wall_reference = [&](int w) { return Vec3(walls_[w].point_m + wall_offset_m_[w]); };
  for (std::size_t start = begin; start < end;)
  {
    const HertzMindlinParams& law = wall_params_[b.j[start]];
    std::size_t count = 0;
    for (; count < kBondBlock && start + count < end; ++count)
    {
      const std::size_t k = start + count;
      const int i = b.i[k], w = b.j[k];
      if (!sameContactLaw(wall_params_[w], law))
        break;
      const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
      if (!(prox.distance_m > 1e-6 * p.radius_m[i]))
        break;  // the centre at or inside the surface: the normal is not |d|'s to give
      const Vec3 d = prox.distance_m * prox.normal, dv = p.v_mps[i] - wall_velocity_mps_[w];
      setLane(block, count, d, p.radius_m[i], 0.0, dv, p.omega_radps[i], Vec3::Zero());
    }
    if (count == 0)
    {
      addWallBondScalar(start, out, increment_dt, sums, dissipated_j, broken);
      ++start;
      continue;
    }
    pairBondKernel(kernelParams(law, constants, increment_dt), block, bondColumns(b, start), count);
    for (std::size_t q = 0; q < count; ++q)
    {
      const std::size_t k = start + q;
      const int i = b.i[k], w = b.j[k];
      if (block.needs_exact[q] != 0.0)
        finishLaneExactly(block, q, b, k, constants, dissipated_j, broken);
      addLaneEnergy(block, q, sums);
      addLaneLoadsOnI(out, static_cast<std::size_t>(i) - out.first, block, q);
      const Vec3 force(block.fx[q], block.fy[q], block.fz[q]);
      const Vec3 lever = p.x_m[i] - block.arm_i[q] * b.frameNormal(k) - wall_reference(w);
      out.wall_force_n[w] -= force;
      out.wall_torque_nm[w] -= lever.cross(force) + Vec3(block.mx[q], block.my[q], block.mz[q]);
    }
    start += count;
  }
  out.contact += sums;
  out.bond_dissipated_j += dissipated_j;
  out.bonds_broken += broken;
}

void World::addWallBondScalar(std::size_t k, LoadBuffer& out, double increment_dt, ContactSums& sums,
                              double& dissipated_j, std::size_t& broken)
{
  const ParticleStore& p = particles_;
  BondTable& b = wall_bonds_;
  const BondConstants constants(bond_params_);
  const int i = b.i[k], w = b.j[k];
  const std::size_t a = static_cast<std::size_t>(i) - out.first;
  const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
  const double overlap = p.radius_m[i] - prox.distance_m;
  const double arm = p.radius_m[i] - 0.5 * overlap;
  const Vec3 v_rel = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(prox.normal);
  const Vec3 lever = p.x_m[i] - arm * prox.normal - (walls_[w].point_m + wall_offset_m_[w]);
  // The bond holds its pair's contact state (a geometry bond with no wall candidate is beyond
  // the skin and does not touch, unless its particle is kinematic: no contact at all).
  Vec3 history = Vec3::Zero();
  const bool touching = overlap > 0.0 && b.has_contact[k] != 0.0;
  if (touching)
  {
    history = b.history(k);
    const ContactInput in{ prox.normal, overlap, v_rel, b.contact_radius_eff_m[k], b.contact_mass_eff_kg[k] };
    out.addWallContact(a, w, wall_params_[w], in, arm, lever, history, increment_dt, sums);
  }
  b.setContactState(k, touching, history);
  const BondLoads loads = updateBond(b, k, constants, prox.normal, v_rel, p.omega_radps[i], increment_dt);
  dissipated_j += loads.dissipated_j;
  if (loads.broken)
  {
    ++broken;
    return;
  }
  out.force_n[a] += loads.force_n;
  out.torque_nm[a] += loads.moment_nm + arm * loads.force_n.cross(prox.normal);
  out.wall_force_n[w] -= loads.force_n;
  out.wall_torque_nm[w] -= lever.cross(loads.force_n) + loads.moment_nm;
}

// Bonds that failed in this step leave the tables here, at the end of the step, and only here.
void World::removeBrokenBonds()
{
  if (loads_[0].bonds_broken + loads_[1].bonds_broken == 0)
    return;  // the bond loops count failures, so a step without one scans nothing
  // Each failed bond is recorded and hands its contact back to the contact loops.
  const auto record = [&](const BondTable& table, bool pairs) {
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      if (table.state[k] != BondStatus::Broken)
        continue;
      if (pairs)
        handContactBack(table, k, contacts_.pairs);
      else
        handContactBack(table, k, contacts_.walls);
      BrokenBond broken;
      broken.id_a = particles_.id[table.i[k]];
      broken.id_b = pairs ? particles_.id[table.j[k]] : -1;
      broken.wall = pairs ? -1 : table.j[k];
      broken.time_s = time_s_;
      broken_bonds_.push_back(broken);
    }
  };
  record(pair_bonds_, true);
  record(wall_bonds_, false);
  pair_bonds_.removeBroken();
  wall_bonds_.removeBroken();
}

std::size_t World::touchingContactCount() const
{
  std::size_t count = contacts_.unbondedTouchingCount();
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
    for (double t : table->touching)
      count += t != 0.0 ? 1 : 0;
  return count;
}

BondCounts World::bondCounts() const
{
  BondCounts counts;
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
    for (BondStatus state : table->state)
      (state == BondStatus::Softening ? counts.softening : counts.intact) += 1;
  counts.broken = broken_bonds_.size();
  return counts;
}

EnergyReport World::energy() const
{
  EnergyReport e = accumulated_;
  const ParticleStore& p = particles_;
  const Vec3& g = settings_.gravity_mps2;
  e.kinetic_j = 0.0;
  e.potential_j = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.kinematic[i])
      continue;
    e.kinetic_j += 0.5 * p.mass_kg[i] * p.v_mps[i].squaredNorm() + 0.5 * p.inertia_kgm2[i] * p.omega_radps[i].squaredNorm();
    e.potential_j -= (p.mass_kg[i] * g + p.external_force_n[i]).dot(p.x_m[i]);
    if (settings_.water)
      e.potential_j += buoyancyPotentialJ(*settings_.water, -g.z(), p.x_m[i].z(), p.radius_m[i]);
  }
  e.elastic_j = elastic_energy_j_;
  const double s_n = bond_params_.normal_stiffness_npm3, s_t = bond_params_.shear_factor * s_n;
  e.bond_elastic_j = 0.0;
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
    for (std::size_t k = 0; k < table->size(); ++k)
      e.bond_elastic_j += bondElasticEnergyJ(table->trial(k), table->section(k), s_n, s_t, table->damage[k]);

  return e;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/engine/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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
  forEachChunk(p.size(), settings_.threads, [&](int, std::size_t begin, std::size_t end) {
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
  });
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
  const PairContacts& pairs = contacts_.pairs;
  // Chunk 1 covers particles from `first` on: its contact pairs and bonds have i (< j) there.
  const std::size_t first = std::min(split_particle_, n);
  const std::size_t contact_split[3] = { 0, pair_split_, pairs.size() };
  const std::size_t bond_split[3] = {
    0, static_cast<std::size_t>(std::lower_bound(pair_bonds_.i.begin(), pair_bonds_.i.end(), static_cast<int>(first)) -
                                pair_bonds_.i.begin()),
    pair_bonds_.size()
  };
  // The first evaluation (t = 0) adds no history or bond increment: nothing has moved yet.
  const double increment_dt = then_kick ? settings_.time_step_s : 0.0;
  forEachChunk(kWorkChunks, settings_.threads, [&](int c, std::size_t, std::size_t) {
    loads_[c].reset(c == 0 ? 0 : first, n);
    addPairContacts(contact_split[c], contact_split[c + 1], loads_[c], increment_dt);
    addPairBonds(bond_split[c], bond_split[c + 1], loads_[c], increment_dt);
  });
  addWallContacts(increment_dt);
  addWallBonds(increment_dt);
  gatherLoadsAndKick(then_kick);
  forces_current_ = true;
}

void World::LoadBuffer::reset(std::size_t first_particle, std::size_t particle_count)
{
  first = first_particle;
  const std::size_t n = particle_count - first_particle;
  force_n.assign(n, Vec3::Zero());
  torque_nm.assign(n, Vec3::Zero());
  rolling_resistance_nm.assign(n, 0.0);
  elastic_energy_j = damping_power_w = friction_power_w = 0.0;
  bond_dissipated_j = 0.0;
  bonds_broken = 0;
}

void World::updateNeighbors()
{
  if (!neighbors_.needsRebuild(particles_, wall_travel_since_build_m_))
    return;
  neighbors_.proposePairs(particles_, proposed_);
  contacts_.replacePairs(proposed_, particles_);
  // Chunk 1 starts at the first pair of a particle, so that its pairs and bonds (i < j, sorted by
  // i) touch only particles from that one on. The split halves the expected work: a touching pair
  // or a bond costs about four untouched pairs. It depends only on the state: deterministic.
  const PairContacts& pairs = contacts_.pairs;
  std::vector<double>& work = split_work_;
  work.assign(particles_.size() + 1, 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    work[pairs.i[k]] += pairs.touching[k] ? 4.0 : 1.0;
  for (int i : pair_bonds_.i)
    work[i] += 4.0;
  double total = 0.0;
  for (double w : work)
    total += w;
  std::size_t split_particle = 0;
  for (double acc = 0.0; split_particle < particles_.size() && acc + work[split_particle] < 0.5 * total;)
    acc += work[split_particle++];
  pair_split_ = static_cast<std::size_t>(
      std::lower_bound(pairs.i.begin(), pairs.i.end(), static_cast<int>(split_particle)) - pairs.i.begin());
  split_particle_ = split_particle;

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
  wall_travel_since_build_m_ = 0.0;
}

void World::addPairContacts(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  PairContacts& c = contacts_.pairs;
  const double dt = increment_dt;
  const double mu_r = pair_params_.rolling_friction;
  const std::size_t first = out.first;
  double elastic = 0.0, damping_power = 0.0, friction_power = 0.0;
  for (std::size_t k = begin; k < end; ++k)
  {
    const int i = c.i[k], j = c.j[k];
    const Vec3 d = p.x_m[i] - p.x_m[j];
    const double r_sum = p.radius_m[i] + p.radius_m[j];
    const double dist_sq = d.squaredNorm();
    if (dist_sq >= r_sum * r_sum)
    {
      if (c.touching[k])
      {
        c.touching[k] = 0;
        c.tangential_history_m[k].setZero();
      }
      continue;
    }
    c.touching[k] = 1;
    const double dist = std::sqrt(dist_sq);
    ContactInput in;
    in.normal = d * (1.0 / dist);
    in.overlap_m = r_sum - dist;
    const double arm_i = p.radius_m[i] - 0.5 * in.overlap_m;
    const double arm_j = p.radius_m[j] - 0.5 * in.overlap_m;
    in.relative_velocity_mps =
        p.v_mps[i] - p.v_mps[j] - (arm_i * p.omega_radps[i] + arm_j * p.omega_radps[j]).cross(in.normal);
    in.radius_eff_m = c.radius_eff_m[k];
    in.mass_eff_kg = c.mass_eff_kg[k];
    const ContactOutput contact = hertzMindlinContact(pair_params_, in, c.tangential_history_m[k], dt);

    const Vec3 force = contact.normal_force_n * in.normal + contact.tangential_force_n;
    const Vec3 torque_per_arm = contact.tangential_force_n.cross(in.normal);  // = -n x F_t
    const std::size_t a = static_cast<std::size_t>(i) - first, b = static_cast<std::size_t>(j) - first;
    out.force_n[a] += force;
    out.force_n[b] -= force;
    out.torque_nm[a] += arm_i * torque_per_arm;
    out.torque_nm[b] += arm_j * torque_per_arm;
    out.rolling_resistance_nm[a] += rollingResistanceNm(mu_r, contact.elastic_normal_force_n, arm_i);
    out.rolling_resistance_nm[b] += rollingResistanceNm(mu_r, contact.elastic_normal_force_n, arm_j);
    elastic += contact.elastic_energy_j;
    damping_power += contact.damping_power_w;
    friction_power += contact.friction_power_w;
  }
  out.elastic_energy_j = elastic;
  out.damping_power_w = damping_power;
  out.friction_power_w = friction_power;
}

// Few particles touch walls, so this stage runs serially into chunk 0's buffer.
void World::addWallContacts(double increment_dt)
{
  const ParticleStore& p = particles_;
  WallContacts& c = contacts_.walls;
  LoadBuffer& out = loads_[0];
  const double dt = increment_dt;
  std::fill(wall_force_n_.begin(), wall_force_n_.end(), Vec3::Zero());
  std::fill(wall_torque_nm_.begin(), wall_torque_nm_.end(), Vec3::Zero());
  for (std::size_t k = 0; k < c.size(); ++k)
  {
    const int i = c.particle[k], w = c.wall[k];
    const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
    const double overlap = p.radius_m[i] - prox.distance_m;
    if (overlap <= 0.0)
    {
      if (c.touching[k])
      {
        c.touching[k] = 0;
        c.tangential_history_m[k].setZero();
      }
      continue;
    }
    c.touching[k] = 1;
    ContactInput in;
    in.normal = prox.normal;
    in.overlap_m = overlap;
    const double arm = p.radius_m[i] - 0.5 * overlap;
    in.relative_velocity_mps = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(in.normal);
    in.radius_eff_m = p.radius_m[i];
    in.mass_eff_kg = p.mass_kg[i];
    const ContactOutput contact = hertzMindlinContact(wall_params_[w], in, c.tangential_history_m[k], dt);

    const Vec3 force = contact.normal_force_n * in.normal + contact.tangential_force_n;
    out.force_n[i] += force;
    out.torque_nm[i] += arm * contact.tangential_force_n.cross(in.normal);
    out.rolling_resistance_nm[i] +=
        rollingResistanceNm(wall_params_[w].rolling_friction, contact.elastic_normal_force_n, arm);
    const Vec3 contact_point = p.x_m[i] - arm * in.normal;
    wall_force_n_[w] -= force;
    wall_torque_nm_[w] -= (contact_point - (walls_[w].point_m + wall_offset_m_[w])).cross(force);
    out.elastic_energy_j += contact.elastic_energy_j;
    out.damping_power_w += contact.damping_power_w;
    out.friction_power_w += contact.friction_power_w;
  }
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
  const LoadBuffer& second = loads_[1];
  forEachChunk(p.size(), settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    PassResult result;
    for (std::size_t i = begin; i < end; ++i)
    {
      Vec3 force = loads_[0].force_n[i], torque = loads_[0].torque_nm[i];
      double rolling = loads_[0].rolling_resistance_nm[i];
      if (i >= second.first)
      {
        force += second.force_n[i - second.first];
        torque += second.torque_nm[i - second.first];
        rolling += second.rolling_resistance_nm[i - second.first];
      }
      if (rolling > 0.0 && !p.kinematic[i])
      {
        const Vec3 tau = rollingFrictionTorqueNm(rolling, p.omega_radps[i], p.inertia_kgm2[i], dt);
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
    elastic_energy_j_ += loads_[c].elastic_energy_j;
    damping_power += loads_[c].damping_power_w;
    friction_power += loads_[c].friction_power_w;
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

/// The bond pipeline of one bond: rotate the stored loads with the contact, add this step's
/// increment, effective stress, cohesive damage, and the damaged loads it transmits.
[[gnu::always_inline]] inline BondLoads updateBond(BondTable& table, std::size_t k, const BondParams& params, const Vec3& normal,
                     const Vec3& relative_velocity_mps, const Vec3& relative_angular_velocity_radps, double increment_dt)
{
  BondLoads out;
  BondTrial& trial = table.trial[k];
  const BondSection& section = table.section[k];
  const double s_n = params.normal_stiffness_npm3, s_t = params.shear_factor * params.normal_stiffness_npm3;
  rotateBondTrial(trial, table.normal[k], normal);
  table.normal[k] = normal;
  incrementBondTrial(trial, section, s_n, s_t, normal, relative_velocity_mps, relative_angular_velocity_radps,
                     increment_dt);
  const double stress = bondEffectiveStressPa(trial, section, params.shear_factor, params.compression_counts);
  const double damage_before = table.damage[k].damage;
  table.damage[k] = updateBondDamage(table.damage[k], stress, s_n, table.strength_pa[k], params.dissipation_distance_m);
  // Secant damage at fixed deformation releases (D_new - D_old) of the undamaged energy.
  if (table.damage[k].damage != damage_before)
    out.dissipated_j = (table.damage[k].damage - damage_before) * bondElasticEnergyJ(trial, section, s_n, s_t, 0.0);
  if (table.damage[k].state == BondStatus::Broken)
  {
    out.broken = true;
    return out;
  }
  const double intact = 1.0 - table.damage[k].damage;
  out.force_n = intact * (trial.shear_force_n - trial.normal_force_n * normal);
  out.moment_nm = intact * (trial.twist_moment_nm * normal + trial.bending_moment_nm);
  return out;
}
}  // namespace

std::size_t World::formBonds(const BondParams& params, double gap_m)
{
  bond_params_ = params;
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
    pair_bonds_.add(pair.first, pair.second, bondSection(params.disk_scale * r_min), params.strength_pa, d.normalized());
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
                        params.geometry_strength_factor * params.strength_pa, prox.normal);
    }
  }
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
      const double k_sum = (s_n + 3.5 * s_t) * table.section[k].area_m2;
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

void World::addPairBonds(std::size_t begin, std::size_t end, LoadBuffer& out, double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = pair_bonds_;
  for (std::size_t k = begin; k < end; ++k)
  {
    const int i = b.i[k], j = b.j[k];
    const Vec3 d = p.x_m[i] - p.x_m[j];
    const double dist = d.norm();
    const Vec3 normal = d * (1.0 / dist);
    const double overlap = p.radius_m[i] + p.radius_m[j] - dist;  // negative across a gap
    const double arm_i = p.radius_m[i] - 0.5 * overlap, arm_j = p.radius_m[j] - 0.5 * overlap;
    const Vec3 v_rel = p.v_mps[i] - p.v_mps[j] - (arm_i * p.omega_radps[i] + arm_j * p.omega_radps[j]).cross(normal);
    const BondLoads loads =
        updateBond(b, k, bond_params_, normal, v_rel, p.omega_radps[i] - p.omega_radps[j], increment_dt);
    out.bond_dissipated_j += loads.dissipated_j;
    if (loads.broken)
    {
      ++out.bonds_broken;
      continue;
    }
    const std::size_t a = static_cast<std::size_t>(i) - out.first, c = static_cast<std::size_t>(j) - out.first;
    const Vec3 lever_torque = loads.force_n.cross(normal);  // (-arm_i n) x F = arm_i F x n, and so for j
    out.force_n[a] += loads.force_n;
    out.force_n[c] -= loads.force_n;
    out.torque_nm[a] += loads.moment_nm + arm_i * lever_torque;
    out.torque_nm[c] += -loads.moment_nm + arm_j * lever_torque;
  }
}

void World::addWallBonds(double increment_dt)
{
  const ParticleStore& p = particles_;
  BondTable& b = wall_bonds_;
  LoadBuffer& out = loads_[0];
  for (std::size_t k = 0; k < b.size(); ++k)
  {
    const int i = b.i[k], w = b.j[k];
    const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
    const double overlap = p.radius_m[i] - prox.distance_m;
    const double arm = p.radius_m[i] - 0.5 * overlap;
    const Vec3 v_rel = p.v_mps[i] - wall_velocity_mps_[w] - arm * p.omega_radps[i].cross(prox.normal);
    const BondLoads loads = updateBond(b, k, bond_params_, prox.normal, v_rel, p.omega_radps[i], increment_dt);
    out.bond_dissipated_j += loads.dissipated_j;
    if (loads.broken)
    {
      ++out.bonds_broken;
      continue;
    }
    out.force_n[i] += loads.force_n;
    out.torque_nm[i] += loads.moment_nm + arm * loads.force_n.cross(prox.normal);
    const Vec3 centre = p.x_m[i] - arm * prox.normal;
    wall_force_n_[w] -= loads.force_n;
    wall_torque_nm_[w] -= (centre - (walls_[w].point_m + wall_offset_m_[w])).cross(loads.force_n) + loads.moment_nm;
  }
}

// Bonds that failed in this step leave the tables here, at the end of the step, and only here.
void World::removeBrokenBonds()
{
  if (loads_[0].bonds_broken + loads_[1].bonds_broken == 0)
    return;  // the bond loops count failures, so a step without one scans nothing
  const auto record = [&](const BondTable& table, bool pairs) {
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      if (table.damage[k].state != BondStatus::Broken)
        continue;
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

BondCounts World::bondCounts() const
{
  BondCounts counts;
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
    for (const BondDamage& d : table->damage)
      (d.state == BondStatus::Softening ? counts.softening : counts.intact) += 1;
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
      e.bond_elastic_j += bondElasticEnergyJ(table->trial[k], table->section[k], s_n, s_t, table->damage[k].damage);

  return e;
}
}  // namespace ice_ridge_dem

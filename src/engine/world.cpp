#include "ice_ridge_dem/engine/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ice_ridge_dem
{
double recommendedTimeStepS(const ParticleStore& particles, const Material& material, double fraction)
{
  if (particles.size() == 0)
    return 0.0;
  const double r_min = *std::min_element(particles.radius_m.begin(), particles.radius_m.end());
  return fraction * rayleighTimeStepS(r_min, material);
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

// Velocity Verlet: half kick, drift, forces at the new positions, half kick.
void World::step()
{
  if (!forces_current_)
  {
    computeForces();
    if (!initial_energy_ && settings_.energy_check_interval > 0)
      initial_energy_ = energy();
  }
  kickHalf();
  drift();
  computeForces();
  kickHalf();
  checkStability();
  ++step_count_;
}

void World::kickHalf()
{
  const double h = 0.5 * settings_.time_step_s;
  ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.kinematic[i])
      continue;
    p.v_mps[i] += (h * p.inv_mass_per_kg[i]) * (p.force_n[i] + p.body_force_n[i]);
    p.omega_radps[i] += (h * p.inv_inertia_per_kgm2[i]) * (p.torque_nm[i] + p.body_torque_nm[i]);
  }
}

void World::drift()
{
  const double dt = settings_.time_step_s;
  const double t_mid = time_s_ + 0.5 * dt;
  ParticleStore& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.kinematic[i])
      p.v_mps[i] = p.schedules[p.schedule_index[i]].velocityAt(t_mid);
    p.x_m[i] += dt * p.v_mps[i];
  }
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

void World::computeForces()
{
  updateNeighbors();
  clearForces();
  addPairContactForces();
  addWallContactForces();
  limitRollingTorques();
  addBodyForces();
  forces_current_ = true;
}

void World::updateNeighbors()
{
  if (!neighbors_.needsRebuild(particles_, wall_travel_since_build_m_))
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
  wall_travel_since_build_m_ = 0.0;
}

void World::clearForces()
{
  ParticleStore& p = particles_;
  std::fill(p.force_n.begin(), p.force_n.end(), Vec3::Zero());
  std::fill(p.torque_nm.begin(), p.torque_nm.end(), Vec3::Zero());
  std::fill(p.rolling_resistance_nm.begin(), p.rolling_resistance_nm.end(), 0.0);
  std::fill(wall_force_n_.begin(), wall_force_n_.end(), Vec3::Zero());
  std::fill(wall_torque_nm_.begin(), wall_torque_nm_.end(), Vec3::Zero());
  elastic_energy_j_ = 0.0;
}

void World::addPairContactForces()
{
  ParticleStore& p = particles_;
  PairContacts& c = contacts_.pairs;
  const double dt = settings_.time_step_s;
  double damping_power = 0.0, friction_power = 0.0, boundary_power = 0.0;
  const std::size_t pair_count = c.size();
  for (std::size_t k = 0; k < pair_count; ++k)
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
    const ContactOutput out = hertzMindlinContact(pair_params_, in, c.tangential_history_m[k], dt);

    const Vec3 force = out.normal_force_n * in.normal + out.tangential_force_n;
    const Vec3 torque_per_arm = out.tangential_force_n.cross(in.normal);  // = -n x F_t
    p.force_n[i] += force;
    p.force_n[j] -= force;
    p.torque_nm[i] += arm_i * torque_per_arm;
    p.torque_nm[j] += arm_j * torque_per_arm;
    const double mu_r = pair_params_.rolling_friction;
    p.rolling_resistance_nm[i] += rollingResistanceNm(mu_r, out.elastic_normal_force_n, arm_i);
    p.rolling_resistance_nm[j] += rollingResistanceNm(mu_r, out.elastic_normal_force_n, arm_j);

    elastic_energy_j_ += out.elastic_energy_j;
    damping_power += out.damping_power_w;
    friction_power += out.friction_power_w;
    // A kinematic partner does work on the dynamic one: power = -(force on it) . its velocity.
    if (p.kinematic[i])
      boundary_power -= force.dot(p.v_mps[i]);
    if (p.kinematic[j])
      boundary_power += force.dot(p.v_mps[j]);
  }
  accumulated_.damping_dissipated_j += damping_power * dt;
  accumulated_.friction_dissipated_j += friction_power * dt;
  accumulated_.boundary_work_j += boundary_power * dt;
}

void World::addWallContactForces()
{
  ParticleStore& p = particles_;
  WallContacts& c = contacts_.walls;
  const double dt = settings_.time_step_s;
  double damping_power = 0.0, friction_power = 0.0, boundary_power = 0.0;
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
    const ContactOutput out = hertzMindlinContact(wall_params_[w], in, c.tangential_history_m[k], dt);

    const Vec3 force = out.normal_force_n * in.normal + out.tangential_force_n;
    p.force_n[i] += force;
    p.torque_nm[i] += arm * out.tangential_force_n.cross(in.normal);
    p.rolling_resistance_nm[i] += rollingResistanceNm(wall_params_[w].rolling_friction, out.elastic_normal_force_n, arm);
    const Vec3 contact_point = p.x_m[i] - arm * in.normal;
    wall_force_n_[w] -= force;
    wall_torque_nm_[w] -= (contact_point - (walls_[w].point_m + wall_offset_m_[w])).cross(force);

    elastic_energy_j_ += out.elastic_energy_j;
    damping_power += out.damping_power_w;
    friction_power += out.friction_power_w;
    boundary_power += force.dot(wall_velocity_mps_[w]);
  }
  accumulated_.damping_dissipated_j += damping_power * dt;
  accumulated_.friction_dissipated_j += friction_power * dt;
  accumulated_.boundary_work_j += boundary_power * dt;
}

void World::limitRollingTorques()
{
  ParticleStore& p = particles_;
  const double dt = settings_.time_step_s;
  double power = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.rolling_resistance_nm[i] == 0.0 || p.kinematic[i])
      continue;
    const Vec3 tau = rollingFrictionTorqueNm(p.rolling_resistance_nm[i], p.omega_radps[i], p.inertia_kgm2[i], dt);
    p.torque_nm[i] += tau;
    power -= tau.dot(p.omega_radps[i]);
  }
  accumulated_.rolling_dissipated_j += power * dt;
}

void World::addBodyForces()
{
  ParticleStore& p = particles_;
  const Vec3& g = settings_.gravity_mps2;
  const double g_down = -g.z();
  double drag_power = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    Vec3 f = p.mass_kg[i] * g + p.external_force_n[i];
    Vec3 t = Vec3::Zero();
    if (settings_.water)
    {
      const Water& water = *settings_.water;
      const double z = p.x_m[i].z(), r = p.radius_m[i];
      f.z() += buoyancyForceN(water, g_down, z, r);
      const Vec3 drag = dragForceN(water, z, r, p.v_mps[i]);
      const Vec3 drag_torque = dragTorqueNm(water, z, r, p.omega_radps[i]);
      f += drag;
      t += drag_torque;
      if (!p.kinematic[i])
        drag_power -= drag.dot(p.v_mps[i]) + drag_torque.dot(p.omega_radps[i]);
    }
    p.body_force_n[i] = f;
    p.body_torque_nm[i] = t;
  }
  accumulated_.drag_dissipated_j += drag_power * settings_.time_step_s;
}

void World::checkStability()
{
  const ParticleStore& p = particles_;
  const double max_sq = settings_.max_speed_mps * settings_.max_speed_mps;
  for (std::size_t i = 0; i < p.size(); ++i)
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
  return e;
}
}  // namespace ice_ridge_dem

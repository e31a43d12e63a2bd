#include "ice_ridge_dem/engine/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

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

bool isResortGapFactor(double factor)
{
  return factor == 0.0 || (factor >= kMinResortGapFactor && factor <= kMaxResortGapFactor);
}

std::string resortGapFactorRule()
{
  std::ostringstream rule;
  rule << "0 (never sort again) or in [" << kMinResortGapFactor << ", " << kMaxResortGapFactor << "]";
  return rule.str();
}

World::World(const WorldSettings& settings)
  : settings_(settings)
  , pair_params_(makeHertzMindlinParams(settings.particle_material, settings.particle_material,
                                        settings.clamp_normal_force))
  , neighbors_(settings.skin_m)
{
  if (!(settings_.time_step_s > 0.0))
    throw std::invalid_argument("World: time_step_s must be > 0");
  if (settings_.threads < 1 || settings_.threads > kMaxThreads)
    throw std::invalid_argument("World: threads must be in [1, " + std::to_string(kMaxThreads) + "]");
  if (settings_.work_chunks < 1 || settings_.work_chunks > kMaxWorkChunks)
    throw std::invalid_argument("World: work_chunks must be in [1, " + std::to_string(kMaxWorkChunks) + "]");
  if (!isResortGapFactor(settings_.resort_gap_factor))
  {
    std::ostringstream message;
    message << "World: resort_gap_factor must be " << resortGapFactorRule() << ", not " << settings_.resort_gap_factor;
    throw std::invalid_argument(message.str());
  }
  for (int t = 0; t < settings_.threads; ++t)
    scratch_.push_back(std::make_unique<KernelScratch>());
}

std::size_t World::addParticle(const ParticleSpec& spec)
{
  forces_current_ = false;
  order_pending_ = true;
  const std::size_t i = particles_.add(spec, settings_.particle_material.density_kgpm3);
  added_order_.push_back(i);
  added_position_.push_back(i);
  return i;
}

void World::orderParticles()
{
  if (!order_pending_)
    return;
  order_pending_ = false;
  const bool indexed = step_count_ > 0 || contacts_.pairs.size() > 0 || contacts_.walls.size() > 0 ||
                       pair_bonds_.size() > 0 || wall_bonds_.size() > 0;
  if (indexed)
    return;  // sorted in when the order has degraded (resortIfDegraded)
  // Also when they came in that order: the columns are then copied once at their exact size
  // (appending left them up to twice as large).
  sortParticles();
}

void World::sortParticles()
{
  reorderParticles(orderInSlabs(particles_.x_m, particles_.radius_m, particles_.id));
}

void World::reorderParticles(const std::vector<std::size_t>& order)
{
  const std::size_t n = particles_.size();
  if (order.size() != n)
    throw std::invalid_argument("World::reorderParticles: the order has " + std::to_string(order.size()) +
                                " entries for " + std::to_string(n) + " particles");
  std::vector<int> new_index(n, -1);
  for (std::size_t k = 0; k < n; ++k)
  {
    if (order[k] >= n || new_index[order[k]] != -1)
      throw std::invalid_argument("World::reorderParticles: the order is not a permutation of the particles");
    new_index[order[k]] = static_cast<int>(k);
  }
  particles_.reorder(order);
  for (Clump& clump : clumps_.clumps)
    for (int& i : clump.member_index)
      i = new_index[static_cast<std::size_t>(i)];
  clump_walk_.clear();  // the members moved: walk the clumps in their new order
  // order[k] is the old index of the particle now at k; the added position follows it.
  std::vector<std::size_t> position(n);
  for (std::size_t k = 0; k < n; ++k)
    position[k] = added_position_[order[k]];
  added_position_ = position;
  for (std::size_t k = 0; k < n; ++k)
    added_order_[position[k]] = k;
  body_constants_.clear();
  if (const Vec3* at_build = neighbors_.positionsAtBuildFor(n))
  {
    std::vector<Vec3> moved(n);
    for (std::size_t k = 0; k < n; ++k)
      moved[k] = at_build[order[k]];
    neighbors_.restoreBuild(std::move(moved), neighbors_.buildCount());
  }
  contacts_.renumber(new_index);
  pair_bonds_.renumber(new_index, true);
  wall_bonds_.renumber(new_index, false);
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  drift_current_ = false;  // the drift pass's chunks were of the old indices
  order_gap_at_sort_ = 0.0;
  resort_due_ = false;
  if (!chunk_cuts_.empty())
    balanceChunks(false);  // valid cuts for the new indices; the order is measured at the next rebuild
}

void World::resortIfDegraded()
{
  if (!resort_due_)
    return;
  sortParticles();
  ++resort_count_;
}

std::size_t World::addClump(const ClumpSpec& spec)
{
  if (spec.members.empty())
    throw std::invalid_argument("World::addClump: a clump needs at least one member");
  const double density = settings_.particle_material.density_kgpm3;
  if (spec.mass && std::abs(spec.mass->mass_kg - density * spec.mass->volume_m3) > 1e-9 * spec.mass->mass_kg)
    throw std::invalid_argument("World::addClump: the clump's given mass properties are of another density");
  const UnionMassProperties mass = spec.mass ? *spec.mass : clumpMassProperties(spec, density);
  Clump clump;
  clump.id = spec.id;
  clump.mass_kg = mass.mass_kg;
  clump.volume_m3 = mass.volume_m3;
  clump.principal_moments_kgm2 = mass.principal_moments_kgm2;
  const Eigen::Matrix3d to_members = mass.principal_to_members;
  const Quat principal_to_input(to_members);
  const Quat body_to_world = spec.orientation.normalized() * principal_to_input;
  clump.rotation = makeRigidRotationState(body_to_world, spec.angular_velocity_radps, clump.principal_moments_kgm2);
  clump.omega_radps = worldAngularVelocity(clump.rotation, clump.principal_moments_kgm2);
  clump.principal_to_input = principal_to_input;
  clump.x_m = spec.position_m;
  clump.v_mps = spec.velocity_mps;
  const Eigen::Matrix3d rotation = clump.rotation.q_body_to_world.toRotationMatrix();
  const int index = static_cast<int>(clumps_.size());
  const double member_inertia_kgm2 = clump.principal_moments_kgm2[0] / static_cast<double>(spec.members.size());
  for (const ClumpMemberSpec& m : spec.members)
  {
    const Vec3 body_offset = to_members.transpose() * (m.offset_m - mass.centre_of_mass_m);
    const Vec3 r = rotation * body_offset;
    ParticleSpec sphere;
    sphere.id = m.id;
    sphere.radius_m = m.radius_m;
    sphere.position_m = clump.x_m + r;
    sphere.velocity_mps = clump.v_mps + clump.omega_radps.cross(r);
    sphere.angular_velocity_radps = clump.omega_radps;
    const std::size_t i = addParticle(sphere);
    ParticleStore& p = particles_;
    p.mass_kg[i] = clump.mass_kg;
    p.inv_mass_per_kg[i] = 1.0 / clump.mass_kg;
    p.inertia_kgm2[i] = member_inertia_kgm2;
    p.inv_inertia_per_kgm2[i] = 1.0 / member_inertia_kgm2;
    p.clump_index[i] = index;
    clump.member_index.push_back(static_cast<int>(i));
    clump.body_offset_m.push_back(body_offset);
    clump.member_radius_m.push_back(m.radius_m);
  }
  clumps_.clumps.push_back(std::move(clump));
  body_constants_.clear();
  return static_cast<std::size_t>(index);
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

// Velocity Verlet, stage by stage (each stage in a file of its own, named beside it in world.h):
// half kick and drift; the neighbours when the skin is used up; per chunk of the keel (two
// colours at a time, work_split.h) the contact forces of unbonded pairs and walls and the bond
// forces of bonded pairs (their contacts included) and geometry bonds; the body forces fused
// with the closing half kick; the bonds that failed removed; the stability check.
void World::step()
{
  if (!forces_current_)
    evaluateForcesNow();
  kickAndDrift();
  if (!clumps_.empty())
    driftClumps();  // overwrites the members' drift with their clumps'
  updateNeighbors();
  addLoadsAndKick(settings_.time_step_s, true);  // contact, bond and body forces; the closing half kick
  removeBrokenBonds();
  checkStability();
  ++step_count_;
}

void World::setWallVelocity(std::size_t k, const Vec3& velocity_mps)
{
  VelocitySchedule& motion = walls_.at(k).motion;
  motion.segments.clear();
  motion.initial_mps = velocity_mps;
}

void World::evaluateForces()
{
  if (!forces_current_)
    evaluateForcesNow();
}

void World::evaluateForcesNow()
{
  orderParticles();
  ParticleStore& p = particles_;
  std::fill(p.force_n.begin(), p.force_n.end(), Vec3::Zero());
  std::fill(p.torque_nm.begin(), p.torque_nm.end(), Vec3::Zero());
  std::fill(p.rolling_resistance_nm.begin(), p.rolling_resistance_nm.end(), 0.0);
  updateNeighbors();
  addLoadsAndKick(0.0, false);
  forces_current_ = true;
  if (!initial_energy_ && settings_.energy_check_interval > 0)
    initial_energy_ = energy();
}

void World::setTimeStepS(double time_step_s)
{
  if (!(time_step_s > 0.0))
    throw std::invalid_argument("World: time_step_s must be > 0");
  settings_.time_step_s = time_step_s;
}

std::size_t World::touchingContactCount() const
{
  return contacts_.touchingCount();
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

}  // namespace ice_ridge_dem

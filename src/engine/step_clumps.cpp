// Stage "clumps" (issue 27), run only when the World has clumps: rigid bodies
// made of member spheres. The members are kicked and drifted by the particle passes like any
// particle; driftClumps then overwrites their positions and velocities with their clump's rigid
// motion, and addClumpLoadsAndKick, once the interaction stage has given every member its contact
// and bond loads, sums them onto the clump with its own body loads and gives the closing half
// kick. The members' own per-sphere body loads (formed by the body-load pass for every particle, drag left out)
// are left out and cleared. Clumps are walked in fixed chunks of clumpWalk's order (by their
// first member) and each clump's members in its spec's order: the sums do not depend on the thread
// count.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
double clumpKineticEnergyJ(const Clump& clump)
{
  return 0.5 * clump.mass_kg * clump.v_mps.squaredNorm() +
         rotationalKineticEnergyJ(clump.rotation, clump.principal_moments_kgm2);
}

namespace
{
/// The clump's volume under water and its centroid (the centre of buoyancy), m^3 and m.
struct Submerged
{
  double volume_m3 = 0.0;
  Vec3 centre_m = Vec3::Zero();
};

/// Fast paths: every member wholly under water, the union's volume at the centre of mass; every
/// member dry, none; otherwise the column integration of submergedUnion (about 6 us).
Submerged submergedPart(const Clump& clump, const ParticleStore& p, double level_m, std::vector<ClumpMember>& scratch)
{
  bool all_wet = true, all_dry = true;
  for (std::size_t k = 0; k < clump.member_index.size(); ++k)
  {
    const double z = p.x_m[clump.member_index[k]].z(), r = clump.member_radius_m[k];
    all_wet = all_wet && z + r <= level_m;
    all_dry = all_dry && z - r >= level_m;
  }
  if (all_wet)
    return Submerged{ clump.volume_m3, clump.x_m };
  if (all_dry)
    return Submerged{ 0.0, clump.x_m };
  scratch.clear();
  for (std::size_t k = 0; k < clump.member_index.size(); ++k)
    scratch.push_back(ClumpMember{ p.x_m[clump.member_index[k]], clump.member_radius_m[k] });
  const SubmergedUnion part = submergedUnion(scratch, level_m);
  return Submerged{ part.volume_m3, part.centre_of_buoyancy_m };
}
}  // namespace

void World::removeSameClumpPairs(std::vector<ParticlePair>& pairs) const
{
  const std::vector<int>& clump = particles_.clump_index;
  pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                             [&](const ParticlePair& pair) {
                               return clump[pair.first] >= 0 && clump[pair.first] == clump[pair.second];
                             }),
              pairs.end());
}

const std::vector<std::size_t>& World::clumpWalk()
{
  if (clump_walk_.size() == clumps_.size())
    return clump_walk_;
  clump_walk_.resize(clumps_.size());
  for (std::size_t c = 0; c < clump_walk_.size(); ++c)
    clump_walk_[c] = c;
  const auto first = [this](std::size_t c) { return clumps_.clumps[c].member_index.front(); };
  std::sort(clump_walk_.begin(), clump_walk_.end(), [&](std::size_t a, std::size_t b) { return first(a) < first(b); });
  return clump_walk_;
}

// Velocity Verlet's first half for each clump: half kick of the centre's velocity and of the
// quaternion momentum with the last loads, drift and NO_SQUISH free rotation (rigid_rotation.h);
// then the members placed on the body and moving with it, and their displacements since the
// neighbour build folded into the rebuild test. The clumps in fixed chunks on the step's threads
// (each clump writes only its own members).
void World::driftClumps()
{
  const double dt = settings_.time_step_s, h = 0.5 * dt;
  ParticleStore& p = particles_;
  const Vec3* const at_build = neighbors_.positionsAtBuildFor(p.size());
  clump_passes_.assign(static_cast<std::size_t>(settings_.work_chunks), ClumpPass());
  const std::vector<std::size_t>& walk = clumpWalk();
  forEachChunk(clumps_.size(), settings_.work_chunks, settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    double max_sq_m2 = 0.0;
    for (std::size_t w = begin; w < end; ++w)
    {
      Clump& clump = clumps_.clumps[walk[w]];
      clump.v_mps += (h / clump.mass_kg) * clump.force_n;
      kickTorque(clump.rotation, clump.torque_nm, h);
      clump.x_m += dt * clump.v_mps;
      freeRotate(clump.rotation, clump.principal_moments_kgm2, dt);
      clump.omega_radps = worldAngularVelocity(clump.rotation, clump.principal_moments_kgm2);
      const Eigen::Matrix3d rotation = clump.rotation.q_body_to_world.toRotationMatrix();
      for (std::size_t k = 0; k < clump.member_index.size(); ++k)
      {
        const std::size_t i = static_cast<std::size_t>(clump.member_index[k]);
        const Vec3 r = rotation * clump.body_offset_m[k];
        p.x_m[i] = clump.x_m + r;
        p.v_mps[i] = clump.v_mps + clump.omega_radps.cross(r);
        p.omega_radps[i] = clump.omega_radps;
        if (at_build)
          max_sq_m2 = std::max(max_sq_m2, NeighborSearch::displacementSqM2(p.x_m[i], at_build[i]));
      }
    }
    clump_passes_[chunk].max_sq_m2 = max_sq_m2;
  });
  double max_sq_m2 = 0.0;
  for (const ClumpPass& pass : clump_passes_)
    max_sq_m2 = std::max(max_sq_m2, pass.max_sq_m2);
  if (!drift_.empty())
    drift_[0].max_sq_m2 = std::max(drift_[0].max_sq_m2, max_sq_m2);
}

// The members' contact and bond loads (rolling friction's torques included) summed onto each
// clump, torques about its centre of mass; its gravity, buoyancy and drag added; (kick) the
// closing half kick and the members' velocities set from their clump's. The clumps in fixed
// chunks on the step's threads; the drag's power summed in chunk order into the ledger (the same
// for any thread count), and a clump with a non-finite state or load stops the run.
void World::addClumpLoadsAndKick(bool kick)
{
  const double h = 0.5 * settings_.time_step_s;
  const Vec3& g = settings_.gravity_mps2;
  ParticleStore& p = particles_;
  clump_thread_scratch_.resize(static_cast<std::size_t>(settings_.threads));
  clump_passes_.assign(static_cast<std::size_t>(settings_.work_chunks), ClumpPass());
  const std::vector<std::size_t>& walk = clumpWalk();
  forEachChunk(clumps_.size(), settings_.work_chunks, settings_.threads, [&](int chunk, std::size_t begin, std::size_t end) {
    std::vector<ClumpMember>& scratch = clump_thread_scratch_[static_cast<std::size_t>(omp_get_thread_num())];
    ClumpPass& pass = clump_passes_[chunk];
    for (std::size_t w = begin; w < end; ++w)
    {
      const std::size_t c = walk[w];
      Clump& clump = clumps_.clumps[c];
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      for (const int i : clump.member_index)
      {
        const Vec3 r = p.x_m[i] - clump.x_m;
        force += p.force_n[i];
        torque += p.torque_nm[i] + r.cross(p.force_n[i]);
        p.body_force_n[i].setZero();  // the member's own body loads are not the clump's
        p.body_torque_nm[i].setZero();
      }
      force += clump.mass_kg * g;
      // Only a finite body has a submerged part (submergedUnion refuses non-finite centres, and
      // nothing may throw here, on the step's threads).
      const bool finite_body = clump.x_m.allFinite() && clump.rotation.q_body_to_world.coeffs().allFinite() &&
                               clump.rotation.conjugate_momentum.allFinite();
      if (settings_.water && finite_body && force.allFinite())
      {
        const Water& water = *settings_.water;
        const Submerged wet = submergedPart(clump, p, water.level_m, scratch);
        const Vec3 buoyancy(0.0, 0.0, water.density_kgpm3 * -g.z() * wet.volume_m3);
        force += buoyancy;
        const Vec3 arm = wet.centre_m - clump.x_m;
        torque += arm.cross(buoyancy);
        if (water.drag_coefficient > 0.0 && wet.volume_m3 > 0.0)
        {
          // Drag on the sphere of the union's volume with the union's wet fraction, at the centre
          // of buoyancy with that point's velocity (docs/model.md section 3).
          const double fraction = wet.volume_m3 / clump.volume_m3;
          const double radius = std::cbrt(3.0 * clump.volume_m3 / (4.0 * kPi));
          const Vec3 v_wet = clump.v_mps + clump.omega_radps.cross(arm);
          const Vec3 drag = quadraticDragN(water, radius, fraction, v_wet);
          const Vec3 spin_drag = rotationalDragNm(water, radius, fraction, clump.omega_radps);
          force += drag;
          torque += arm.cross(drag) + spin_drag;
          pass.drag_power_w -= drag.dot(v_wet) + spin_drag.dot(clump.omega_radps);
        }
      }
      clump.force_n = force;
      clump.torque_nm = torque;
      if (!force.allFinite() || !torque.allFinite() || !finite_body || !clump.v_mps.allFinite())
      {
        if (pass.unstable < 0)
          pass.unstable = static_cast<long>(c);
        continue;
      }
      if (!kick)
        continue;
      clump.v_mps += (h / clump.mass_kg) * force;
      kickTorque(clump.rotation, torque, h);
      clump.omega_radps = worldAngularVelocity(clump.rotation, clump.principal_moments_kgm2);
      for (const int i : clump.member_index)
      {
        p.v_mps[i] = clump.v_mps + clump.omega_radps.cross(p.x_m[i] - clump.x_m);
        p.omega_radps[i] = clump.omega_radps;
      }
    }
  });
  double drag_power_w = 0.0;
  for (const ClumpPass& pass : clump_passes_)
  {
    drag_power_w += pass.drag_power_w;
    if (pass.unstable >= 0)
    {
      std::ostringstream msg;
      msg << "unstable run at t = " << time_s_ << " s (step " << step_count_ << "): clump "
          << clumps_.clumps[static_cast<std::size_t>(pass.unstable)].id
          << " has a non-finite state or load; the time step " << settings_.time_step_s
          << " s is probably too large for the stiffness";
      throw InstabilityError(msg.str());
    }
  }
  if (kick)
    accumulated_.drag_dissipated_j += drag_power_w * 2.0 * h;
}

// Gravity's -M g . X and buoyancy's rho_w g V_s (z_w - z_B), the union's integral of
// rho_w g (z_w - z) over its submerged part (for a sphere the same as buoyancyPotentialJ).
double World::clumpPotentialJ(const Clump& clump) const
{
  const Vec3& g = settings_.gravity_mps2;
  double potential_j = -clump.mass_kg * g.dot(clump.x_m);
  if (settings_.water)
  {
    const Water& water = *settings_.water;
    const Submerged wet = submergedPart(clump, particles_, water.level_m, clump_scratch_);
    potential_j += water.density_kgpm3 * -g.z() * wet.volume_m3 * (water.level_m - wet.centre_m.z());
  }
  return potential_j;
}
}  // namespace ice_ridge_dem

#pragma once

#include <cstdint>
#include <vector>

#include "ice_ridge_dem/engine/vector.h"
#include "ice_ridge_dem/engine/velocity_schedule.h"

namespace ice_ridge_dem
{
/// Definition of one spherical particle (an ice block).
struct ParticleSpec
{
  int id = 0;  ///< stable user id, unique
  double radius_m = 0.35;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 angular_velocity_radps = Vec3::Zero();
  Vec3 external_force_n = Vec3::Zero();  ///< constant, applied at the centre
  bool kinematic = false;                ///< moves with `schedule`, ignores forces
  VelocitySchedule schedule;             ///< used only when kinematic; initial_mps = velocity_mps
};

/// The order to add a wide assembly such as a keel in: slabs along x one largest radius thick,
/// each walked along a Z-order curve of cells of that size in y-z (ties by x, then id). The step
/// splits the interactions into chunks of consecutive particles (work_split.h), which are then
/// slabs of the assembly whose pairs reach only into the next chunks, and a block's partners lie
/// close to it in memory (a few cells along the curve: cache locality, as LAMMPS's atom sort).
/// The order the particles are added in decides the order of the sums, so it is part of the run.
std::vector<ParticleSpec> orderedInSlabs(std::vector<ParticleSpec> specs);
/// The same order as indices into `specs`: orderedInSlabs(specs)[k] is specs[order[k]].
std::vector<std::size_t> orderInSlabs(const std::vector<ParticleSpec>& specs);
/// The same order of particles given by their columns (positions, radii, ids).
std::vector<std::size_t> orderInSlabs(const std::vector<Vec3>& x_m, const std::vector<double>& radius_m,
                                      const std::vector<int>& id);

/// Particles in structure-of-arrays form. Index i is an array slot; id[i] is the stable id.
/// force/torque hold contact plus bond loads (what particles.csv reports); body loads are separate.
struct ParticleStore
{
  std::vector<int> id;
  std::vector<double> radius_m, mass_kg, inv_mass_per_kg, inertia_kgm2, inv_inertia_per_kgm2;
  std::vector<Vec3> x_m, v_mps, omega_radps;
  std::vector<Vec3> force_n, torque_nm;    ///< contact + bond
  std::vector<double> rolling_resistance_nm;  ///< summed mu_r F_n r; becomes a torque in torque_nm
  std::vector<Vec3> body_force_n, body_torque_nm;  ///< gravity, buoyancy, drag, external
  std::vector<Vec3> external_force_n;
  std::vector<std::uint8_t> kinematic;
  std::vector<int> schedule_index;  ///< into schedules, -1 for dynamic particles
  /// The clump (World's ClumpStore, clumps.h) this particle is a member of, -1 for a free sphere.
  std::vector<int> clump_index;
  std::vector<VelocitySchedule> schedules;

  std::size_t size() const { return id.size(); }
  /// Appends a particle of uniform density; returns its index.
  std::size_t add(const ParticleSpec& spec, double density_kgpm3);
  /// Puts the particles in `order`: index k then holds the particle that was at order[k] (every
  /// column of forEachParticleColumn moves; the schedules stay, their indices move with them).
  void reorder(const std::vector<std::size_t>& order);
};

/// Calls f on every per-particle column of `p` (a ParticleStore or its const), in one order: the
/// one list, which checkpoints (world_state.cpp) and reordering (ParticleStore::reorder) walk, so
/// that a column added to the store and to this list is saved and moved with the others (a test
/// checks that the list names every member).
template <typename Store, typename F>
void forEachParticleColumn(Store& p, F&& f)
{
  f(p.id);
  f(p.radius_m);
  f(p.mass_kg);
  f(p.inv_mass_per_kg);
  f(p.inertia_kgm2);
  f(p.inv_inertia_per_kgm2);
  f(p.x_m);
  f(p.v_mps);
  f(p.omega_radps);
  f(p.force_n);  // the loads of the last evaluation: the next step's first half kick reads them
  f(p.torque_nm);
  f(p.rolling_resistance_nm);
  f(p.body_force_n);
  f(p.body_torque_nm);
  f(p.external_force_n);
  f(p.kinematic);
  f(p.schedule_index);
  f(p.clump_index);
  // p.schedules are not per particle (the kinematic ones index them): saved after the columns
}
}  // namespace ice_ridge_dem

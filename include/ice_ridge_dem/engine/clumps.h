#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ice_ridge_dem/engine/clump_mass.h"
#include "ice_ridge_dem/engine/rigid_rotation.h"
#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Rigid clumps of spheres in the World (issue 27). A clump's members are
/// particles of the ParticleStore (ParticleStore::clump_index says whose), so that the neighbour
/// search, the contacts with other particles and walls and the outputs treat them as spheres; two
/// members of one clump never interact. The clump integrates the sum of its members' loads as one
/// rigid body (velocity Verlet for the centre of mass, NO_SQUISH for the rotation,
/// rigid_rotation.h) and sets its members' positions and velocities from its own.

/// One sphere of a clump as the user gives it.
struct ClumpMemberSpec
{
  int id = 0;                       ///< particle id, unique among particles and members
  Vec3 offset_m = Vec3::Zero();     ///< centre in the clump's own (input) frame, m
  double radius_m = 0.35;
};

/// Definition of one clump. Its mass properties are those of the union of its members
/// (unionMassProperties at the particle material's density); the union's centre of mass is
/// placed at position_m, and orientation turns the input frame of the offsets into the world.
struct ClumpSpec
{
  int id = 0;                                   ///< clump id, unique among clumps
  Vec3 position_m = Vec3::Zero();               ///< centre of mass, world, m
  Quat orientation = Quat::Identity();          ///< input frame -> world, unit
  Vec3 velocity_mps = Vec3::Zero();             ///< of the centre of mass
  Vec3 angular_velocity_radps = Vec3::Zero();   ///< world frame
  std::vector<ClumpMemberSpec> members;         ///< at least one
  /// The union's mass properties when known (unionMassProperties of the members at the World's
  /// density, computed once for a clump added many times, as a keel's slabs in the packing's
  /// stages); World::addClump integrates them (about 1 ms) when absent.
  std::optional<UnionMassProperties> mass;
};

/// Clumps in array-of-structs form (few, each with a list of members).
struct Clump
{
  int id = 0;
  double mass_kg = 0.0, volume_m3 = 0.0;   ///< of the union
  Eigen::Vector3d principal_moments_kgm2 = Eigen::Vector3d::Ones();  ///< I_1 <= I_2 <= I_3
  std::vector<int> member_index;            ///< particle indices, in the spec's order
  std::vector<Vec3> body_offset_m;          ///< members' centres in the principal frame, m
  std::vector<double> member_radius_m;      ///< the members' radii (for the buoyancy), m
  Vec3 x_m = Vec3::Zero();                  ///< centre of mass, m
  Vec3 v_mps = Vec3::Zero();
  RigidRotationState rotation;              ///< principal frame -> world, and its momentum
  /// Rotation from the principal frame to the input frame of the offsets (fixed): the input
  /// frame's orientation, what ClumpSpec::orientation gave, is rotation.q_body_to_world times
  /// its conjugate (inputOrientation).
  Quat principal_to_input = Quat::Identity();
  Vec3 omega_radps = Vec3::Zero();          ///< world angular velocity (from rotation), rad/s
  /// Total loads of the last evaluation: the members' contact and bond loads (torques about the
  /// centre of mass) plus gravity, buoyancy and drag, N and N m; the next first half kick reads them.
  Vec3 force_n = Vec3::Zero(), torque_nm = Vec3::Zero();
};

struct ClumpStore
{
  std::vector<Clump> clumps;
  std::size_t size() const { return clumps.size(); }
  bool empty() const { return clumps.empty(); }
};

/// The orientation of the clump's input frame (ClumpSpec::orientation at the start), unit.
inline Quat inputOrientation(const Clump& clump)
{
  return clump.rotation.q_body_to_world * clump.principal_to_input.conjugate();
}

/// The spec's members as the union's integrations take them.
std::vector<ClumpMember> clumpMembersOf(const ClumpSpec& spec);
/// The union's mass properties of the spec's members at `density_kgpm3` (unionMassProperties).
UnionMassProperties clumpMassProperties(const ClumpSpec& spec, double density_kgpm3);
/// The world centres of a clump's members: its offsets turned by its (normalised) orientation about
/// the union's centre of mass, placed at position_m, as World::addClump places them (to rounding).
/// Uses spec.mass when given, else integrates the centre of mass.
std::vector<Vec3> clumpMemberCentresM(const ClumpSpec& spec);

/// Translational plus rotational kinetic energy of a clump, J.
double clumpKineticEnergyJ(const Clump& clump);
}  // namespace ice_ridge_dem

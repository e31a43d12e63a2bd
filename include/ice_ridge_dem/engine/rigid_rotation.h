#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ice_ridge_dem/engine/vector.h"

namespace ice_ridge_dem
{
/// Rotation of a rigid body (a clump of spheres, issue 27) from its orientation quaternion and
/// principal moments of inertia. Standalone for now: the World and the step do not use it yet.
///
/// Scheme: NO_SQUISH, the symplectic splitting of T.F. Miller III, M. Eleftheriou, P. Pattnaik,
/// A. Ndirango, D. Newns and G.J. Martyna, "Symplectic quaternion scheme for biophysical molecular
/// dynamics", J. Chem. Phys. 116, 8649 (2002), which LAMMPS' fix rigid/nve and rigid/nve/small use
/// (MathExtra::no_squish_rotate). The state is the unit quaternion q (body to world) and its
/// conjugate momentum p = 2 S(q) (0, L_body) (both 4-vectors, scalar first), where S(q) is the
/// matrix of the left product q * a and L_body the angular momentum in the principal (body)
/// frame; L_body,k = 1/2 (P_k q) . p with P_k q = q * (0, e_k). The rotational kinetic energy
/// T = sum_k ((P_k q) . p)^2 / (8 I_k) is a sum of three parts, each of which is a rotation about
/// one principal axis at constant L_body,k and is integrated exactly:
///   q <- cos(zeta t) q + sin(zeta t) P_k q,  p <- cos(zeta t) p + sin(zeta t) P_k p,
///   zeta = (P_k q) . p / (4 I_k) = omega_k / 2.
/// A free step of dt is the symmetric product of these exact flows about the axes
/// 3 (dt/2), 2 (dt/2), 1 (dt), 2 (dt/2), 3 (dt/2); a torque enters as kicks of the momentum,
/// p += t 2 S(q) (0, tau_body) for a kick of duration t, half a step before and after the free
/// rotation (velocity Verlet):
///   kickTorque(dt/2), freeRotate(dt) [with the translation's drift], new torque, kickTorque(dt/2).
/// Why this scheme and not a plain quaternion update (q += dt/2 q * (0, omega), renormalised):
/// it is time-reversible and symplectic, so the energy error stays bounded (O(dt^2), no drift)
/// over any number of steps (a body tumbling about its intermediate axis: 0.09 (omega dt)^2
/// relative, test_clump_body); each sub-flow is an exact rotation, so |q| = 1 holds to rounding
/// without renormalising; and each sub-flow's Hamiltonian is invariant under rotations of the
/// world frame, so a free body's world angular momentum is conserved exactly (to rounding). A
/// first-order explicit update has none of these: its energy drifts, |q| leaves 1 unless it is
/// renormalised, and a free body's angular momentum wanders.
///
/// For a clump the body frame is the principal frame of unionMassProperties (clump_mass.h): the
/// principal moments are its principal_moments_kgm2, and a member at `offset_m` in the members'
/// frame sits at principal_to_members^T (offset_m - centre_of_mass_m) in the body frame.

/// A quaternion and a 4-vector of doubles that Eigen never aligns. The engine may be compiled
/// for the host's vector unit (RIDGE_NATIVE_KERNEL) while the code that calls it is not, and
/// Eigen's aligned Quaterniond and Vector4d then differ in alignment on the two sides (32 bytes
/// with AVX, 16 without): the engine's aligned loads crash on the caller's objects. These types
/// are the same on both sides (Vec3 and Eigen::Matrix3d, not multiples of 16 bytes, always are).
using Quat = Eigen::Quaternion<double, Eigen::DontAlign>;
using Vec4 = Eigen::Matrix<double, 4, 1, Eigen::DontAlign>;

/// Rotational state: orientation and the conjugate momentum of the quaternion.
struct RigidRotationState
{
  /// Rotation from the principal (body) frame to the world frame, unit norm.
  Quat q_body_to_world = Quat::Identity();
  /// p = 2 S(q) (0, L_body), in the order (w, x, y, z) of q's components, kg m^2/s; p . q = 0.
  Vec4 conjugate_momentum = Vec4::Zero();
};

/// The state of a body at orientation `q_body_to_world` (normalised here) rotating at
/// `angular_velocity_world_radps`, with principal moments I_1, I_2, I_3 along the body axes x, y, z.
/// q finite and not zero, the angular velocity finite, every moment finite and > 0; throws
/// std::invalid_argument otherwise.
RigidRotationState makeRigidRotationState(const Quat& q_body_to_world,
                                          const Vec3& angular_velocity_world_radps,
                                          const Eigen::Vector3d& principal_moments_kgm2);

/// Angular momentum in the body (principal) frame, L_body,k = 1/2 (P_k q) . p, kg m^2/s.
Vec3 bodyAngularMomentum(const RigidRotationState& state);
/// Angular momentum in the world frame, R(q) L_body, kg m^2/s.
Vec3 worldAngularMomentum(const RigidRotationState& state);
/// Angular velocity in the body frame, L_body,k / I_k, rad/s.
Vec3 bodyAngularVelocity(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2);
/// Angular velocity in the world frame, R(q) omega_body, rad/s.
Vec3 worldAngularVelocity(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2);
/// Rotational kinetic energy sum_k L_body,k^2 / (2 I_k), J.
double rotationalKineticEnergyJ(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2);

/// A torque impulse: p += duration_s 2 S(q) (0, R(q)^T torque_world_nm), which adds
/// duration_s * torque to the world angular momentum at fixed orientation. In a velocity-Verlet
/// step duration_s is dt/2, before and after freeRotate. Torque and duration finite; throws
/// std::invalid_argument otherwise.
void kickTorque(RigidRotationState& state, const Vec3& torque_world_nm, double duration_s);

/// Torque-free rotation over dt_s (any sign; a negative dt runs it backwards): the NO_SQUISH
/// sequence of exact rotations about the principal axes 3, 2, 1, 2, 3 (dt/2, dt/2, dt, dt/2,
/// dt/2). Moments finite and > 0, dt_s finite; throws std::invalid_argument otherwise.
void freeRotate(RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2, double dt_s);
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/engine/rigid_rotation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ice_ridge_dem
{
namespace
{
/// q as the 4-vector (w, x, y, z).
Eigen::Vector4d asVector(const Quat& q)
{
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

Quat asQuaternion(const Eigen::Vector4d& v)
{
  return Quat(v[0], v[1], v[2], v[3]);  // (w, x, y, z)
}

/// P_k a = a * (0, e_k) for k = 1, 2, 3: the permutations of Miller et al. (2002).
template <int k>
Eigen::Vector4d permute(const Eigen::Vector4d& a)
{
  static_assert(k >= 1 && k <= 3);
  if constexpr (k == 1)
    return Eigen::Vector4d(-a[1], a[0], a[3], -a[2]);
  else if constexpr (k == 2)
    return Eigen::Vector4d(-a[2], -a[3], a[0], a[1]);
  else
    return Eigen::Vector4d(-a[3], a[2], -a[1], a[0]);
}

/// S(q) (0, v) = q * (0, v).
Eigen::Vector4d leftProductOfPure(const Eigen::Vector4d& q, const Vec3& v)
{
  return permute<1>(q) * v.x() + permute<2>(q) * v.y() + permute<3>(q) * v.z();
}

/// cos x and sin x. A DEM step turns a body by 1e-4 rad or so: below 1e-2 rad the Taylor
/// polynomials to x^8 and x^7 are exact to rounding (the next terms are below 3e-22 of the
/// value) and several times cheaper than the library's sincos.
inline void cosAndSin(double x, double& c, double& s)
{
  if (std::abs(x) < 1e-2)
  {
    // The coefficients' reciprocals as products: a division costs several multiplications.
    const double x2 = x * x;
    s = x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0))));
    c = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0))));
    return;
  }
  c = std::cos(x);
  s = std::sin(x);
}

/// The exact flow of the part ((P_k q) . p)^2 / (8 I_k) of the kinetic energy over t
/// (`quarter_inverse_moment` = 1 / (4 I_k)).
template <int k>
void rotateAboutPrincipalAxis(double quarter_inverse_moment, double t_s, Eigen::Vector4d& q, Eigen::Vector4d& p)
{
  const Eigen::Vector4d kq = permute<k>(q), kp = permute<k>(p);
  const double zeta = p.dot(kq) * quarter_inverse_moment;
  double c = 0.0, s = 0.0;
  cosAndSin(zeta * t_s, c, s);
  q = c * q + s * kq;
  p = c * p + s * kp;
}

void validateMoments(const char* caller, const Eigen::Vector3d& moments)
{
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(moments[k]) || moments[k] <= 0.0)
      throw std::invalid_argument(std::string(caller) + ": principal_moments_kgm2[" + std::to_string(k) +
                                  "] must be finite and > 0");
}
}  // namespace

RigidRotationState makeRigidRotationState(const Quat& q_body_to_world,
                                          const Vec3& angular_velocity_world_radps,
                                          const Eigen::Vector3d& principal_moments_kgm2)
{
  const double norm = q_body_to_world.norm();
  if (!q_body_to_world.coeffs().allFinite() || !(norm > 0.0))
    throw std::invalid_argument("makeRigidRotationState: q_body_to_world must be finite and not zero");
  if (!angular_velocity_world_radps.allFinite())
    throw std::invalid_argument("makeRigidRotationState: angular_velocity_world_radps must be finite");
  validateMoments("makeRigidRotationState", principal_moments_kgm2);
  RigidRotationState state;
  state.q_body_to_world = q_body_to_world.normalized();
  const Vec3 omega_body = state.q_body_to_world.conjugate() * angular_velocity_world_radps;
  const Vec3 momentum_body = principal_moments_kgm2.cwiseProduct(omega_body);
  state.conjugate_momentum = 2.0 * leftProductOfPure(asVector(state.q_body_to_world), momentum_body);
  return state;
}

Vec3 bodyAngularMomentum(const RigidRotationState& state)
{
  const Eigen::Vector4d q = asVector(state.q_body_to_world);
  const Eigen::Vector4d p = state.conjugate_momentum;
  return 0.5 * Vec3(permute<1>(q).dot(p), permute<2>(q).dot(p), permute<3>(q).dot(p));
}

Vec3 worldAngularMomentum(const RigidRotationState& state)
{
  return state.q_body_to_world * bodyAngularMomentum(state);
}

Vec3 bodyAngularVelocity(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2)
{
  return bodyAngularMomentum(state).cwiseQuotient(principal_moments_kgm2);
}

Vec3 worldAngularVelocity(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2)
{
  return state.q_body_to_world * bodyAngularVelocity(state, principal_moments_kgm2);
}

double rotationalKineticEnergyJ(const RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2)
{
  const Vec3 l = bodyAngularMomentum(state);
  return 0.5 * (l.x() * l.x() / principal_moments_kgm2.x() + l.y() * l.y() / principal_moments_kgm2.y() +
                l.z() * l.z() / principal_moments_kgm2.z());
}

void kickTorque(RigidRotationState& state, const Vec3& torque_world_nm, double duration_s)
{
  if (!torque_world_nm.allFinite())
    throw std::invalid_argument("kickTorque: torque_world_nm must be finite");
  if (!std::isfinite(duration_s))
    throw std::invalid_argument("kickTorque: duration_s must be finite");
  const Vec3 torque_body = state.q_body_to_world.conjugate() * torque_world_nm;
  state.conjugate_momentum += (2.0 * duration_s) * leftProductOfPure(asVector(state.q_body_to_world), torque_body);
}

void freeRotate(RigidRotationState& state, const Eigen::Vector3d& principal_moments_kgm2, double dt_s)
{
  validateMoments("freeRotate", principal_moments_kgm2);
  if (!std::isfinite(dt_s))
    throw std::invalid_argument("freeRotate: dt_s must be finite");
  Eigen::Vector4d q = asVector(state.q_body_to_world);
  Eigen::Vector4d p = state.conjugate_momentum;
  const double half = 0.5 * dt_s;
  const Eigen::Vector3d quarter_inverse = (4.0 * principal_moments_kgm2).cwiseInverse();
  rotateAboutPrincipalAxis<3>(quarter_inverse.z(), half, q, p);
  rotateAboutPrincipalAxis<2>(quarter_inverse.y(), half, q, p);
  rotateAboutPrincipalAxis<1>(quarter_inverse.x(), dt_s, q, p);
  rotateAboutPrincipalAxis<2>(quarter_inverse.y(), half, q, p);
  rotateAboutPrincipalAxis<3>(quarter_inverse.z(), half, q, p);
  state.q_body_to_world = asQuaternion(q);
  state.conjugate_momentum = p;
}
}  // namespace ice_ridge_dem

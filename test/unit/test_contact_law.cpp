// Closed-form checks of the Hertz-Mindlin law (docs/model.md sections 1 and 5).
#include <cmath>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/contact_law.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

Material ice()
{
  return Material{};  // Table 1: E = 2.7 GPa, nu = 0.35, rho = 920
}

Material rigid()
{
  Material m;
  m.youngs_modulus_pa = INFINITY;
  return m;
}

TEST(HertzNormal, PairForceMatchesReferenceValues)
{
  const double e_eff = effectiveYoungsModulusPa(ice(), ice());
  const double r_eff = effectiveRadiusM(0.35, 0.35);
  EXPECT_DOUBLE_EQ(r_eff, 0.175);
  EXPECT_NEAR(e_eff, 2.7e9 / (2.0 * (1.0 - 0.35 * 0.35)), 1.0);
  EXPECT_NEAR(hertzNormalForceN(e_eff, r_eff, 1e-3), 27135.9, 0.1);
  EXPECT_NEAR(hertzNormalForceN(e_eff, r_eff, 1e-4), 858.11, 0.01);
}

TEST(HertzNormal, RigidWallDoublesTheEffectiveModulus)
{
  const double e_rigid = effectiveYoungsModulusPa(ice(), rigid());
  EXPECT_NEAR(e_rigid, 2.7e9 / (1.0 - 0.35 * 0.35), 1.0);
  EXPECT_NEAR(hertzNormalForceN(e_rigid, 0.35, 1e-3), 76751.9, 0.1);
  // An ice wall is half as stiff as a rigid one.
  EXPECT_NEAR(hertzNormalForceN(effectiveYoungsModulusPa(ice(), ice()), 0.35, 1e-3), 76751.9 / 2.0, 0.1);
}

TEST(HertzNormal, StiffnessIsTheDerivativeOfTheForce)
{
  const double e_eff = 1.5e9, r = 0.2, d = 5e-4, h = 1e-9;
  const double numeric = (hertzNormalForceN(e_eff, r, d + h) - hertzNormalForceN(e_eff, r, d - h)) / (2 * h);
  EXPECT_NEAR(hertzNormalStiffnessNpm(e_eff, r, d), numeric, 1e-6 * numeric);
  // Energy: 2/5 F delta is the integral of F.
  const double integral = 4.0 / 3.0 * e_eff * std::sqrt(r) * std::pow(d, 2.5) / 2.5;
  EXPECT_NEAR(hertzElasticEnergyJ(hertzNormalForceN(e_eff, r, d), d), integral, 1e-9 * integral);
}

TEST(Mindlin, TangentialStiffnessMatchesReference)
{
  const double g_eff = effectiveShearModulusPa(ice(), ice());
  // 1/G* = 2 * 2 (2 - nu)(1 + nu) / E
  EXPECT_NEAR(g_eff, 2.7e9 / (4.0 * 1.65 * 1.35), 1.0);
  const double s_t = mindlinTangentialStiffnessNpm(g_eff, 0.175, 1e-3);
  EXPECT_NEAR(s_t, 3.2070e7, 0.0001e7);
  EXPECT_NEAR(s_t * 1e-4, 3207.0, 0.1);
}

ContactInput restingContact(double overlap)
{
  ContactInput in;
  in.normal = Vec3::UnitZ();
  in.overlap_m = overlap;
  in.relative_velocity_mps = Vec3::Zero();
  in.radius_eff_m = 0.175;
  in.mass_eff_kg = 100.0;
  return in;
}

TEST(Mindlin, SpringForceFromHistoryWithoutSliding)
{
  const HertzMindlinParams params = makeHertzMindlinParams(ice(), ice(), false);
  Vec3 history(1e-4, 0.0, 0.0);
  const ContactOutput out = hertzMindlinContact(params, restingContact(1e-3), history, 1e-5);
  EXPECT_FALSE(out.sliding);
  EXPECT_NEAR(out.normal_force_n, 27135.9, 0.1);
  EXPECT_NEAR(out.tangential_force_n.x(), -3207.0, 0.1);
  EXPECT_NEAR(out.tangential_force_n.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(history.x(), 1e-4);
}

TEST(Mindlin, CoulombCapLimitsForceAndResetsHistory)
{
  const HertzMindlinParams params = makeHertzMindlinParams(ice(), ice(), false);
  Vec3 history(0.0, 1e-3, 0.0);  // spring force 32 kN > 0.5 * 27.1 kN
  ContactInput in = restingContact(1e-3);
  in.relative_velocity_mps = Vec3(0.0, 0.2, 0.0);  // sliding on: no tangential damping
  const ContactOutput out = hertzMindlinContact(params, in, history, 1e-5);
  EXPECT_TRUE(out.sliding);
  const double cap = 0.5 * std::abs(out.normal_force_n);
  EXPECT_NEAR(out.tangential_force_n.norm(), cap, 1e-9 * cap);
  EXPECT_LT(out.tangential_force_n.y(), 0.0);
  const double s_t = mindlinTangentialStiffnessNpm(params.shear_modulus_eff_pa, 0.175, 1e-3);
  EXPECT_NEAR(history.y(), cap / s_t, 1e-15);
  EXPECT_NEAR(out.friction_power_w, cap * 0.2, 1e-9 * cap);
}

TEST(Mindlin, DampingOpposesTangentialVelocityWhileSticking)
{
  const HertzMindlinParams params = makeHertzMindlinParams(ice(), ice(), false);
  Vec3 history = Vec3::Zero();
  ContactInput in = restingContact(1e-3);
  in.relative_velocity_mps = Vec3(1e-3, 0.0, 0.0);
  const double dt = 1e-5;
  const ContactOutput out = hertzMindlinContact(params, in, history, dt);
  const double s_t = mindlinTangentialStiffnessNpm(params.shear_modulus_eff_pa, 0.175, 1e-3);
  const double c_t = dampingCoefficientNspm(params.damping_factor, s_t, 100.0);
  EXPECT_FALSE(out.sliding);
  EXPECT_NEAR(history.x(), 1e-3 * dt, 1e-18);
  EXPECT_NEAR(out.tangential_force_n.x(), -s_t * 1e-3 * dt - c_t * 1e-3, 1e-9);
}

TEST(Damping, NormalDampingCoefficientFollowsEdem)
{
  const double beta = dampingRatio(0.8);
  EXPECT_NEAR(beta, std::log(0.8) / std::sqrt(std::log(0.8) * std::log(0.8) + kPi * kPi), 1e-15);
  EXPECT_DOUBLE_EQ(dampingRatio(1.0), 0.0);
  const HertzMindlinParams params = makeHertzMindlinParams(ice(), ice(), false);
  EXPECT_NEAR(params.damping_factor, -2.0 * std::sqrt(5.0 / 6.0) * beta, 1e-15);
  ContactInput in = restingContact(1e-3);
  in.relative_velocity_mps = Vec3(0.0, 0.0, -0.5);  // approaching
  Vec3 history = Vec3::Zero();
  const ContactOutput out = hertzMindlinContact(params, in, history, 1e-5);
  const double s_n = hertzNormalStiffnessNpm(params.youngs_modulus_eff_pa, 0.175, 1e-3);
  EXPECT_NEAR(out.normal_force_n - out.elastic_normal_force_n,
              dampingCoefficientNspm(params.damping_factor, s_n, 100.0) * 0.5, 1e-6);
}

TEST(Damping, ClampSwitchKeepsTheNormalForceRepulsive)
{
  ContactInput in = restingContact(1e-6);
  in.relative_velocity_mps = Vec3(0.0, 0.0, 5.0);  // separating fast: damping exceeds the spring
  Vec3 history = Vec3::Zero();
  const ContactOutput unclamped = hertzMindlinContact(makeHertzMindlinParams(ice(), ice(), false), in, history, 1e-5);
  EXPECT_LT(unclamped.normal_force_n, 0.0);
  history.setZero();
  const ContactOutput clamped = hertzMindlinContact(makeHertzMindlinParams(ice(), ice(), true), in, history, 1e-5);
  EXPECT_EQ(clamped.normal_force_n, 0.0);
  EXPECT_GT(clamped.damping_power_w, 0.0);
}

TEST(TangentialHistory, RotationKeepsMagnitudeAndLiesInTangentPlane)
{
  const Vec3 history(1e-4, 2e-4, -3e-4);
  const Vec3 normal = Vec3(0.3, -0.2, 1.0).normalized();
  const Vec3 rotated = rotateIntoTangentPlane(history, normal);
  EXPECT_NEAR(rotated.norm(), history.norm(), 1e-18);
  EXPECT_NEAR(rotated.dot(normal), 0.0, 1e-18);
  EXPECT_EQ(rotateIntoTangentPlane(Vec3::Zero(), normal), Vec3::Zero());
}

TEST(RollingFriction, TypeATorqueOpposesSpin)
{
  EXPECT_NEAR(rollingResistanceNm(0.001, 1e4, 0.3), 0.001 * 1e4 * 0.3, 1e-15);
  EXPECT_EQ(rollingResistanceNm(0.001, -5.0, 0.3), 0.0);  // no elastic load, no resistance
  const Vec3 omega(0.0, 2.0, 0.0);
  const Vec3 tau = rollingFrictionTorqueNm(3.0, omega, 100.0, 1e-4);
  EXPECT_NEAR(tau.y(), -3.0, 1e-12);
  EXPECT_NEAR(tau.x(), 0.0, 1e-15);
  EXPECT_EQ(rollingFrictionTorqueNm(3.0, Vec3::Zero(), 100.0, 1e-4), Vec3::Zero());
}

TEST(RollingFriction, AntiChatterGuardNeverReversesSpinInOneStep)
{
  const Vec3 omega(0.0, 0.0, 1e-4);
  const double inertia = 2.0, dt = 1e-4;
  const Vec3 tau = rollingFrictionTorqueNm(50.0, omega, inertia, dt);
  EXPECT_NEAR(tau.z(), -inertia * 1e-4 / dt, 1e-12);  // brings omega exactly to zero
  EXPECT_GE((omega + tau * dt / inertia).z(), -1e-18);
}

TEST(TimeStep, RayleighStepOfTheSmallestBlock)
{
  EXPECT_NEAR(rayleighTimeStepS(0.2275, ice()), 7.342e-4, 0.0005e-4);
  EXPECT_DOUBLE_EQ(shearModulusPa(ice()), 1e9);
}
}  // namespace
}  // namespace ice_ridge_dem

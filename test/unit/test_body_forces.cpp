// Closed-form checks of buoyancy and drag (docs/model.md section 3).
#include <cmath>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

TEST(Buoyancy, SubmergedDepthIsClamped)
{
  EXPECT_DOUBLE_EQ(submergedDepthM(0.0, 1.0, 0.5), 0.0);   // above water
  EXPECT_DOUBLE_EQ(submergedDepthM(0.0, -1.0, 0.5), 1.0);  // fully submerged: 2R
  EXPECT_DOUBLE_EQ(submergedDepthM(0.0, 0.1, 0.5), 0.4);
}

TEST(Buoyancy, CapVolumeLimits)
{
  const double r = 0.35;
  EXPECT_NEAR(sphericalCapVolumeM3(r, 2 * r), 4.0 / 3.0 * kPi * r * r * r, 1e-15);
  EXPECT_NEAR(sphericalCapVolumeM3(r, r), 2.0 / 3.0 * kPi * r * r * r, 1e-15);
  EXPECT_DOUBLE_EQ(sphericalCapVolumeM3(r, 0.0), 0.0);
}

TEST(Buoyancy, FloatingIceSphereDraft)
{
  // Equilibrium: rho_w V_s = rho_i V, i.e. x^2 (3 - x) / 4 = 920/1028 with x = h/R.
  const Water water;
  const double r = 0.35, g = 9.81;
  const double weight = 920.0 * 4.0 / 3.0 * kPi * r * r * r * g;
  const double z_float = r - 1.5978 * r;  // centre height when h = 1.5978 R
  EXPECT_NEAR(buoyancyForceN(water, g, z_float, r) / weight, 1.0, 1e-4);
  const double fully = buoyancyForceN(water, g, -5.0, r);
  EXPECT_NEAR(fully - weight, (1028.0 - 920.0) * g * 4.0 / 3.0 * kPi * r * r * r, 1e-9);
}

TEST(Buoyancy, PotentialIsConsistentWithForce)
{
  const Water water;
  const double r = 0.3, g = 9.81, h = 1e-6;
  for (double z : { 0.5, 0.2, 0.0, -0.25, -0.31, -2.0 })
  {
    const double numeric = -(buoyancyPotentialJ(water, g, z + h, r) - buoyancyPotentialJ(water, g, z - h, r)) / (2 * h);
    EXPECT_NEAR(numeric, buoyancyForceN(water, g, z, r), 1e-4) << "z = " << z;
  }
}

TEST(Drag, QuadraticOnTheSubmergedFraction)
{
  Water water;
  water.drag_coefficient = 0.8;
  const double r = 0.4;
  const Vec3 v(0.0, 0.3, -0.4);  // |v| = 0.5
  const Vec3 f = dragForceN(water, -3.0, r, v);
  EXPECT_NEAR(f.z(), -0.5 * 1028.0 * 0.8 * kPi * r * r * 0.5 * -0.4, 1e-9);
  // Half submerged: half the area.
  EXPECT_NEAR(dragForceN(water, 0.0, r, v).z(), 0.5 * f.z(), 1e-9);
  EXPECT_EQ(dragForceN(water, 3.0, r, v), Vec3::Zero());
  water.drag_coefficient = 0.0;
  EXPECT_EQ(dragForceN(water, -3.0, r, v), Vec3::Zero());
}

TEST(Drag, RotationalOnTheSubmergedFraction)
{
  Water water;
  water.drag_coefficient = 0.8;
  const double r = 0.4;
  const Vec3 omega(0.0, 0.6, 0.8);  // |omega| = 1
  const Vec3 t = dragTorqueNm(water, -3.0, r, omega);
  EXPECT_NEAR(t.z(), -0.5 * 1028.0 * 0.8 * std::pow(r, 5) * 0.8, 1e-12);
  EXPECT_NEAR(dragTorqueNm(water, 0.0, r, omega).z(), 0.5 * t.z(), 1e-12);  // half submerged
  EXPECT_EQ(dragTorqueNm(water, 3.0, r, omega), Vec3::Zero());
  // R^5 given: the law scales with it (a sphere of twice the radius, 32 times the torque).
  EXPECT_NEAR(rotationalDragOfFifthPowerNm(water, std::pow(2.0 * r, 5), 1.0, omega).z() / t.z(), 32.0, 1e-12);
}

TEST(Drag, TheStepsSphereDragIsBothLawsAtOneWetFraction)
{
  // What the step's body loads call (sphereDrag, with the R^5 it keeps) against the two laws on
  // their own, to the bit, from dry to wholly under water.
  Water water;
  water.drag_coefficient = 1.0;
  const Vec3 v(0.1, -0.2, 0.3), omega(-0.5, 0.25, 2.0);
  for (double r : { 0.23, 0.4, 0.47 })
    for (double z : { 1.0, 0.3, 0.0, -0.2, -1.0 })
    {
      const SphereDrag drag = sphereDrag(water, z, r, std::pow(r, 5), v, omega);
      EXPECT_EQ(drag.force_n, dragForceN(water, z, r, v)) << "r " << r << " z " << z;
      EXPECT_EQ(drag.torque_nm, dragTorqueNm(water, z, r, omega)) << "r " << r << " z " << z;
    }
}
}  // namespace
}  // namespace ice_ridge_dem

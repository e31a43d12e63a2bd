// Closed-form checks of the freeze-bond law (docs/model.md section 2).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{
constexpr double kS = 1e8, kSigma = 1e5, kDiss = 2e-5;

TEST(BondSection, AreaAndMomentsOfTheDisk)
{
  const BondSection s = bondSection(0.5 * 0.35);
  EXPECT_NEAR(s.area_m2, 0.096211, 1e-6);
  EXPECT_NEAR(s.bending_inertia_m4, kPi * std::pow(0.175, 4) / 4.0, 1e-15);
  EXPECT_NEAR(s.polar_inertia_m4, 2.0 * s.bending_inertia_m4, 1e-15);
}

TEST(BondTrial, IncrementsFollowPotyondyCundall)
{
  const BondSection s = bondSection(0.2);
  BondTrial t;
  const Vec3 n = Vec3::UnitX();
  incrementBondTrial(t, s, kS, 2.0 * kS, n, Vec3(1e-3, 2e-3, 0.0), Vec3(3e-3, 0.0, 4e-3), 0.5);
  EXPECT_NEAR(t.normal_force_n, kS * s.area_m2 * 1e-3 * 0.5, 1e-9);            // tension positive
  EXPECT_NEAR(t.shear_force_n.y(), -2.0 * kS * s.area_m2 * 2e-3 * 0.5, 1e-9);  // resists the slip
  EXPECT_NEAR(t.shear_force_n.x(), 0.0, 1e-12);
  EXPECT_NEAR(t.twist_moment_nm, -2.0 * kS * s.polar_inertia_m4 * 3e-3 * 0.5, 1e-12);
  EXPECT_NEAR(t.bending_moment_nm.z(), -kS * s.bending_inertia_m4 * 4e-3 * 0.5, 1e-12);
}

TEST(BondTrial, RigidRotationKeepsMagnitudes)
{
  BondTrial t;
  t.normal_force_n = 5.0;
  t.shear_force_n = Vec3(0.0, 3.0, 4.0);
  t.bending_moment_nm = Vec3(0.0, -1.0, 2.0);
  const Vec3 old_n = Vec3::UnitX(), new_n = Vec3(1.0, 0.1, -0.05).normalized();
  rotateBondTrial(t, old_n, new_n);
  EXPECT_NEAR(t.shear_force_n.norm(), 5.0, 1e-12);
  EXPECT_NEAR(t.bending_moment_nm.norm(), std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(t.shear_force_n.dot(new_n), 0.0, 1e-12);  // still in the (new) tangent plane
  EXPECT_DOUBLE_EQ(t.normal_force_n, 5.0);
}

TEST(BondStress, EffectiveStressIsTheStiffnessTimesTheEffectiveSeparation)
{
  // Paper eq. 5: in the elastic range sigma* = S_Bn delta* for any mix of opening, slip,
  // bending and twist of the same effective separation.
  const double beta = 2.0, r = 0.175;
  const BondSection s = bondSection(r);
  const double opening = 3e-4, slip = 4e-4;
  BondTrial t;
  t.normal_force_n = kS * s.area_m2 * opening;
  t.shear_force_n = Vec3(0.0, beta * kS * s.area_m2 * slip, 0.0);
  const double delta_star = std::sqrt(opening * opening + slip * slip);
  EXPECT_NEAR(bondEffectiveStressPa(t, s, beta, true), kS * delta_star, 1e-6 * kS * delta_star);
  // Bending by an angle theta opens the rim by theta r_B.
  BondTrial b;
  b.bending_moment_nm = Vec3(0.0, kS * s.bending_inertia_m4 * 2e-3, 0.0);
  EXPECT_NEAR(bondEffectiveStressPa(b, s, beta, true), kS * 2e-3 * r, 1e-6);
  // Twist by phi shears the rim by phi r_B.
  BondTrial w;
  w.twist_moment_nm = beta * kS * s.polar_inertia_m4 * 2e-3;
  EXPECT_NEAR(bondEffectiveStressPa(w, s, beta, true), kS * 2e-3 * r, 1e-6);
}

TEST(BondStress, ZeroShearFactorNeedsNoDivision)
{
  const BondSection s = bondSection(0.2);
  BondTrial t;
  t.normal_force_n = 100.0;
  t.shear_force_n = Vec3(0.0, 50.0, 0.0);  // cannot arise with S_Bt = 0, must not matter
  const double stress = bondEffectiveStressPa(t, s, 0.0, true);
  EXPECT_TRUE(std::isfinite(stress));
  EXPECT_NEAR(stress, 100.0 / s.area_m2, 1e-9);
}

TEST(BondStress, CompressionSwitch)
{
  const BondSection s = bondSection(0.2);
  BondTrial t;
  t.normal_force_n = -100.0;
  EXPECT_NEAR(bondEffectiveStressPa(t, s, 1.0, true), 100.0 / s.area_m2, 1e-9);  // paper-literal |F_Bn|
  EXPECT_EQ(bondEffectiveStressPa(t, s, 1.0, false), 0.0);
}

TEST(BondStress, TheCheapBoundNeverHidesDamage)
{
  // The step skips the exact sigma* when the 1-norm bound says it is below the threshold. That
  // must never hide a stress above it, and it must say so for every stress below 1/sqrt(3) of it.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const BondSection s = bondSection(0.175);
  int skipped = 0;
  for (double beta : { 0.0, 0.5, 1.0, 5.0 })
  {
    const double inv_beta_sq = beta > 0.0 ? 1.0 / (beta * beta) : 0.0;
    for (int n = 0; n < 20000; ++n)
    {
      BondTrial t;
      t.normal_force_n = 1e4 * u(rng);
      t.shear_force_n = 1e4 * Vec3(u(rng), u(rng), u(rng));
      t.twist_moment_nm = 1e3 * u(rng);
      t.bending_moment_nm = 1e3 * Vec3(u(rng), u(rng), u(rng));
      const bool compression = n % 2 == 0;
      const double exact = bondEffectiveStressPa(t, s, beta, compression);
      const double threshold = exact * (1.0 + 0.9 * u(rng));
      const bool surely = bondStressSurelyAtMost(t, s, inv_beta_sq, compression, threshold);
      if (surely)
      {
        EXPECT_LE(exact, threshold);
        ++skipped;
      }
      if (exact * std::sqrt(3.0) < threshold)
      {
        EXPECT_TRUE(surely) << exact << " " << threshold;
      }
    }
  }
  EXPECT_GT(skipped, 10000);
  // A pure normal load is bounded exactly: no square root needed at any threshold above it.
  BondTrial axial;
  axial.normal_force_n = 1e4;
  EXPECT_TRUE(bondStressSurelyAtMost(axial, s, 1.0, true, 1e4 / s.area_m2 * (1.0 + 1e-12)));
  EXPECT_FALSE(bondStressSurelyAtMost(axial, s, 1.0, true, 1e4 / s.area_m2 * (1.0 - 1e-12)));
}

TEST(BondDamage, ThresholdIsTheStrengthUntilTheOnset)
{
  BondDamage d;
  EXPECT_EQ(bondDamageThresholdPa(d, kS, kSigma), kSigma);
  d = updateBondDamage(d, 0.7 * kSigma, kS, kSigma, kDiss);
  EXPECT_EQ(d.max_separation_m, 0.0);  // elastic: nothing to remember
  d = updateBondDamage(d, kSigma + 0.5 * kS * kDiss, kS, kSigma, kDiss);
  EXPECT_DOUBLE_EQ(bondDamageThresholdPa(d, kS, kSigma), kSigma + 0.5 * kS * kDiss);
}

TEST(BondDamage, LinearSofteningEnvelopeAndFailure)
{
  const double onset = kSigma / kS;  // 1 mm
  BondDamage d;
  d = updateBondDamage(d, kS * 0.5 * onset, kS, kSigma, kDiss);
  EXPECT_EQ(d.state, BondStatus::Intact);
  EXPECT_EQ(d.damage, 0.0);
  d = updateBondDamage(d, kS * onset, kS, kSigma, kDiss);
  EXPECT_EQ(d.state, BondStatus::Intact);  // at the peak, not past it
  const double delta = onset + 0.25 * kDiss;
  d = updateBondDamage(d, kS * delta, kS, kSigma, kDiss);
  EXPECT_EQ(d.state, BondStatus::Softening);
  // Transmitted stress (1 - D) S delta lies on the envelope sigma_cr (1 - (delta - delta0)/delta_diss).
  EXPECT_NEAR((1.0 - d.damage) * kS * delta, 0.75 * kSigma, 1e-6);
  d = updateBondDamage(d, kS * (onset + kDiss), kS, kSigma, kDiss);
  EXPECT_EQ(d.state, BondStatus::Broken);
}

TEST(BondDamage, UnloadingKeepsDamageAndMaximumSeparation)
{
  const double onset = kSigma / kS;
  BondDamage d = updateBondDamage(BondDamage(), kS * (onset + 0.5 * kDiss), kS, kSigma, kDiss);
  const double damage = d.damage;
  const double max_sep = d.max_separation_m;
  for (double fraction : { 0.8, 0.3, 0.0, 0.6 })
  {
    d = updateBondDamage(d, kS * fraction * onset, kS, kSigma, kDiss);
    EXPECT_EQ(d.damage, damage);
    EXPECT_EQ(d.max_separation_m, max_sep);
    EXPECT_EQ(d.state, BondStatus::Softening);
  }
}

TEST(BondEnergy, SecantEnergyOfADamagedBond)
{
  const BondSection s = bondSection(0.175);
  BondTrial t;
  t.normal_force_n = kS * s.area_m2 * 1e-3;
  const double undamaged = bondElasticEnergyJ(t, s, kS, kS, 0.0);
  EXPECT_NEAR(undamaged, 0.5 * kS * s.area_m2 * 1e-6, 1e-9);
  EXPECT_NEAR(bondElasticEnergyJ(t, s, kS, kS, 0.4), 0.6 * undamaged, 1e-12);
  EXPECT_TRUE(std::isfinite(bondElasticEnergyJ(t, s, kS, 0.0, 0.0)));
}
}  // namespace
}  // namespace ice_ridge_dem

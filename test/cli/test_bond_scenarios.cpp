// Freeze bonds through the real `ridge_dem scene` (docs/model.md sections 2 and 5).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem::test
{
namespace
{
constexpr double kStrength = 1e5, kStiffness = 1e8;
const double kRadiusB = 0.175;  // BDS 0.5 of R = 0.35
const double kArea = kPi * kRadiusB * kRadiusB;
const double kBendingJ = kPi * std::pow(kRadiusB, 4) / 4.0, kPolarJ = 2.0 * kBendingJ;

struct Curve
{
  std::vector<double> t, x, f;  ///< time, the driven coordinate, the load on the driven particle
};

/// The driven particle's (id 1) history: a coordinate and a load column, from particles.csv.
Curve drivenCurve(const CliRun& run, const std::string& coordinate, const std::string& load)
{
  const CsvTable p = run.csv("particles.csv").where("id", 1);
  Curve c;
  for (std::size_t r = 0; r < p.rows.size(); ++r)
  {
    c.t.push_back(p.at(r, "time_s"));
    c.x.push_back(p.at(r, coordinate));
    c.f.push_back(p.at(r, load));
  }
  return c;
}

double peakMagnitude(const std::vector<double>& f, std::size_t* at = nullptr)
{
  std::size_t best = 0;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (std::abs(f[k]) > std::abs(f[best]))
      best = k;
  if (at)
    *at = best;
  return std::abs(f[best]);
}

CliRun runBond(const std::vector<std::string>& overrides, const std::string& name)
{
  CliRun run = runCli("scene", testData("bonded_pair.yaml"), overrides, name);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return run;
}

TEST(BondTension, PeakAndLinearSofteningToFailure)
{
  const CliRun run = runBond({}, "bond_tension");
  const Curve c = drivenCurve(run, "x_m", "fx_n");
  std::size_t at = 0;
  const double peak = peakMagnitude(c.f, &at);
  EXPECT_NEAR(peak, kStrength * kArea, 0.5);  // 9621.1 N
  EXPECT_NEAR(kArea * kStrength, 9621.1, 0.05);
  EXPECT_NEAR((c.x[at] - 0.35) * 1e3, 1.000, 0.005);
  for (std::size_t k = 0; k < c.x.size(); ++k)
  {
    const double opening = c.x[k] - 0.35;
    if (opening < 0.99e-3)  // elastic: F = S A delta, pulling back on the driven sphere
    {
      EXPECT_NEAR(c.f[k], -kStiffness * kArea * opening, 1e-6 * peak + 1e-9);
    }
    else if (opening > 1.001e-3 && opening < 1.0195e-3)  // softening: the envelope
    {
      EXPECT_NEAR(c.f[k], -kStrength * kArea * (1.0 - (opening - 1e-3) / 2e-5), 0.01 * peak);
    }
    else if (opening > 1.0205e-3)
    {
      EXPECT_EQ(c.f[k], 0.0) << "opening " << opening;
    }
  }
  // Energy to break one bond monotonically: A sigma_cr (delta0 + delta_diss) / 2.
  const double expected = kArea * kStrength * (1e-3 + 2e-5) / 2.0;
  EXPECT_NEAR(expected, 4.9068, 1e-4);
  const nlohmann::json s = run.summary();
  EXPECT_NEAR(s["energy"]["bond_dissipated_j"].get<double>(), expected, 0.002 * expected);
  EXPECT_NEAR(s["energy"]["boundary_work_j"].get<double>(), expected, 0.002 * expected);
  EXPECT_EQ(s["bonds_broken"], 1);
  const CsvTable b = run.csv("bonds.csv");
  EXPECT_EQ(b.text.back()[b.column("state")], "broken");
}

TEST(BondShear, PureShearPeakIsBetaTimesTheStrength)
{
  for (double beta : { 1.0, 2.0 })
  {
    // delta* equals the slip in pure shear, so the peak comes at 1 mm of slip for any beta.
    const CliRun run = runBond({ "bond.shear_factor=" + std::to_string(beta), "particles.1.velocity_mps=[0, 0.01, 0]" },
                               "bond_shear");
    const Curve c = drivenCurve(run, "y_m", "fy_n");
    std::size_t at = 0;
    EXPECT_NEAR(peakMagnitude(c.f, &at), beta * kStrength * kArea, 0.005 * beta * kStrength * kArea) << beta;
    EXPECT_NEAR(c.x[at] * 1e3, 1.0, 0.01) << beta;
    EXPECT_EQ(c.f.back(), 0.0);
  }
}

TEST(BondBending, PeakMomentIsStrengthTimesJOverR)
{
  // Counter-rotation about y bends the bond without relative translation at its centre.
  const CliRun run = runBond({ "particles.0.angular_velocity_radps=[0, -0.01, 0]",
                               "particles.1.angular_velocity_radps=[0, 0.01, 0]", "particles.1.velocity_mps=[0, 0, 0]",
                               "duration_s=0.35" },
                             "bond_bending");
  const Curve c = drivenCurve(run, "x_m", "ty_nm");
  EXPECT_NEAR(peakMagnitude(c.f), kStrength * kBendingJ / kRadiusB, 0.005 * kStrength * kBendingJ / kRadiusB);
  EXPECT_NEAR(kStrength * kBendingJ / kRadiusB, 420.9, 0.1);
  EXPECT_EQ(c.f.back(), 0.0);
}

TEST(BondTwist, PeakTwistIsBetaStrengthTimesJnnOverR)
{
  for (double beta : { 1.0, 0.5 })
  {
    const double expected = beta * kStrength * kPolarJ / kRadiusB;
    const CliRun run = runBond({ "bond.shear_factor=" + std::to_string(beta), "particles.1.velocity_mps=[0, 0, 0]",
                                 "particles.1.angular_velocity_radps=[0.02, 0, 0]", "duration_s=0.35" },
                               "bond_twist");
    const Curve c = drivenCurve(run, "x_m", "tx_nm");
    EXPECT_NEAR(peakMagnitude(c.f), expected, 0.005 * expected) << beta;
    EXPECT_EQ(c.f.back(), 0.0);
  }
}

TEST(BondCycle, UnloadingAndReloadingFollowTheSecantThroughTheOrigin)
{
  // Open to 1.010 mm (half-way down the softening branch), close to 0.51 mm, reopen to 1.015 mm.
  const CliRun run = runBond({ "particles.1.velocity_schedule=[{until_s: 0.101, velocity_mps: [0.01, 0, 0]}, "
                               "{until_s: 0.151, velocity_mps: [-0.01, 0, 0]}, "
                               "{until_s: 0.2015, velocity_mps: [0.01, 0, 0]}]",
                               "duration_s=0.2015" },
                             "bond_cycle");
  const Curve c = drivenCurve(run, "x_m", "fx_n");
  const double onset = 1e-3, damage = 1.0 - 0.5 * kStrength / (kStiffness * 1.01e-3);
  bool unloaded = false;
  for (std::size_t k = 0; k < c.t.size(); ++k)
  {
    const double opening = c.x[k] - 0.35;
    if (c.t[k] > 0.1015 && c.t[k] < 0.2005 && opening < 1.0095e-3)
    {
      // Unloading and reloading: on the damaged secant F = (1 - D) S A delta, through the origin.
      EXPECT_NEAR(c.f[k], -(1.0 - damage) * kStiffness * kArea * opening, 2e-3 * kStrength * kArea) << c.t[k];
      unloaded = unloaded || opening < 0.6e-3;
    }
    if (c.t[k] > 0.2012)  // back on the envelope, further down
    {
      EXPECT_NEAR(c.f[k], -kStrength * kArea * (1.0 - (opening - onset) / 2e-5), 0.01 * kStrength * kArea);
    }
  }
  EXPECT_TRUE(unloaded);
  const CsvTable b = run.csv("bonds.csv");
  double previous = 0.0;
  for (std::size_t r = 0; r < b.rows.size(); ++r)
  {
    const double d = b.at(r, "damage");
    EXPECT_GE(d, previous) << "damage decreased at t = " << b.at(r, "time_s");
    previous = d;
  }
  EXPECT_NEAR(previous, 1.0 - 0.25 * kStrength / (kStiffness * 1.015e-3), 0.01);
}

TEST(BondShearFactorZero, NoShearLoadAndNoNaN)
{
  const CliRun tension = runBond({ "bond.shear_factor=0" }, "bond_beta0_tension");
  EXPECT_NEAR(peakMagnitude(drivenCurve(tension, "x_m", "fx_n").f), kStrength * kArea, 0.5);
  const CliRun shear = runBond({ "bond.shear_factor=0", "particles.1.velocity_mps=[0, 0.01, 0]" }, "bond_beta0_shear");
  EXPECT_LT(peakMagnitude(drivenCurve(shear, "y_m", "fy_n").f), 1e-3 * kStrength * kArea);  // only the tiny opening
  for (const CliRun* run : { &tension, &shear })
  {
    EXPECT_EQ(readText(run->out_dir + "/bonds.csv").find("nan"), std::string::npos);
    EXPECT_EQ(readText(run->out_dir + "/particles.csv").find("nan"), std::string::npos);
  }
}

TEST(BondGeometry, ParticleToWallBondIsTwiceAsStrong)
{
  const CliRun run = runBond({ "walls=[{type: plane, point_m: [0, 0, 0], normal: [1, 0, 0], bonded: true}]",
                               "particles=[{id: 1, radius_m: 0.35, position_m: [0.35, 0, 0], "
                               "velocity_mps: [0.01, 0, 0], kinematic: true}]",
                               "duration_s=0.25" },
                             "bond_geometry");
  const Curve c = drivenCurve(run, "x_m", "fx_n");
  std::size_t at = 0;
  EXPECT_NEAR(peakMagnitude(c.f, &at), 2.0 * kStrength * kArea, 1.0);
  EXPECT_NEAR((c.x[at] - 0.35) * 1e3, 2.0, 0.005);
  EXPECT_EQ(c.f.back(), 0.0);
  const CsvTable b = run.csv("bonds.csv");
  EXPECT_EQ(b.at(0, "id_b"), -1.0);
  const CsvTable w = run.csv("walls.csv");
  double wall_peak = 0.0;
  for (std::size_t r = 0; r < w.rows.size(); ++r)
    wall_peak = std::max(wall_peak, w.at(r, "fx_n"));
  EXPECT_NEAR(wall_peak, 2.0 * kStrength * kArea, 1.0);  // the wall feels the pull
}

TEST(BondChain, HoldsBelowItsStrengthAndBreaksAboveIt)
{
  const CliRun holds = runCli("scene", testData("bonded_chain.yaml"), {}, "chain_holds");
  ASSERT_EQ(holds.exit_code, 0) << holds.stderr_text;
  EXPECT_EQ(holds.summary()["bond_count"], 3);
  EXPECT_EQ(holds.summary()["bonds_broken"], 0);
  const CsvTable p = holds.csv("particles.csv").where("id", 2);
  EXPECT_NEAR(p.last()[p.column("z_m")], -1.75, 1e-3);  // it hangs, stretched by much less than 1 mm

  const CliRun breaks = runCli("scene", testData("bonded_chain.yaml"), { "bond.strength_pa=2e4" }, "chain_breaks");
  ASSERT_EQ(breaks.exit_code, 0) << breaks.stderr_text;
  EXPECT_GE(breaks.summary()["bonds_broken"].get<int>(), 2);
  const CsvTable q = breaks.csv("particles.csv").where("id", 2);
  EXPECT_LT(q.last()[q.column("z_m")], -1.75 - 1.0);  // falls freely: 4.9 m in 1 s
}

TEST(BondStability, AShortRunThatCreatesEnergyIsUnstable)
{
  // The raft at 0.01 s, nine times its bonds' bound, for 50 steps (shorter than the guard's
  // interval of 64): the ledger's balance went from 185 to 3505 J (bond damage soaking up what
  // the integration created) while the run reported ok.
  const CliRun run = runCli("scene", example("bonded_raft.yaml"),
                            { "duration_s=0.5", "time_step_s=0.01", "accept_unstable_time_step=true" }, "raft_short");
  EXPECT_EQ(run.exit_code, 3) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("energy grew"), std::string::npos) << run.stderr_text;
  EXPECT_EQ(run.summary()["status"], "unstable");
  // The same run at the default step is fine.
  const CliRun stable = runCli("scene", example("bonded_raft.yaml"), { "duration_s=0.5" }, "raft_short_stable");
  EXPECT_EQ(stable.exit_code, 0) << stable.stderr_text;
}

TEST(BondStability, StableAtHalfTheBoundDivergingAboveIt)
{
  const double bound = 1.737e-4;  // docs/model.md section 2: "unstable above about 1.8e-4 s"
  const CliRun probe = runCli("scene", testData("bonded_free_pair.yaml"), { "duration_s=1e-3" }, "bond_bound");
  ASSERT_EQ(probe.exit_code, 0) << probe.stderr_text;
  const double reported = probe.summary()["bond_stable_time_step_s"];
  EXPECT_NEAR(reported, bound, 0.002e-4);
  EXPECT_LE(probe.summary()["time_step_s"].get<double>(), 0.5 * reported * (1 + 1e-12));  // default respects it

  const CliRun stable = runCli("scene", testData("bonded_free_pair.yaml"),
                               { "time_step_s=" + std::to_string(0.5 * reported) }, "bond_stable");
  ASSERT_EQ(stable.exit_code, 0) << stable.stderr_text;
  const CsvTable e = stable.csv("energy.csv");
  const double e0 = e.at(0, "balance_j");
  EXPECT_GT(e0, 0.0);
  for (std::size_t r = 0; r < e.rows.size(); ++r)
    EXPECT_NEAR(e.at(r, "balance_j"), e0, 0.02 * e0);

  const std::string above = "time_step_s=" + std::to_string(1.2 * reported);
  const CliRun refused = runCli("scene", testData("bonded_free_pair.yaml"), { above }, "bond_refused");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.stderr_text.find("time_step_s"), std::string::npos) << refused.stderr_text;
  EXPECT_NE(refused.stderr_text.find("stability bound"), std::string::npos) << refused.stderr_text;

  const CliRun diverges = runCli("scene", testData("bonded_free_pair.yaml"),
                                 { above, "accept_unstable_time_step=true", "duration_s=2" }, "bond_diverges");
  EXPECT_EQ(diverges.exit_code, 3) << diverges.stderr_text;
  EXPECT_NE(diverges.stderr_text.find("warning: time_step_s"), std::string::npos);
  EXPECT_NE(diverges.stderr_text.find("unstable run"), std::string::npos) << diverges.stderr_text;
}

TEST(BondValidation, BadBondParametersAreRejected)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "bond.normal_stiffness_npm3=-1e8", "> 0" },       { "bond.normal_stiffness_npm3=0", "> 0" },
    { "bond.shear_factor=6", "[0, 5]" },                { "bond.shear_factor=-1", "[0, 5]" },
    { "bond.strength_pa=-1", "> 0" },                   { "bond.strength_pa=.nan", "NaN" },
    { "bond.disk_scale=0", "[0.001, 1]" },              { "bond.disk_scale=1.5", "[0.001, 1]" },
    { "bond.dissipation_distance_m=0", ">= 1e-09" },    { "bond.geometry_strength_factor=-2", "> 0" },
    { "bond.dissipation_distance_m=5e-324", ">= 1e-09" },
    { "bond.gap_m=-0.01", ">= 0" },                     { "bond.create=sometimes", "touching | none" },
    { "bond.strenght_pa=1e5", "did you mean 'strength_pa'" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    const CliRun run = runCli("scene", testData("bonded_pair.yaml"), { cases[k].first }, "bond_bad_" + std::to_string(k));
    const std::string key = cases[k].first.substr(0, cases[k].first.find('='));
    EXPECT_EQ(run.exit_code, 2) << cases[k].first;
    EXPECT_NE(run.stderr_text.find(key), std::string::npos) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(cases[k].second), std::string::npos) << run.stderr_text;
  }
}

TEST(BondDeterminism, SameBondedSceneTwiceIsIdentical)
{
  const CliRun a = runCli("scene", testData("bonded_chain.yaml"), { "bond.strength_pa=3e4" }, "bond_det_a");
  const CliRun b = runCli("scene", testData("bonded_chain.yaml"), { "bond.strength_pa=3e4" }, "bond_det_b");
  EXPECT_EQ(readText(a.out_dir + "/bonds.csv"), readText(b.out_dir + "/bonds.csv"));
  EXPECT_EQ(readText(a.out_dir + "/particles.csv"), readText(b.out_dir + "/particles.csv"));
}
}  // namespace
}  // namespace ice_ridge_dem::test

// Physical scenarios run through the real `ridge_dem scene` on YAML files (docs/model.md section 5).
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/world.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
constexpr double kIceDensity = 920.0, kWaterDensity = 1028.0, kG = 9.81;

double sphereMass(double r)
{
  return kIceDensity * 4.0 / 3.0 * kPi * r * r * r;
}

/// A number as YAML text that reads back as the same double.
std::string exactText(double x)
{
  std::ostringstream text;
  text << std::setprecision(17) << x;
  return text.str();
}

/// Separation speed over approach speed of a head-on pair that starts `gap_m` apart.
double headOnRestitution(double radius_m, double approach_speed_mps, std::vector<std::string> overrides,
                         const std::string& name, double gap_m = 0.001)
{
  const double half = 0.5 * approach_speed_mps;
  const double x0 = radius_m + 0.5 * gap_m;
  overrides.push_back("particles.0.radius_m=" + exactText(radius_m));
  overrides.push_back("particles.1.radius_m=" + exactText(radius_m));
  overrides.push_back("particles.0.position_m=[" + exactText(-x0) + ",0,0]");
  overrides.push_back("particles.1.position_m=[" + exactText(x0) + ",0,0]");
  overrides.push_back("particles.0.velocity_mps=[" + exactText(half) + ",0,0]");
  overrides.push_back("particles.1.velocity_mps=[" + exactText(-half) + ",0,0]");
  // Long enough to close the gap and finish the contact at any tested speed.
  overrides.push_back("duration_s=" + exactText(gap_m / approach_speed_mps + 0.05));
  const CliRun run = runCli("scene", testData("pair_collision.yaml"), overrides, name);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable p = run.csv("particles.csv");
  const double t_end = p.last()[p.column("time_s")];
  const CsvTable a = p.where("id", 0).where("time_s", t_end), b = p.where("id", 1).where("time_s", t_end);
  EXPECT_EQ(a.rows.size(), 1u);
  return (b.at(0, "vx_mps") - a.at(0, "vx_mps")) / approach_speed_mps;
}

TEST(Restitution, HeadOnPairReturnsTheInputRestitutionAtEverySpeed)
{
  // A fine step isolates the law from the integrator: the unclamped law returns e exactly.
  for (double v0 : { 0.03, 0.3, 1.0 })
    EXPECT_NEAR(headOnRestitution(0.35, v0, { "time_step_s=1e-5" }, "cor_speed"), 0.8, 5e-4) << "v0 = " << v0;
}

TEST(Restitution, DefaultTimeStepKeepsRestitutionWithinHalfAPercent)
{
  for (double v0 : { 0.03, 0.3, 1.0 })
    EXPECT_NEAR(headOnRestitution(0.35, v0, {}, "cor_default_dt"), 0.8, 4e-3) << "v0 = " << v0;
}

TEST(Restitution, PunchStepBoundsOneCollisionAndKeepsTheMeanOverContactOnsets)
{
  // At a coarse step a collision's restitution depends on where in a step its contact begins (the
  // damper, ~ delta^(1/4) v, is not smooth at first touch); in a keel contacts begin at every
  // point of a step, so the average over onsets is what its dissipation sees. Sixteen head-on
  // collisions of the smallest paper block at 1 m/s (the fastest speed above), collision k starting
  // 1 mm + k/16 of one step's approach apart, at the punch's default step (docs/model.md section 5:
  // e = 0.8 at any speed). docs/time_step_study.md tabulates the same over the study's steps.
  const double radius = 0.2275, speed = 1.0;
  const int onsets = 16;
  ParticleSpec block;
  block.radius_m = radius;
  const double dt = recommendedTimeStepS({ block }, Material{}, PunchSpec{}.time_step_fraction);
  double sum = 0.0;
  for (int k = 0; k < onsets; ++k)
  {
    const double cor = headOnRestitution(radius, speed, { "time_step_s=" + exactText(dt) },
                                         "cor_onset_" + std::to_string(k), 1e-3 + k * speed * dt / onsets);
    // What bounds the step: one collision's scatter grows with it (docs/time_step_study.md:
    // -0.2 to +0.1 % at 0.1 T_R, -2.0 to +1.4 % at 0.6, -2.4 to +1.4 % at 0.7, -3.0 to +2.9 % at 0.8).
    EXPECT_NEAR(cor, 0.8, 0.025 * 0.8) << "collision " << k;
    sum += cor;
  }
  // What checks the law (a clamped normal force gives about 0.808): the mean over onsets, within
  // the half percent of one collision at the scenes' step.
  EXPECT_NEAR(sum / onsets, 0.8, 4e-3);
}

TEST(Restitution, EveryInputRestitutionIsReproduced)
{
  for (double e : { 0.1, 0.5, 0.8, 0.9 })
    EXPECT_NEAR(headOnRestitution(0.35, 0.3, { "time_step_s=1e-5", "material.restitution=" + std::to_string(e) },
                                  "cor_values"),
                e, 1e-3)
        << "e = " << e;
}

TEST(Restitution, ClampedNormalForceGivesSlightlyMoreRebound)
{
  // docs/model.md section 1: clamping F_N >= 0 makes e = 0.8 come out at about 0.808.
  const double cor = headOnRestitution(0.35, 0.3, { "time_step_s=1e-5", "solver.clamp_normal_force=true" }, "cor_clamp");
  EXPECT_GT(cor, 0.804);
  EXPECT_LT(cor, 0.812);
}

TEST(Restitution, ElasticPairIsAccurateAtTheDefaultStep)
{
  // Smallest block, e = 1, velocity Verlet at 0.2 T_R: |1 - COR| < 1e-3 up to 3 m/s.
  for (double v0 : { 0.1, 1.0, 3.0 })
    EXPECT_NEAR(headOnRestitution(0.2275, v0, { "material.restitution=1.0" }, "cor_elastic"), 1.0, 1e-3)
        << "v0 = " << v0;
}

TEST(Buoyancy, FloatingSphereSettlesAtItsAnalyticDraft)
{
  // Draft h/R = x solves x^2 (3 - x) / 4 = rho_i / rho_w (x = 1.5978).
  double lo = 1.0, hi = 2.0;
  for (int k = 0; k < 60; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (mid * mid * (3.0 - mid) / 4.0 < kIceDensity / kWaterDensity ? lo : hi) = mid;
  }
  const double r = 0.35, z_eq = r - lo * r;
  EXPECT_NEAR(lo, 1.5978, 1e-4);
  const CliRun run = runCli("scene", testData("floating.yaml"), {}, "floating");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable p = run.csv("particles.csv");
  double sum = 0.0, first_amplitude = 0.0, late_amplitude = 0.0;
  int n = 0;
  for (std::size_t row = 0; row < p.rows.size(); ++row)
  {
    const double t = p.at(row, "time_s"), dz = std::abs(p.at(row, "z_m") - z_eq);
    if (t < 2.0)
      first_amplitude = std::max(first_amplitude, dz);
    if (t > 50.0)
    {
      sum += p.at(row, "z_m");
      ++n;
      late_amplitude = std::max(late_amplitude, dz);
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sum / n, z_eq, 1e-3 * r);            // it oscillates about the analytic draft
  EXPECT_LT(late_amplitude, 0.2 * first_amplitude);  // and the drag damps the heave
}

TEST(Walls, SphereRestsOnARigidPlaneAtTheHertzOverlap)
{
  const double r = 0.35, weight = sphereMass(r) * kG;
  const double e_eff = 2.7e9 / (1.0 - 0.35 * 0.35);  // rigid wall
  const double overlap = std::pow(weight / (4.0 / 3.0 * e_eff * std::sqrt(r)), 2.0 / 3.0);
  const CliRun run = runCli("scene", testData("resting_on_wall.yaml"), {}, "resting");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable p = run.csv("particles.csv");
  EXPECT_NEAR(p.last()[p.column("z_m")], r - overlap, 0.01 * overlap);
  EXPECT_NEAR(p.last()[p.column("fz_n")], weight, 1e-3 * weight);
  const CsvTable w = run.csv("walls.csv");
  EXPECT_NEAR(w.last()[w.column("fz_n")], -weight, 1e-3 * weight);  // the reaction the wall reports
}

TEST(RollingFriction, SpinAboutTheNormalDecaysLinearlyAndStopsAtZero)
{
  const double r = 0.35, m = sphereMass(r), inertia = 0.4 * m * r * r;
  const double e_eff = 2.7e9 / (2.0 * (1.0 - 0.35 * 0.35));  // ice wall
  const double overlap = std::pow(m * kG / (4.0 / 3.0 * e_eff * std::sqrt(r)), 2.0 / 3.0);
  const double decel = 0.001 * m * kG * (r - 0.5 * overlap) / inertia;  // mu_r F_n r / I
  const CliRun run = runCli("scene", testData("spinning_on_wall.yaml"), {}, "spinning");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable p = run.csv("particles.csv");
  const double w0 = 0.05, t_stop = w0 / decel;
  ASSERT_LT(t_stop, 0.9);
  for (std::size_t row = 0; row < p.rows.size(); ++row)
  {
    const double t = p.at(row, "time_s"), w = p.at(row, "wz_radps");
    EXPECT_GE(w, 0.0) << "spin reversed at t = " << t;  // the anti-chatter guard
    if (t > 0.05 && t < t_stop - 0.05)
    {
      EXPECT_NEAR(w, w0 - decel * t, 0.005 * w0) << "t = " << t;
    }
    if (t > t_stop + 0.01)
    {
      EXPECT_EQ(w, 0.0) << "t = " << t;
    }
  }
}

TEST(Energy, ConservativeBoxKeepsItsEnergy)
{
  const CliRun run = runCli("scene", testData("energy_box.yaml"), {}, "energy_elastic");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable e = run.csv("energy.csv");
  const double e0 = e.at(0, "balance_j");
  double max_contacts_energy = 0.0;
  for (std::size_t row = 0; row < e.rows.size(); ++row)
  {
    EXPECT_NEAR(e.at(row, "balance_j"), e0, 2e-4 * e0) << "t = " << e.at(row, "time_s");
    max_contacts_energy = std::max(max_contacts_energy, e.at(row, "kinetic_j"));
  }
  EXPECT_GT(max_contacts_energy, 0.0);
}

TEST(Energy, DampingDissipationBalancesTheLedger)
{
  // The damper power is integrated with the half-step velocity, so the ledger converges with dt.
  const CliRun run = runCli("scene", testData("energy_box.yaml"), { "material.restitution=0.5", "time_step_s=1e-5" },
                            "energy_damped");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable e = run.csv("energy.csv");
  const double e0 = e.at(0, "balance_j");
  const auto& last = e.last();
  EXPECT_GT(last[e.column("damping_dissipated_j")], 0.3 * e0);  // a real test: much was dissipated
  EXPECT_NEAR(last[e.column("balance_j")], e0, 3e-3 * e0);
}

TEST(Energy, RollingFrictionDissipatesWhatTheSpinLoses)
{
  const CliRun run = runCli("scene", testData("energy_box.yaml"), { "material.rolling_friction=0.05" }, "energy_roll");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable e = run.csv("energy.csv");
  const double e0 = e.at(0, "balance_j");
  EXPECT_GT(e.last()[e.column("rolling_dissipated_j")], 1.0);
  EXPECT_NEAR(e.last()[e.column("balance_j")], e0, 5e-4 * e0);
}

TEST(Kinematic, FollowsItsScheduleAndPushesTheFreeSphere)
{
  const CliRun run = runCli("scene", testData("kinematic_push.yaml"), {}, "kinematic");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable p = run.csv("particles.csv");
  const CsvTable pusher = p.where("id", 7), free_sphere = p.where("id", 0);
  const double dt = run.summary()["time_step_s"];
  bool pushed = false;
  for (std::size_t row = 0; row < pusher.rows.size(); ++row)
  {
    const double t = pusher.at(row, "time_s");
    const double expected = -0.7 + 0.5 * std::min(t, 0.3);
    EXPECT_NEAR(pusher.at(row, "x_m"), expected, 0.5 * dt) << "t = " << t;
    EXPECT_EQ(pusher.at(row, "vz_mps"), 0.0);
    pushed = pushed || pusher.at(row, "fx_n") < -1.0;  // the free sphere pushes back on it
  }
  EXPECT_TRUE(pushed);
  EXPECT_GT(free_sphere.last()[p.column("x_m")], 0.04);
}

TEST(Walls, MovingPlaneLiftsTheSphereAndReportsItsWeight)
{
  const CliRun run = runCli("scene", testData("moving_wall.yaml"), {}, "moving_wall");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable w = run.csv("walls.csv");
  const double t_end = w.last()[w.column("time_s")];
  EXPECT_NEAR(w.last()[w.column("dz_m")], 0.2 * t_end, 1e-9);
  const double weight = sphereMass(0.35) * kG;
  EXPECT_NEAR(w.last()[w.column("fz_n")], -weight, 0.01 * weight);
  const CsvTable p = run.csv("particles.csv");
  EXPECT_NEAR(p.last()[p.column("z_m")], 0.35 + 0.2 * t_end, 2e-4);
  // The wall's work is in the ledger: lifting, kinetic energy, and the damped first impacts.
  const CsvTable e = run.csv("energy.csv");
  const double work = e.last()[e.column("boundary_work_j")];
  EXPECT_GT(work, weight * 0.2 * t_end);
  EXPECT_NEAR(e.last()[e.column("balance_j")], e.at(0, "balance_j"), 0.01 * work);
}

TEST(Determinism, SameSceneTwiceGivesIdenticalOutput)
{
  const std::vector<std::string> overrides{ "material.restitution=0.5", "material.friction=0.5",
                                            "material.rolling_friction=0.01" };
  const CliRun a = runCli("scene", testData("energy_box.yaml"), overrides, "determinism_a");
  const CliRun b = runCli("scene", testData("energy_box.yaml"), overrides, "determinism_b");
  ASSERT_EQ(a.exit_code, 0);
  ASSERT_EQ(b.exit_code, 0);
  const std::string pa = readText(a.out_dir + "/particles.csv");
  EXPECT_GT(pa.size(), 10000u);
  EXPECT_EQ(pa, readText(b.out_dir + "/particles.csv"));
  EXPECT_EQ(readText(a.out_dir + "/energy.csv"), readText(b.out_dir + "/energy.csv"));
}

TEST(Examples, EveryExampleSceneRuns)
{
  for (const char* name :
       { "head_on_collision.yaml", "floating_block.yaml", "kinematic_push.yaml", "buoyant_rise.yaml", "bonded_raft.yaml" })
  {
    const CliRun run = runCli("scene", example(name), { "duration_s=0.05" }, std::string("example_") + name);
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.stderr_text;
    EXPECT_GT(run.summary()["steps"].get<int>(), 10) << name;
    EXPECT_EQ(run.summary()["status"], "ok") << name;
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

namespace ice_ridge_dem::test
{
namespace
{
TEST(Stability, AnUnstableSceneStopsWithAClearMessage)
{
  const CliRun run = runCli("scene", testData("pair_collision.yaml"),
                            { "time_step_s=5e-3", "output_interval_s=5e-3", "particles.0.velocity_mps=[2, 0, 0]",
                              "particles.1.velocity_mps=[-2, 0, 0]" },
                            "unstable");
  EXPECT_EQ(run.exit_code, 3) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("unstable run"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("time step"), std::string::npos) << run.stderr_text;
  EXPECT_EQ(run.summary()["status"], "unstable");
  // Nothing non-finite reaches the outputs.
  EXPECT_EQ(readText(run.out_dir + "/particles.csv").find("nan"), std::string::npos);
}
}  // namespace
}  // namespace ice_ridge_dem::test

namespace ice_ridge_dem::test
{
namespace
{
TEST(Examples, BondedRaftBreaksAtTheImpact)
{
  const CliRun run = runCli("scene", example("bonded_raft.yaml"), { "duration_s=0.6" }, "example_raft");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(run.summary()["bond_count"], 6);
  EXPECT_EQ(run.summary()["bonds_broken"], 2);  // the two bonds of the struck block
  const CsvTable b = run.csv("bonds.csv");
  for (std::size_t r = 0; r < b.rows.size(); ++r)
    if (b.text[r][b.column("state")] == "broken")
    {
      EXPECT_TRUE(b.at(r, "id_a") == 3 || b.at(r, "id_b") == 3) << b.at(r, "id_a") << "-" << b.at(r, "id_b");
    }
}
}  // namespace
}  // namespace ice_ridge_dem::test

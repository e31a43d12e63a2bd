// The punch-through scenario end to end: the quick config through the real `ridge_dem punch`, its
// outputs, determinism and config checks (the failure-mode rule and the geometry in process:
// test/unit/test_punch.cpp).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/sphere.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
std::string quickConfig()
{
  return std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml";
}

TEST(PunchQuick, RunsEndToEndWithSaneOutputs)
{
  const CliRun run = runCli("punch", quickConfig(), {}, "punch_quick");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json s = run.summary();
  EXPECT_GT(s["peak_force_n"].get<double>(), 0.0);
  const std::string mode = s["failure_mode"];
  EXPECT_TRUE(mode == "continuous" || mode == "critical" || mode == "minimal") << mode;
  EXPECT_GT(s["porosity"].get<double>(), 0.25);
  EXPECT_LT(s["porosity"].get<double>(), 0.7);
  EXPECT_NEAR(s["keel_thickness_m"].get<double>(), 1.5, 0.1 * 1.5);
  EXPECT_GT(s["bond_count_initial"].get<int>(), s["particle_count"].get<int>());
  for (const char* key : { "displacement_at_peak_m", "bonds_broken", "time_step_s", "steps", "wall_s",
                           "real_time_factor", "seed", "config", "particle_count" })
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["config"]["run"]["indenter_velocity_mps"], 0.03);
  EXPECT_TRUE(s["config"]["run"]["seed"].is_number_integer());  // 1, not 1.0
  EXPECT_TRUE(s["config"]["run"]["threads"].is_number_integer());
  // Reals stay reals, also where their value is a whole number (920, 1e8).
  EXPECT_TRUE(s["config"]["material"]["density_kgpm3"].is_number_float());
  EXPECT_EQ(s["config"]["material"]["density_kgpm3"], 920.0);
  EXPECT_TRUE(s["config"]["bond"]["normal_stiffness_npm3"].is_number_float());
  const CsvTable f = run.csv("force.csv");
  EXPECT_EQ(f.header, (std::vector<std::string>{ "time_s", "displacement_m", "force_n", "bonds_intact",
                                                 "bonds_softening", "bonds_broken" }));
  EXPECT_NEAR(f.last()[f.column("displacement_m")], 0.3, 1e-3);
  double previous = -1.0;
  for (std::size_t r = 0; r < f.rows.size(); ++r)
  {
    EXPECT_GT(f.at(r, "displacement_m"), previous);  // the indenter moves steadily down
    previous = f.at(r, "displacement_m");
    EXPECT_LE(f.at(r, "force_n"), s["peak_force_n"].get<double>() + 1e-6);  // the peak is from every step
  }
  EXPECT_TRUE(std::filesystem::exists(run.out_dir + "/force.png"));
  EXPECT_TRUE(std::filesystem::exists(run.out_dir + "/keel.csv"));
}

TEST(PunchQuick, SameSeedSameHistoryAndASavedKeelReproducesIt)
{
  const CliRun a = runCli("punch", quickConfig(), {}, "punch_det_a");
  const CliRun b = runCli("punch", quickConfig(), {}, "punch_det_b");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  const std::string history = readText(a.out_dir + "/force.csv");
  EXPECT_GT(history.size(), 1000u);
  EXPECT_EQ(history, readText(b.out_dir + "/force.csv"));
  const CliRun reused = runCli("punch", quickConfig(), { "packing.file=" + a.out_dir + "/keel.csv" }, "punch_reuse");
  ASSERT_EQ(reused.exit_code, 0) << reused.stderr_text;
  EXPECT_EQ(history, readText(reused.out_dir + "/force.csv"));
  const CliRun other_seed = runCli("punch", quickConfig(), { "run.seed=2" }, "punch_seed2");
  ASSERT_EQ(other_seed.exit_code, 0) << other_seed.stderr_text;
  EXPECT_NE(history, readText(other_seed.out_dir + "/force.csv"));
}

TEST(PunchQuick, CohesionlessRunIsContinuousAndBuoyancyBounded)
{
  const CliRun run = runCli("punch", quickConfig(), { "bond.create=none" }, "punch_cohesionless");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json s = run.summary();
  EXPECT_EQ(s["bond_count_initial"], 0);
  EXPECT_EQ(s["failure_mode"], "continuous");
  // Without bonds the indenter can at most meet the net buoyancy of the whole keel.
  const CsvTable keel = readCsv(run.out_dir + "/keel.csv");
  double volume = 0.0;
  for (std::size_t r = 0; r < keel.rows.size(); ++r)
    volume += 4.0 / 3.0 * kPi * std::pow(keel.at(r, "radius_m"), 3);
  const double net_buoyancy = (1028.0 - 920.0) * 9.81 * volume;
  EXPECT_GT(s["peak_force_n"].get<double>(), 0.0);
  EXPECT_LT(s["peak_force_n"].get<double>(), net_buoyancy);
}

TEST(PunchConfig, BadKeysAndValuesAreRejected)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "bond.strength_pa=1e10", "[1000, 1e+09]" },
    { "bond.normal_stiffness_npm3=10", "[1000, 1e+09]" },
    { "bond.disk_scale=0.05", "[0.1, 1]" },
    { "bond.shear_factor=7", "[0, 5]" },
    { "bond.strenth_pa=1e5", "did you mean 'strength_pa'" },
    { "run.indenter_velocity_mps=-0.03", "[0.0001, 1]" },
    { "run.final_displacement_m=.nan", "NaN" },
    { "geometry.indenter.diameter_m=9", "(0, 7.055)" },
    { "geometry.keel.radius_max_m=0.1", "[0.2275, 1]" },
    { "water.density_kgpm3=900", "must exceed the ice density" },
    { "run.seed.x=3", "holds a value" },
    { "packing.file=/nonexistent/keel.csv", "cannot read" },
    { "run.threads=0", "[1, 64]" },
    { "run.work_chunks=0", "[1, 256]" },
    { "run.resort_gap_factor=0.5", "0.5 is not 0 (never sort again) or in [1.1, 1000]" },
    { "run.resort_gap_factor=1001", "1001 is outside the allowed range [0, 1000]" },
    { "run.threads=100000", "[1, 64]" },
    { "packing.max_blocks=0", "[1, 100000000]" },
    { "packing.max_blocks=1e12", "expected an integer" },
    // Issue 13, items 1 and 15: a run that never ends (the node accepted 5e-324 m/s too); the
    // range is the one the node checks (indenterVelocityRange).
    { "run.indenter_velocity_mps=5e-324", "5e-324 is outside the allowed range [0.0001, 1]" },
    { "run.indenter_velocity_mps=9e-5", "[0.0001, 1]" },
    { "material.poisson_ratio=0.5", "[0, 0.5)" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    const CliRun run = runCli("punch", quickConfig(), { cases[k].first }, "punch_bad_" + std::to_string(k));
    const std::string key = cases[k].first.substr(0, cases[k].first.find('='));
    EXPECT_EQ(run.exit_code, 2) << cases[k].first << ": " << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(key), std::string::npos) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(cases[k].second), std::string::npos) << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/force.csv"));
  }
  // Within the ranges of the velocity and the step, the run's length still bounds the step count:
  // the slowest punch at the smallest step, 2e10 steps for the 0.3 m.
  const CliRun tiny_step =
      runCli("punch", quickConfig(), { "run.time_step_fraction=1e-4", "run.indenter_velocity_mps=1e-4" },
             "punch_bad_steps");
  EXPECT_EQ(tiny_step.exit_code, 2) << tiny_step.stderr_text;
  EXPECT_NE(tiny_step.stderr_text.find("more than the 1e+10 a run may take"), std::string::npos) << tiny_step.stderr_text;
}

// Issue 13, item 5: a keel of tiny blocks printed "packing 1 blocks" (int overflow) or started
// packing 1,137,686 blocks without a word; a keel above packing.max_blocks is refused, saying why.
TEST(PunchConfig, AKeelOfTooManyBlocksIsRefusedWithTheReason)
{
  const std::vector<std::vector<std::string>> cases = {
    { "geometry.keel.radius_min_m=1e-4", "geometry.keel.radius_max_m=2e-4" },  // 1e13 blocks: an int overflowed
    { "geometry.keel.radius_min_m=0.01", "geometry.keel.radius_max_m=0.02" },  // 2.9 million blocks
    { "packing.max_blocks=100" },                                              // the quick keel has more
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    const CliRun run = runCli("punch", quickConfig(), cases[k], "punch_keel_size_" + std::to_string(k));
    EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
    for (const char* text : { "geometry.keel: a keel of", "more than packing.max_blocks", "raise packing.max_blocks" })
      EXPECT_NE(run.stderr_text.find(text), std::string::npos) << text << " not in " << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/keel.csv"));
  }
  // The bound is the default's: the same keel with packing.max_blocks raised passes it (and is
  // stopped here by another bound, so that nothing is packed).
  const CliRun raised = runCli("punch", quickConfig(),
                               { "geometry.keel.radius_min_m=0.01", "geometry.keel.radius_max_m=0.02",
                                 "packing.max_blocks=5000000", "run.threads=65" },
                               "punch_keel_size_raised");
  EXPECT_EQ(raised.exit_code, 2);
  EXPECT_NE(raised.stderr_text.find("run.threads"), std::string::npos) << raised.stderr_text;
}

TEST(PunchConfig, EveryShippedConfigLoads)
{
  for (const auto& entry : std::filesystem::directory_iterator(RIDGE_CONFIG_DIR))
  {
    if (entry.path().extension() != ".yaml" || entry.path().filename().string().rfind("punch", 0) != 0)
      continue;
    const CliRun run =
        runCli("punch", entry.path().string(), { "geometry.domain_radius_m=2", "geometry.keel.thickness_m=0.8",
                                                 "geometry.indenter.diameter_m=0.8", "run.final_displacement_m=0.01" },
               "config_" + entry.path().stem().string());
    EXPECT_EQ(run.exit_code, 0) << entry.path() << ": " << run.stderr_text;
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

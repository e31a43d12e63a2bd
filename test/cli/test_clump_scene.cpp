// Scenes with rigid clumps (issue 27) through the real ridge_dem: the outputs (clumps.csv, the
// members' rows in particles.csv, summary.json's counts) and the refusals, exit 2 with one line
// naming the key.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
TEST(ClumpScene, ASlabSettlesOnTheFloorAndIsReported)
{
  const CliRun run = runCli("scene", testData("clump_slab.yaml"), {}, "clump_slab");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json s = run.summary();
  EXPECT_EQ(s["clump_count"].get<int>(), 1);
  EXPECT_EQ(s["sphere_count"].get<int>(), 7);    // the free sphere and the slab's six members
  EXPECT_EQ(s["particle_count"].get<int>(), 2);  // two blocks: the sphere and the slab
  const CsvTable clumps = run.csv("clumps.csv");
  EXPECT_EQ(clumps.header, (std::vector<std::string>{ "time_s", "id", "x_m", "y_m", "z_m", "vx_mps", "vy_mps",
                                                      "vz_mps", "qw", "qx", "qy", "qz", "wx_radps", "wy_radps",
                                                      "wz_radps" }));
  ASSERT_GE(clumps.rows.size(), 10u);
  EXPECT_EQ(clumps.at(0, "id"), 7.0);
  EXPECT_NEAR(clumps.last()[clumps.column("z_m")], 0.3, 1e-3) << "resting on its members";
  EXPECT_NEAR(clumps.last()[clumps.column("qw")], 1.0, 1e-9) << "flat";
  // The members are particles: their rows keep the user's ids and ride on the slab.
  const CsvTable particles = run.csv("particles.csv");
  const double t_end = particles.last()[0];
  const CsvTable last = particles.where("time_s", t_end);
  ASSERT_EQ(last.rows.size(), 7u);
  EXPECT_EQ(last.at(0, "id"), 100.0);
  EXPECT_EQ(last.at(1, "id"), 1.0);
  EXPECT_NEAR(last.at(1, "x_m"), -0.4, 1e-6);
  EXPECT_NEAR(last.at(6, "y_m"), 0.2, 1e-6);
  // The floor carries the slab and the sphere.
  const CsvTable walls = run.csv("walls.csv");
  const double weight = 9.81 * 917.0 * (0.3 * 0.3 * 0.3 * 4.18879020478639);  // the sphere's
  EXPECT_GT(-walls.last()[walls.column("fz_n")], 5.0 * weight);
}

TEST(ClumpScene, BadClumpsAreRefusedNamingTheKey)
{
  struct Bad
  {
    std::vector<std::string> overrides;
    std::string key, what;
  };
  const std::vector<Bad> cases = {
    // Bonds are allowed with clumps, and their stability bound counts the clump as one body.
    { { "bond={strength_pa: 1e5, gap_m: 0.1}", "walls.0.bonded=true", "time_step_s=0.01" }, "time_step_s",
      "stability bound of the bonds" },
    { { "clumps.0.members.5.offset_m=[3.0, 0.2, 0]" }, "clumps.0.members", "connected body" },
    { { "clumps.0.members.5.id=1" }, "clumps.0.members.5.id", "already used" },
    { { "clumps.0.members.5.id=100" }, "id", "already used" },
    { { "clumps.0.members.0.offset_m=[101, 0, 0]" }, "clumps.0.members.0.offset_m", "range" },
    { { "clumps.0.members.0.radius_m=0" }, "clumps.0.members.0.radius_m", "range" },
    { { "clumps.0.orientation_wxyz=[1, 1, 0, 0]" }, "clumps.0.orientation_wxyz", "norm" },
    { { "clumps.0.orientation_wxyz=[1, 0, 0]" }, "clumps.0.orientation_wxyz", "four finite numbers" },
    { { "clumps.0.members=[]" }, "clumps.0.members", "at least one member" },
    { { "clumps.0.mass_kg=3" }, "clumps.0.mass_kg", "unknown key" },
    { { "clumps.0.members.0.mass_kg=3" }, "clumps.0.members.0.mass_kg", "unknown key" },
    { { "clumps.0.position_m=[0, 0, 0.1]" }, "offset_m", "overlaps wall" },
    { { "particles.0.position_m=[0.9, 0, 0.35]" }, "clumps.0.members.2", "overlaps particles.0" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE("case " + std::to_string(k) + ": " + cases[k].overrides.back());
    const CliRun run = runCli("scene", testData("clump_slab.yaml"), cases[k].overrides, "clump_bad_" + std::to_string(k));
    EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(cases[k].key), std::string::npos) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(cases[k].what), std::string::npos) << run.stderr_text;
  }
}
}  // namespace ice_ridge_dem::test

// Freeze bonds with rigid clumps (issue 27, item 2) through the real `ridge_dem scene`: bonds
// between members of different clumps, members and spheres, members and bonded walls follow the
// sphere's law, strength and disk-scale rules (docs/clumps.md, docs/model.md section 2).
#include <algorithm>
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
constexpr double kStrength = 1e5;
const double kArea = kPi * 0.175 * 0.175;  // BDS 0.5 of R = 0.35

std::size_t countState(const CsvTable& bonds, double time_s, const std::string& state)
{
  std::size_t n = 0;
  for (std::size_t r = 0; r < bonds.rows.size(); ++r)
    if (bonds.rows[r][0] == time_s && bonds.text[r][bonds.column("state")] == state)
      ++n;
  return n;
}

/// The largest |(x2 - x1) - R(q1) (0.6, 0, 0)| over the run: how far clump 2's centre strays
/// from where a rigid raft with clump 1 would carry it, m.
double raftStray(const CliRun& run)
{
  const CsvTable c = run.csv("clumps.csv");
  const CsvTable a = c.where("id", 1), b = c.where("id", 2);
  double stray = 0.0;
  for (std::size_t r = 0; r < std::min(a.rows.size(), b.rows.size()); ++r)
  {
    const double w = a.at(r, "qw"), x = a.at(r, "qx"), y = a.at(r, "qy"), z = a.at(r, "qz");
    const double ex = 0.6 * (1.0 - 2.0 * (y * y + z * z)), ey = 0.6 * 2.0 * (x * y + w * z),
                 ez = 0.6 * 2.0 * (x * z - w * y);
    const double dx = b.at(r, "x_m") - a.at(r, "x_m") - ex, dy = b.at(r, "y_m") - a.at(r, "y_m") - ey,
                 dz = b.at(r, "z_m") - a.at(r, "z_m") - ez;
    stray = std::max(stray, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return stray;
}
}  // namespace

TEST(ClumpBonds, AClumpBetweenABondedWallAndAPulledSphereBreaksItsPairBondAtSigmaCrTimesAB)
{
  const CliRun run = runCli("scene", testData("clump_bonded_pull.yaml"), {}, "clump_bonded_pull");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const CsvTable puller = run.csv("particles.csv").where("id", 1);
  const CsvTable clump = run.csv("clumps.csv");
  const CsvTable wall = run.csv("walls.csv");
  ASSERT_EQ(puller.rows.size(), clump.rows.size());
  std::size_t at = 0;
  for (std::size_t r = 0; r < puller.rows.size(); ++r)
    if (std::abs(puller.at(r, "fx_n")) > std::abs(puller.at(at, "fx_n")))
      at = r;
  const double peak = std::abs(puller.at(at, "fx_n"));
  const double opening = puller.at(at, "x_m") - clump.at(at, "x_m") - 0.7;
  std::printf("clump pulled off a sphere: peak %.2f N (sigma_cr A_B %.2f N) at %.4f mm of opening, t = %.4f s\n", peak,
              kStrength * kArea, opening * 1e3, puller.at(at, "time_s"));
  // Sampling: 1 um of opening per output; the elastic branch rises 9.6 N per um.
  EXPECT_NEAR(peak, kStrength * kArea, 0.002 * kStrength * kArea);  // 9621.1 N
  EXPECT_NEAR(opening * 1e3, 1.000, 0.002);
  double worst_v = 0.0, worst_balance = 0.0;
  for (std::size_t r = 0; r < at; ++r)
  {
    // Elastic: the clump keeps half the pull's speed, and the two bonds in series pull on it
    // equally and oppositely (the wall's reaction is the puller's load), F = S_Bn A_B delta.
    worst_v = std::max(worst_v, std::abs(clump.at(r, "vx_mps") - 0.005));
    // walls.csv has the load on the wall, +x; the puller's is the pull back, -x
    worst_balance = std::max(worst_balance, std::abs(wall.at(r, "fx_n") + puller.at(r, "fx_n")));
  }
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_balance, 1e-6 * peak);
  EXPECT_EQ(puller.last()[puller.column("fx_n")], 0.0) << "the pair bond broke";
  // The wall bond, at half its strength, holds and pulls the freed clump back: its load reaches
  // the clump through its member.
  double vx_min = 0.0;
  for (std::size_t r = at; r < clump.rows.size(); ++r)
    vx_min = std::min(vx_min, clump.at(r, "vx_mps"));
  EXPECT_LT(vx_min, -0.1);
  const nlohmann::json s = run.summary();
  EXPECT_EQ(s["bonds_broken"], 1);
  const CsvTable b = run.csv("bonds.csv");
  const double t_end = b.last()[0];
  EXPECT_EQ(countState(b, t_end, "broken"), 1u);
  EXPECT_EQ(countState(b, t_end, "intact"), 1u);
}

TEST(ClumpBonds, ABondedRaftOfClumpsFloatsAsOneAndAStrikingSphereBreaksIt)
{
  const CliRun raft = runCli("scene", testData("clump_bonded_raft.yaml"), {}, "clump_bonded_raft");
  ASSERT_EQ(raft.exit_code, 0) << raft.stderr_text;
  const CsvTable b = raft.csv("bonds.csv");
  const double t_end = b.last()[0];
  EXPECT_EQ(countState(b, b.rows.at(0)[0], "intact"), 2u) << "the two pairs of touching members, none inside a clump";
  EXPECT_EQ(countState(b, t_end, "intact"), 2u);
  EXPECT_EQ(raft.summary()["bonds_broken"], 0);
  double max_damage = 0.0, z_min = 1e9, z_max = -1e9;
  for (std::size_t r = 0; r < b.rows.size(); ++r)
    max_damage = std::max(max_damage, b.at(r, "damage"));
  const CsvTable c = raft.csv("clumps.csv");
  for (std::size_t r = 0; r < c.rows.size(); ++r)
  {
    z_min = std::min(z_min, c.at(r, "z_m"));
    z_max = std::max(z_max, c.at(r, "z_m"));
  }
  const double stray = raftStray(raft);
  // Without bonds the thrown clump parts from the other: the bonds are what holds the raft.
  const CliRun loose = runCli("scene", testData("clump_bonded_raft.yaml"), { "bond.create=none" }, "clump_loose_raft");
  ASSERT_EQ(loose.exit_code, 0) << loose.stderr_text;
  const double loose_stray = raftStray(loose);
  std::printf("bonded raft: centres %.3g m from rigid (unbonded %.3g m), damage up to %.3g, z in [%.3f, %.3f] m\n",
              stray, loose_stray, max_damage, z_min, z_max);
  EXPECT_LT(stray, 1e-3);
  EXPECT_GT(loose_stray, 10.0 * stray);
  EXPECT_EQ(max_damage, 0.0);
  EXPECT_GT(z_min, -0.3) << "floats: the members' tops stay out of the water";
  EXPECT_LT(z_max, 0.0);

  // The hammer, driven down at 2 m/s onto the first clump's member, tears the raft apart.
  const CliRun struck =
      runCli("scene", testData("clump_bonded_raft.yaml"), { "particles.0.velocity_mps=[0, 0, -2]" }, "clump_struck_raft");
  ASSERT_EQ(struck.exit_code, 0) << struck.stderr_text;
  const CsvTable sb = struck.csv("bonds.csv");
  const std::size_t broken = countState(sb, sb.last()[0], "broken");
  std::printf("struck raft: %zu of 2 bonds broken, summary %d\n", broken, struck.summary()["bonds_broken"].get<int>());
  EXPECT_GE(broken, 1u);
  EXPECT_EQ(struck.summary()["bonds_broken"].get<std::size_t>(), broken);
}
}  // namespace ice_ridge_dem::test

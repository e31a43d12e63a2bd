// ParaView output (--vtk): every file read back by VTK's own reader (python3-vtk9,
// test/support/read_vtk.py) and checked against the run's CSV outputs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

using namespace ice_ridge_dem::test;
namespace fs = std::filesystem;

namespace
{
/// What read_vtk.py found in DIR/vtk (fails the test when VTK could not read a file).
nlohmann::json readBack(const std::string& dir)
{
  const std::string out = dir + "/read_vtk.json";
  const std::string cmd = "/usr/bin/python3 " + shellQuoted(std::string(RIDGE_TEST_DATA) + "/../support/read_vtk.py") +
                          " " + shellQuoted(dir + "/vtk") + " >" + shellQuoted(out) + " 2>" +
                          shellQuoted(dir + "/read_vtk.stderr");
  EXPECT_EQ(std::system(cmd.c_str()), 0) << readText(dir + "/read_vtk.stderr");
  return nlohmann::json::parse(readText(out));
}

int stateCode(const std::string& name)
{
  static const std::map<std::string, int> codes{ { "intact", 0 }, { "softening", 1 }, { "broken", 2 } };
  return codes.at(name);
}

/// The rows of a bonds.csv table at time `t` (every row when t < 0): ids and state codes.
struct BondColumns
{
  std::vector<int> id_a, id_b, state;
};
BondColumns bondColumns(const CsvTable& bonds, double t)
{
  BondColumns c;
  for (std::size_t r = 0; r < bonds.rows.size(); ++r)
  {
    if (t >= 0.0 && std::abs(bonds.at(r, "time_s") - t) > 1e-9 * std::max(1.0, t))
      continue;
    c.id_a.push_back(static_cast<int>(bonds.at(r, "id_a")));
    c.id_b.push_back(static_cast<int>(bonds.at(r, "id_b")));
    c.state.push_back(stateCode(bonds.text.at(r).at(bonds.column("state"))));
  }
  return c;
}

void expectBondsMatch(const nlohmann::json& file, const BondColumns& csv)
{
  ASSERT_EQ(file["lines"].get<std::size_t>(), csv.state.size()) << file["file"];
  EXPECT_EQ(file["points"].get<std::size_t>(), 2 * csv.state.size());
  EXPECT_EQ(file["state"].get<std::vector<int>>(), csv.state) << file["file"];
  EXPECT_EQ(file["id_a"].get<std::vector<int>>(), csv.id_a) << file["file"];
  EXPECT_EQ(file["id_b"].get<std::vector<int>>(), csv.id_b) << file["file"];
  for (const char* name : { "damage", "normal_force_n", "shear_force_n", "normal_moment_nm", "shear_moment_nm" })
    EXPECT_TRUE(file[name]["finite"].get<bool>()) << name;
}
}  // namespace

TEST(VtkOutput, APunchSeriesReadsBackWithVtkOneSetPerSampleMatchingTheCsvs)
{
  const std::string out = freshDirectory("vtk_punch");
  const CliRun run =
      runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--vtk", "--snapshots", "--set",
                    "run.final_displacement_m=0.2" },
                  "vtk_punch");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json series = readBack(out);
  const CsvTable force = readCsv(out + "/force.csv");
  const CsvTable properties = readCsv(out + "/particle_properties.csv");
  const std::size_t blocks = run.summary()["particle_count"].get<std::size_t>();
  std::vector<int> ids;
  for (std::size_t r = 0; r < properties.rows.size(); ++r)
    ids.push_back(static_cast<int>(properties.at(r, "id")));
  ASSERT_EQ(series["files"].size(), 3 * force.rows.size()) << "a blocks, bonds and geometry file per force.csv row";
  for (std::size_t k = 0; k < force.rows.size(); ++k)
  {
    const nlohmann::json &b = series["files"][3 * k], &g = series["files"][3 * k + 2];
    EXPECT_NEAR(b["time_s"].get<double>(), force.at(k, "time_s"), 1e-9) << k;
    EXPECT_EQ(b["points"].get<std::size_t>(), blocks);
    EXPECT_EQ(b["verts"].get<std::size_t>(), blocks);
    EXPECT_EQ(b["id"].get<std::vector<int>>(), ids) << "the user's order, as particle_properties.csv";
    for (const char* name : { "radius_m", "velocity_mps", "angular_velocity_radps" })
      EXPECT_TRUE(b[name]["finite"].get<bool>()) << name;
    // The domain wall, the layer and the indenter, each drawn.
    const auto walls = g["wall"].get<std::vector<int>>();
    EXPECT_EQ(std::set<int>(walls.begin(), walls.end()), (std::set<int>{ 0, 1, 2 }));
  }
  // The last sample is the end of the run: its bonds are snapshot_end_bonds.csv's rows.
  const nlohmann::json& last = series["files"][series["files"].size() - 2];
  expectBondsMatch(last, bondColumns(readCsv(out + "/snapshot_end_bonds.csv"), -1.0));
  EXPECT_NE(std::count(last["state"].begin(), last["state"].end(), 2), 0) << "the tiny punch breaks bonds";
  EXPECT_FALSE(fs::exists(out + "/.vtk.partial"));
}

TEST(VtkOutput, ASceneSeriesHasBondsCsvsBondsAtEverySampleAndAWallBondAsALineToTheWall)
{
  // The chain's ceiling bond breaks at 2e4 Pa (bonded_chain.yaml): intact, then broken.
  const std::string out = freshDirectory("vtk_scene");
  const CliRun run = runRidgeDem({ "scene", testData("bonded_chain.yaml"), "--out", out, "--vtk", "--set",
                                   "bond.strength_pa=2e4", "--set", "duration_s=0.3" },
                                 "vtk_scene");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json series = readBack(out);
  const CsvTable bonds = readCsv(out + "/bonds.csv");
  std::set<double> times;
  for (std::size_t r = 0; r < bonds.rows.size(); ++r)
    times.insert(bonds.at(r, "time_s"));
  ASSERT_EQ(series["files"].size(), 3 * times.size());
  std::size_t k = 0;
  std::set<int> states_seen;
  for (const double t : times)
  {
    const nlohmann::json& file = series["files"][3 * k + 1];
    EXPECT_NEAR(file["time_s"].get<double>(), t, 1e-9);
    expectBondsMatch(file, bondColumns(bonds, t));
    for (const int s : file["state"].get<std::vector<int>>())
      states_seen.insert(s);
    EXPECT_EQ(series["files"][3 * k]["points"].get<std::size_t>(), 3u);
    EXPECT_EQ(series["files"][3 * k + 2]["polys"].get<std::size_t>(), 1u) << "the ceiling, a plane patch";
    ++k;
  }
  EXPECT_TRUE(states_seen.count(0) && states_seen.count(2)) << "the run shows an intact and a broken bond";
  // The ceiling bond is a line from the top sphere's centre (z = -0.35 m) up to the ceiling, z = 0.
  const auto bounds = series["files"][1]["bounds"].get<std::vector<double>>();
  EXPECT_NEAR(bounds[5], 0.0, 1e-6);
  EXPECT_NEAR(bounds[4], -1.75, 1e-3) << "down to the lowest sphere's centre";
}

TEST(VtkOutput, ARunWithoutVtkRemovesAnOlderRunsSeries)
{
  const std::string out = freshDirectory("vtk_replaced");
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--vtk" }, "vtk_replaced_1").exit_code, 0);
  ASSERT_TRUE(fs::exists(out + "/vtk/run.pvd"));
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "vtk_replaced_2").exit_code, 0);
  EXPECT_FALSE(fs::exists(out + "/vtk")) << "DIR holds one run's outputs";
}

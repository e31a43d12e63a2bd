// The keel against a structure (issue 15) end to end: `ridge_dem structure` on the quick config, its
// outputs and the ISO 19906 load it states, a saved keel, and its config checks (the scenario in
// process: test/unit/test_structure.cpp).
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/keel_load.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
std::string quickConfig()
{
  return std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
}

/// The quick config made shorter for the tests (0.15 m of travel).
const std::vector<std::string> kShort = { "structure.travel_m=0.15", "structure.steady_from_m=0.05" };

TEST(StructureQuick, RunsEndToEndWithItsOutputs)
{
  const CliRun run = runCli("structure", quickConfig(), kShort, "structure_quick");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json s = run.summary();
  for (const char* key : { "peak_horizontal_force_n", "mean_horizontal_force_n", "iso19906_keel_load_n",
                           "displacement_at_peak_m", "bonds_broken", "bond_count_initial", "particle_count",
                           "porosity", "keel_thickness_m", "time_step_s", "steps", "wall_s", "seed", "config" })
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_GT(s["peak_horizontal_force_n"].get<double>(), 0.0);
  EXPECT_GE(s["peak_horizontal_force_n"].get<double>(), s["mean_horizontal_force_n"].get<double>());
  EXPECT_GT(s["bond_count_initial"].get<int>(), s["particle_count"].get<int>());
  // The ISO load is the formula of the inputs the summary states.
  const nlohmann::json& iso = s["iso19906"];
  EXPECT_EQ(iso["cohesion_pa"], 8342.0);
  EXPECT_NEAR(iso["friction_angle_deg"].get<double>(), std::atan(0.5) * 180.0 / kPi, 1e-9);
  KeelLoadInputs in;
  in.keel_thickness_m = s["keel_thickness_m"];
  in.width_m = 1.2;
  in.cohesion_pa = 8342.0;
  in.friction_angle_deg = iso["friction_angle_deg"];
  in.porosity = s["porosity"];
  EXPECT_NEAR(s["iso19906_keel_load_n"].get<double>(), dolgopolovKeelLoad(in).load_n, 1e-6);
  EXPECT_EQ(iso["keel_load_n"], s["iso19906_keel_load_n"]);
  EXPECT_EQ(s["config"]["structure"]["diameter_m"], 1.2);

  const CsvTable f = run.csv("force.csv");
  EXPECT_EQ(f.header, (std::vector<std::string>{ "time_s", "displacement_m", "horizontal_force_n", "lateral_force_n",
                                                 "vertical_force_n", "bonds_intact", "bonds_softening",
                                                 "bonds_broken" }));
  EXPECT_NEAR(f.last()[f.column("displacement_m")], 0.15, 1e-3);
  for (std::size_t r = 0; r < f.rows.size(); ++r)
    EXPECT_LE(f.at(r, "horizontal_force_n"), s["peak_horizontal_force_n"].get<double>() + 1e-6);
  for (const char* file : { "force.png", "bonds_plan.png", "bonds_side.png", "keel.csv", "snapshot_peak_bonds.csv",
                            "particle_properties.csv" })
    EXPECT_TRUE(std::filesystem::exists(run.out_dir + "/" + file)) << file;
}

TEST(StructureQuick, ASavedKeelReproducesTheRun)
{
  const CliRun a = runCli("structure", quickConfig(), kShort, "structure_det_a");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  std::vector<std::string> reuse = kShort;
  reuse.push_back("packing.file=" + a.out_dir + "/keel.csv");
  const CliRun b = runCli("structure", quickConfig(), reuse, "structure_det_b");
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  EXPECT_EQ(readText(a.out_dir + "/force.csv"), readText(b.out_dir + "/force.csv"));
}

TEST(StructureQuick, RunsOnSlabBlocksAndItsSavedSlabsReproduceTheRun)
{
  // Issue 27: the structure's keel of slab blocks; the slabs it cuts away are counted as blocks,
  // and it meets the keel across their gap (the peak came at 0.096 m; 0.05 m of travel met none).
  const std::vector<std::string> shorter = { "structure.travel_m=0.15", "structure.steady_from_m=0.05" };
  const CliRun a = runCli("structure", testData("structure_slabs_tiny.yaml"), shorter, "structure_slabs_a");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  const nlohmann::json s = a.summary();
  EXPECT_EQ(s["particle_count"], s["clump_count"]);
  EXPECT_EQ(s["sphere_count"].get<int>(), 6 * s["clump_count"].get<int>());
  EXPECT_GT(s["blocks_removed_for_structure"].get<int>(), 0);
  EXPECT_GT(s["peak_horizontal_force_n"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(a.out_dir + "/slabs.csv"));
  EXPECT_FALSE(std::filesystem::exists(a.out_dir + "/keel.csv"));
  std::vector<std::string> reuse = shorter;
  reuse.push_back("packing.file=" + a.out_dir + "/slabs.csv");
  const CliRun b = runCli("structure", testData("structure_slabs_tiny.yaml"), reuse, "structure_slabs_b");
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  EXPECT_EQ(readText(a.out_dir + "/force.csv"), readText(b.out_dir + "/force.csv"));
}

/// Runs the quick config with `overrides`, expecting exit 2 and one line naming `key` with `text`.
void expectRejected(const std::string& config, const std::vector<std::string>& overrides, const std::string& key,
                    const std::string& text, const std::string& name)
{
  const CliRun run = runCli("structure", config, overrides, name);
  EXPECT_EQ(run.exit_code, 2) << name << ": " << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(key), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find(text), std::string::npos) << text << " not in " << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(run.out_dir + "/force.csv"));
}

TEST(StructureConfig, BadKeysAndValuesAreOneLineNamingTheKeyAndItsRange)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "structure.diametr_m=3", "did you mean 'diameter_m'" },
    { "structure.velocity_mps=.nan", "NaN" },
    { "structure.velocity_mps=2", "[0.0001, 1]" },
    { "structure.velocity_mps=5e-5", "[0.0001, 1]" },  // as the indenter: a run that in practice never ends
    { "structure.diameter_m=6", "(0, 4.11]" },                // the domain is 6 m wide
    { "structure.travel_m=10", "(0, 5.455]" },                // the front stays a block short of the far wall
    { "structure.start_x_m=-5", "[-4.4, 3.455)" },
    { "structure.steady_from_m=0.7", "[0, 0.6]" },
    { "geometry.domain.length_m=0.5", "[1, 200]" },
    { "geometry.domain.width_m=.inf", "[1, 200]" },
    { "iso19906.cohesion_pa=-1", "[0, 1e+07]" },
    { "iso19906.friction_angle_deg=90", "[0, 90)" },
    { "bond.bond_to_indenter=true", "unknown key" },
    { "run.threads=65", "[1, 64]" },
    { "run.time_step_fraction=1e-300", "1e-300 is outside the allowed range [0.0001, 1]" },  // it named the velocity
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
    expectRejected(quickConfig(), { cases[k].first }, cases[k].first.substr(0, cases[k].first.find('=')),
                   cases[k].second, "structure_bad_" + std::to_string(k));
}

TEST(StructureConfig, AMissingKeyIsNamed)
{
  std::ifstream in(quickConfig());
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("velocity_mps:") == std::string::npos)
      text += line + "\n";
  expectRejected(writeTempFile("structure_missing.yaml", text), {}, "structure.velocity_mps",
                 "missing required key: a number in the allowed range [0.0001, 1]", "structure_missing");
}

TEST(StructureConfig, EveryShippedConfigLoads)
{
  for (const auto& entry : std::filesystem::directory_iterator(RIDGE_CONFIG_DIR))
  {
    if (entry.path().extension() != ".yaml" || entry.path().filename().string().rfind("structure", 0) != 0)
      continue;
    const CliRun run = runCli("structure", entry.path().string(),
                              { "geometry.domain.length_m=5", "geometry.domain.width_m=4",
                                "geometry.keel.thickness_m=0.8", "structure.diameter_m=0.8",
                                "structure.start_x_m=-1", "structure.travel_m=0.01", "structure.steady_from_m=0" },
                              "config_" + entry.path().stem().string());
    EXPECT_EQ(run.exit_code, 0) << entry.path() << ": " << run.stderr_text;
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

// scripts/study_figures on real runs: Figures 4 and 3 from a tiny sweep, Figure 2 from a tiny
// punch with --snapshots (bond states at the peak and the end).
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

std::string figuresScript()
{
  return std::string(RIDGE_TEST_DATA) + "/../../scripts/study_figures";
}

int runFigure(const std::string& figure, const std::string& input, const std::string& png)
{
  const std::string cmd = "/usr/bin/python3 " + figuresScript() + " " + figure + " " + input + " --out " + png +
                          " >" + png + ".log 2>&1";
  return std::system(cmd.c_str());
}

void expectPng(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG") << path << ": " << readText(path + ".log");
  EXPECT_GT(fs::file_size(path), 10000u) << path;
}

TEST(StudyFigures, Figures4And3FromASweepAndFigure2FromSnapshots)
{
  const std::string dir = freshDirectory("figures");
  const std::string sweep = dir + "/sweep";
  ASSERT_EQ(runBinary({ "sweep", testData("sweep_slurm.yaml"), "--out", sweep }, dir + "/sweep.log"), 0)
      << readText(dir + "/sweep.log");
  ASSERT_EQ(runFigure("figure4", sweep, dir + "/figure4.png"), 0) << readText(dir + "/figure4.png.log");
  expectPng(dir + "/figure4.png");
  ASSERT_EQ(runFigure("figure3", sweep, dir + "/figure3.png"), 0) << readText(dir + "/figure3.png.log");
  expectPng(dir + "/figure3.png");

  const std::string run = dir + "/punch";
  ASSERT_EQ(runBinary({ "punch", testData("punch_tiny.yaml"), "--out", run, "--snapshots", "--set",
                        "packing.file=" + sweep + "/keels/seed_1.csv", "--set", "run.final_displacement_m=0.3",
                        "--set", "bond.strength_pa=3e4" },  // weak bonds: some break within 0.3 m
                      dir + "/punch.log"),
            0)
      << readText(dir + "/punch.log");
  for (const char* moment : { "peak", "end" })
  {
    const CsvTable bonds = readCsv(run + "/snapshot_" + moment + "_bonds.csv");
    EXPECT_EQ(bonds.header.at(3), "state");
    EXPECT_GT(bonds.rows.size(), 10u);
    EXPECT_EQ(readCsv(run + "/snapshot_" + moment + "_particles.csv").rows.size(),
              readCsv(run + "/keel.csv").rows.size());
  }
  // The peak snapshot is the sample of the highest force: before the end, with fewer breaks.
  const CsvTable peak = readCsv(run + "/snapshot_peak_bonds.csv"), end = readCsv(run + "/snapshot_end_bonds.csv");
  std::size_t broken_peak = 0, broken_end = 0;
  for (const auto& row : peak.text)
    broken_peak += row.at(3) == "broken";
  for (const auto& row : end.text)
    broken_end += row.at(3) == "broken";
  EXPECT_LT(peak.at(0, "time_s"), end.at(0, "time_s"));
  EXPECT_LE(broken_peak, broken_end);
  EXPECT_GT(broken_end, 0u);
  ASSERT_EQ(runFigure("figure2", run, dir + "/figure2.png"), 0) << readText(dir + "/figure2.png.log");
  expectPng(dir + "/figure2.png");

  // Without finished runs there is nothing to draw: an error, not an empty figure.
  EXPECT_NE(runFigure("figure4", dir + "/punch_is_not_a_sweep", dir + "/none.png"), 0);
  EXPECT_FALSE(fs::exists(dir + "/none.png"));
  // A sweep of the structure has no punch peaks: said in one line (it was a KeyError's traceback).
  fs::create_directories(dir + "/structure_sweep");
  std::ofstream(dir + "/structure_sweep/runs.csv")
      << "run.time_step_fraction,seed,peak_horizontal_force_n,displacement_at_peak_m,mean_horizontal_force_n,"
         "peak_to_iso19906,mean_to_iso19906,bonds_broken,wall_s,status\n0.4,1,9e4,0.03,2e3,1.6,0.04,137,3.9,ok\n";
  for (const char* figure : { "figure4", "figure3" })
  {
    EXPECT_NE(runFigure(figure, dir + "/structure_sweep", dir + "/structure.png"), 0) << figure;
    const std::string log = readText(dir + "/structure.png.log");
    EXPECT_NE(log.find("is a sweep of the structure scenario; Figures 3 and 4 are the punch's"), std::string::npos) << log;
    EXPECT_EQ(log.find("Traceback"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir + "/structure.png"));
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

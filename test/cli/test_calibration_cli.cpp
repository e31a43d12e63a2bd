// Calibration to a target peak end to end: `ridge_dem calibrate` on the tiny punch, its answer, its
// refusals and its resumption, and its bad arguments (the secant/bisection step in process:
// test/unit/test_calibration.cpp).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

TEST(CalibrateCommand, FindsTheStrengthOfATargetPeakOnTheTinyPunch)
{
  const std::string out = freshDirectory("calibrate_tiny") + "/out";
  const double target = 12e3, tolerance = 0.02;
  ASSERT_EQ(runBinary({ "calibrate", testData("punch_tiny.yaml"), "--target-peak-n", "12e3", "--seeds", "1,3",
                        "--tolerance", "0.02", "--out", out, "--set", "run.final_displacement_m=0.1" },
                      out + ".stderr"),
            0)
      << readText(out + ".stderr");
  const nlohmann::json c = nlohmann::json::parse(std::ifstream(out + "/calibration.json"));
  EXPECT_EQ(c["parameter"], "bond.strength_pa");
  EXPECT_TRUE(c["converged"].get<bool>());
  EXPECT_EQ(c["target_peak_n"].get<double>(), target);
  EXPECT_EQ(c["seeds"], (std::vector<int>{ 1, 3 }));
  EXPECT_NEAR(c["peak_mean_n"].get<double>(), target, tolerance * target);
  const double value = c["value"].get<double>();
  EXPECT_GT(value, 1.3e5);  // the tiny keel's default 1.3e5 gives about 7 kN: stronger bonds needed
  // runs: each step's value for both seeds; the answer's mean, min and max are its two runs.
  const nlohmann::json& runs = c["runs"];
  ASSERT_GE(runs.size(), 4u);
  ASSERT_EQ(runs.size(), 2 * c["steps"].size());
  const nlohmann::json& a = runs[runs.size() - 2];
  const nlohmann::json& b = runs[runs.size() - 1];
  EXPECT_EQ(a["value"].get<double>(), value);
  EXPECT_EQ(b["value"].get<double>(), value);
  const double pa = a["peak_force_n"].get<double>(), pb = b["peak_force_n"].get<double>();
  EXPECT_DOUBLE_EQ(c["peak_mean_n"].get<double>(), 0.5 * (pa + pb));
  EXPECT_EQ(c["peak_min_n"].get<double>(), std::min(pa, pb));
  EXPECT_EQ(c["peak_max_n"].get<double>(), std::max(pa, pb));
  // Every step packed nothing anew: one keel per seed for the whole calibration.
  EXPECT_TRUE(fs::exists(out + "/keels/seed_1.csv"));
  EXPECT_TRUE(fs::exists(out + "/keels/seed_3.csv"));
  // The answer's runs are real punch runs with that strength.
  const nlohmann::json s = nlohmann::json::parse(
      std::ifstream(out + "/steps/" + (c["steps"].size() < 11 ? "0" : "") + std::to_string(c["steps"].size() - 1) +
                    "/runs/0000/summary.json"));
  EXPECT_EQ(s["config"]["bond"]["strength_pa"].get<double>(), value);
  EXPECT_EQ(s["peak_force_n"].get<double>(), pa);
  // A second calibration into the same --out is refused before it runs anything, and the first
  // one's answer is kept byte for byte (it was overwritten, after a failure for the wrong reason).
  const std::string answer = readText(out + "/calibration.json");
  const std::vector<std::string> other = { "calibrate", testData("punch_tiny.yaml"), "--target-peak-n", "13e3",
                                           "--seeds", "1", "--out", out };
  EXPECT_EQ(runBinary(other, out + ".again"), 2);
  EXPECT_NE(readText(out + ".again").find("holds a finished calibration (calibration.json)"), std::string::npos)
      << readText(out + ".again");
  EXPECT_EQ(readText(out + "/calibration.json"), answer);
  // Cut before its answer, the same command goes on from its finished steps (running none of
  // them again: the same answer); another calibration there is refused.
  fs::remove(out + "/calibration.json");
  const std::string first_run = readText(out + "/steps/00/runs/0000/summary.json");  // with its wall_s
  EXPECT_EQ(runBinary(other, out + ".other"), 2);
  EXPECT_NE(readText(out + ".other").find("holds another calibration (of bond.strength_pa to a peak of 12000"),
            std::string::npos)
      << readText(out + ".other");
  ASSERT_EQ(runBinary({ "calibrate", testData("punch_tiny.yaml"), "--target-peak-n", "12e3", "--seeds", "1,3",
                        "--tolerance", "0.02", "--out", out, "--set", "run.final_displacement_m=0.1" },
                      out + ".resumed"),
            0)
      << readText(out + ".resumed");
  EXPECT_EQ(readText(out + "/calibration.json"), answer);
  EXPECT_EQ(readText(out + "/steps/00/runs/0000/summary.json"), first_run) << "a finished step ran again";
}

TEST(CalibrateCommand, BadArgumentsExitTwoNamingTheKeyAndWriteNothing)
{
  const std::string dir = freshDirectory("calibrate_bad");
  const std::string config = testData("punch_tiny.yaml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "--target-peak-n", "1e5", "--parameter", "bond.strengh_pa" }, "did you mean 'strength_pa'" },
    { { "--target-peak-n", "1e5", "--parameter", "bond.create" }, "not a positive number" },
    { { "--target-peak-n", "-5" }, "--target-peak-n: '-5' is not a number in (0, 1e+10]" },
    { { "--target-peak-n", "1e5", "--tolerance", "0" }, "--tolerance: '0' is not a number in (0, 0.5]" },
    { { "--target-peak-n", "1e5", "--seeds", "1,x" }, "--seeds: 'x' is not an integer" },
    { { "--target-peak-n", "1e5", "--seeds", "1,1" }, "seed 1 is listed twice" },
    { { "--target-peak-n", "1e5", "--jobs", "100" }, "--jobs: '100' is not an integer in [1, 64]" },
    { { "--target-peak-n", "1e5", "--set", "bond.strength_pa=-1" }, "bond.strength_pa" },
    { {}, "expected CONFIG.yaml --target-peak-n F --out DIR" },
  };
  for (const auto& [extra, message] : cases)
  {
    std::vector<std::string> args = { "calibrate", config, "--out", dir + "/out" };
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(runBinary(args, dir + "/stderr.txt"), 2) << message;
    const std::string text = readText(dir + "/stderr.txt");
    EXPECT_EQ(text.find('\n'), text.size() - 1) << text;
    EXPECT_NE(text.find(message), std::string::npos) << text;
    EXPECT_FALSE(fs::exists(dir + "/out")) << message;
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

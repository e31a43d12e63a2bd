// The drive modes of a driven run end to end, through the real `ridge_dem`: the schedule runs
// against the force files of the build before drive modes, and a command file replayed (the drive
// modes in process: test/unit/test_drive.cpp).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem
{
// Schedule mode, the default, is the runs as they were before drive modes existed, to the byte:
// force.csv of the tiny punch and the quick structure run against the files the build before the
// driven run wrote (test/data/golden, commit 888d2f9).
TEST(DrivenRuns, TheScheduleRunsWriteTheForceFilesOfTheBuildBeforeDriveModes)
{
  const test::CliRun punch = test::runCli("punch", test::testData("punch_tiny.yaml"), {}, "golden_punch");
  ASSERT_EQ(punch.exit_code, 0) << punch.stderr_text;
  EXPECT_EQ(test::readText(punch.out_dir + "/force.csv"), test::readText(test::testData("golden/punch_tiny_force.csv")));
  const test::CliRun structure =
      test::runCli("structure", std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml", {}, "golden_structure");
  ASSERT_EQ(structure.exit_code, 0) << structure.stderr_text;
  EXPECT_EQ(test::readText(structure.out_dir + "/force.csv"),
            test::readText(test::testData("golden/structure_quick_force.csv")));
  EXPECT_GT(test::readText(structure.out_dir + "/force.csv").size(), 2000u);
}

TEST(DrivenRuns, TheCliReplaysACommandFileAndRefusesCommandModeWithoutOne)
{
  const std::string commands =
      test::writeTempFile("replay.csv", "time_s,velocity_mps\n0,0.02\n0.2,0.05\n0.4,-0.01\n0.5,0.0\n");
  const test::CliRun run = test::runCli(
      "punch", test::testData("punch_tiny.yaml"),
      { "drive.mode=command", "drive.command_file=" + commands, "drive.command_timeout_s=0.25" }, "replay_cli");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const test::CsvTable force = run.csv("force.csv");
  EXPECT_EQ(force.header.back(), "velocity_mps");
  const double last_t = force.at(force.rows.size() - 1, "time_s");
  EXPECT_NEAR(last_t, 0.75, 0.01);  // the last command, then the watchdog's 0.25 s: the replay ended
  // 0.2 s at 2 cm/s, 0.2 s at 5 cm/s, 0.1 s back at 1 cm/s: 0.013 m at the end.
  EXPECT_NEAR(force.at(force.rows.size() - 1, "displacement_m"), 0.013, 1e-4);
  const nlohmann::json summary = run.summary();
  EXPECT_EQ(summary["drive"]["mode"], "command");
  EXPECT_EQ(summary["drive"]["commands_taken"], 4);

  const test::CliRun missing = test::runCli("punch", test::testData("punch_tiny.yaml"), { "drive.mode=command" },
                                            "replay_missing");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.stderr_text.find("drive.command_file: missing"), std::string::npos) << missing.stderr_text;
}
}  // namespace ice_ridge_dem

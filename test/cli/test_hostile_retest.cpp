// Issue 29, the hostile retest's CLI findings, each through the real binary: a second writer of a
// run or sweep directory is refused naming the first (two punches into one --out lost files); a
// sweep's base config edited after the plan is refused, never mixed into one table; the sweep's
// overrides are YAML a path cannot break (`--out 'X/K.csv #x'` ran seed 1 on another keel); a
// corrupt sweep.json is a one-line error (it was a SIGSEGV, an empty row, a raw json.exception);
// a full disk is an error, never a 0-byte runs.csv with exit 0; and the tools read regular files
// of a bounded size only (/dev/zero grew to 6.5 GB, a FIFO hung `resume`).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dir_lock.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

/// A sweep file of one tiny run in a fresh directory beside a copy of its base.
std::string tinySweep(const std::string& name)
{
  const std::string dir = freshDirectory(name);
  fs::copy_file(testData("punch_tiny.yaml"), dir + "/base.yaml");
  std::ofstream(dir + "/sweep.yaml") << "base: base.yaml\nset: {run.final_displacement_m: [0.02]}\nseeds: [1]\n";
  return dir + "/sweep.yaml";
}

TEST(HostileRetest, ASecondWriterOfAnOutputDirectoryIsRefusedNamingTheFirst)
{
  const std::string out = freshDirectory("hostile_lock");
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "hostile_lock_first").exit_code, 0);
  std::ofstream(out + "/checkpoint.bin") << "as if a run were cut";
  const auto before = directoryContents(out);
  // This test holds the directory as a running ridge_dem would.
  const DirectoryLock held(out, "the test's own run");
  const std::string holder = "in use by another ridge_dem (pid " + std::to_string(::getpid()) + ": the test's own run)";
  const std::vector<std::vector<std::string>> writers = {
    { "punch", testData("punch_tiny.yaml"), "--out", out },
    { "resume", out },
    { "scene", testData("pair_collision.yaml"), "--out", out },
    { "structure", std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml", "--out", out },
    { "sweep", testData("sweep_tiny.yaml"), "--out", out },
    { "sweep", "--collect", out },
    { "calibrate", testData("punch_tiny.yaml"), "--target-peak-n", "1e4", "--out", out },
  };
  for (std::size_t k = 0; k < writers.size(); ++k)
  {
    SCOPED_TRACE(writers[k][0] + " " + writers[k][1]);
    expectOneLineRefusal(runRidgeDem(writers[k], "hostile_lock_" + std::to_string(k)), out + " is " + holder);
  }
  EXPECT_EQ(directoryContents(out), before);
}

TEST(HostileRetest, TwoPunchesStartedTogetherIntoOneDirectoryLeaveOneRunWhole)
{
  // The race itself: both started at once. Before, both exited 0 and the directory lost files.
  const std::string out = freshDirectory("hostile_race") + "/out";
  const std::string binary = shellQuoted(ridgeDemBinary()), config = shellQuoted(testData("punch_tiny.yaml"));
  const std::string log = freshDirectory("hostile_race_log");
  const std::string both = binary + " punch " + config + " --out " + shellQuoted(out) + " 2>" + log + "/a & a=$!; " +
                           binary + " punch " + config + " --out " + shellQuoted(out) + " --set run.seed=2 2>" + log +
                           "/b & b=$!; wait $a; echo $? > " + log + "/code_a; wait $b; echo $? > " + log + "/code_b";
  ASSERT_EQ(std::system(("bash -c " + shellQuoted(both)).c_str()), 0);
  const std::string a = readText(log + "/code_a"), b = readText(log + "/code_b");
  // One ran and the other was refused, or (when the first had finished before the second
  // started) both ran one after the other: never two writers at once.
  const std::string messages = readText(log + "/a") + readText(log + "/b");
  if (a == "2\n" || b == "2\n")
  {
    EXPECT_EQ(a + b == "2\n0\n" || a + b == "0\n2\n", true) << a << b;
    EXPECT_NE(messages.find("is in use by another ridge_dem ("), std::string::npos) << messages;
  }
  else
  {
    EXPECT_EQ(a + b, "0\n0\n");
  }
  for (const char* name : { "force.csv", "keel.csv", "summary.json", "force.png" })
    EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(HostileRetest, ASweepWhoseBaseWasEditedIsRefusedNotMixed)
{
  const std::string file = tinySweep("hostile_edit");
  const std::string out = fs::path(file).parent_path().string() + "/out";
  const CliRun first = runRidgeDem({ "sweep", file, "--out", out }, "hostile_edit_1");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  const std::string table = readText(out + "/runs.csv");
  std::ofstream(fs::path(file).parent_path() / "base.yaml", std::ios::app) << "# edited after the sweep\n";
  // A rerun said "1 of 1 done" with the old results; a task of the plan ran on the new base.
  expectOneLineRefusal(runRidgeDem({ "sweep", file, "--out", out }, "hostile_edit_2"),
                       "base.yaml changed since this sweep began");
  fs::remove_all(out + "/runs/0000");
  const CliRun task = runRidgeDem({ "sweep", "--run-one", out, "0" }, "hostile_edit_3");
  expectOneLineRefusal(task, "base.yaml changed since this sweep was planned");
  EXPECT_FALSE(fs::exists(out + "/runs/0000/summary.json"));
  EXPECT_EQ(readText(out + "/runs.csv"), table);
}

TEST(HostileRetest, PathsWithYamlSyntaxReachTheRunsWhole)
{
  // `--out 'X/K.csv #x'` with a keel at X/K.csv: the override packing.file=X/K.csv #x/keels/...
  // was read as X/K.csv and a comment, and seed 1 ran on that other keel.
  const std::string dir = freshDirectory("hostile_yaml");
  const CliRun other =
      runCli("punch", testData("punch_tiny.yaml"), { "run.seed=2", "run.final_displacement_m=0.01" }, "hostile_yaml_k");
  ASSERT_EQ(other.exit_code, 0) << other.stderr_text;
  fs::copy_file(other.out_dir + "/keel.csv", dir + "/K.csv");
  const std::string file = tinySweep("hostile_yaml_sweep");
  for (const std::string& out : { dir + "/K.csv #x", dir + "/a: b", dir + "/line\nbreak", dir + "/- [x]" })
  {
    SCOPED_TRACE(out);
    const CliRun run = runRidgeDem({ "sweep", file, "--out", out }, "hostile_yaml_run");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_EQ(readCsv(out + "/runs.csv").text.at(0).back(), "ok");
    EXPECT_EQ(readText(out + "/runs/0000/keel.csv"), readText(out + "/keels/seed_1.csv"));
    EXPECT_NE(readText(out + "/runs/0000/keel.csv"), readText(dir + "/K.csv"));
  }
}

TEST(HostileRetest, ACorruptSweepPlanIsOneLineNamingIt)
{
  const std::string file = tinySweep("hostile_plan");
  const std::string out = fs::path(file).parent_path().string() + "/out";
  ASSERT_EQ(runRidgeDem({ "sweep", file, "--out", out, "--slurm" }, "hostile_plan_0").exit_code, 0);
  const nlohmann::json good = nlohmann::json::parse(readText(out + "/sweep.json"));
  const auto edited = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json plan = good;
    edit(plan);
    return plan.dump();
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
    { edited([](nlohmann::json& p) { p["runs"][0]["index"] = 7; }), "run 0 has the index 7" },  // was SIGSEGV
    { edited([](nlohmann::json& p) { p["runs"][0]["index"] = -1; }), "run 0 has the index -1" },
    { edited([](nlohmann::json& p) { p["runs"][0]["values"] = nlohmann::json::array(); }), "0 values for 1 keys" },
    { edited([](nlohmann::json& p) { p["keys"] = "bond.strength_pa"; }), "not a sweep plan: " },
    { edited([](nlohmann::json& p) { p["threads_per_run"] = 1000; }), "threads_per_run 1000 is outside [1, 64]" },
    { "{}", "not a sweep plan: " },
    { "[1, 2]", "not a sweep plan: not a JSON object" },
    { "{\"runs\": ", "not JSON" },
  };
  const std::string plan_path = out + "/sweep.json";
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE(cases[k].first);
    std::ofstream(plan_path, std::ios::trunc) << cases[k].first;
    expectOneLineRefusal(runRidgeDem({ "sweep", "--collect", out }, "hostile_plan_" + std::to_string(k + 1)),
                         cases[k].second);
    EXPECT_FALSE(fs::exists(out + "/runs.csv"));
  }
  fs::remove(plan_path);
  fs::create_directory(plan_path);  // was basic_filebuf::underflow
  expectOneLineRefusal(runRidgeDem({ "sweep", "--collect", out }, "hostile_plan_dir"), "is a directory");
}

TEST(HostileRetest, AFullDiskIsAnErrorAndLeavesNoEmptyTable)
{
  // A planned sweep of 40 runs (none run): its table of "not run" rows is over 1 kB.
  const std::string dir = freshDirectory("hostile_full");
  std::string strengths;
  for (int k = 1; k <= 40; ++k)
    strengths += (k > 1 ? ", " : "") + std::to_string(1000 * k);
  std::ofstream(dir + "/sweep.yaml") << "base: " << testData("punch_tiny.yaml") << "\nset: {bond.strength_pa: ["
                                     << strengths << "]}\nseeds: [1]\n";
  const std::string out = dir + "/out";
  ASSERT_EQ(runRidgeDem({ "sweep", dir + "/sweep.yaml", "--out", out, "--slurm" }, "hostile_full_0").exit_code, 0);
  ASSERT_EQ(runRidgeDem({ "sweep", "--collect", out }, "hostile_full_1").exit_code, 0);
  const std::string table = readText(out + "/runs.csv");
  ASSERT_GT(table.size(), 1024u);
  // Files of at most 512 bytes (its signal ignored: a write beyond fails with EFBIG, as on a full
  // disk); the one-line message fits. It wrote a 0-byte runs.csv and exited 0.
  const CliRun full = runRidgeDem({ "sweep", "--collect", out }, "hostile_full_2", "trap '' XFSZ; ulimit -f 1; ");
  EXPECT_EQ(full.exit_code, 1) << full.stderr_text;
  EXPECT_NE(full.stderr_text.find("cannot write " + out + "/runs.csv.partial: File too large"), std::string::npos)
      << full.stderr_text;
  EXPECT_EQ(readText(out + "/runs.csv"), table);
  EXPECT_FALSE(fs::exists(out + "/runs.csv.partial"));
}

TEST(HostileRetest, OnlyRegularFilesOfABoundedSizeAreRead)
{
  const std::string dir = freshDirectory("hostile_files");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir + "/zero");
  {
    std::ofstream(dir + "/huge.csv");
  }
  fs::resize_file(dir + "/huge.csv", (2ull << 30) + 1);  // sparse: nothing is written
  const std::string timeout = "timeout 60 ";             // a hang fails the test, exit 124
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "punch", testData("punch_tiny.yaml"), "--out", dir + "/o", "--set", "packing.file=/dev/zero" },
      "packing.file: cannot read packing file /dev/zero: not a regular file" },
    { { "punch", testData("punch_tiny.yaml"), "--out", dir + "/o", "--set", "packing.file=" + dir + "/zero" },
      "not a regular file" },
    { { "punch", testData("punch_tiny.yaml"), "--out", dir + "/o", "--set", "packing.file=" + dir + "/fifo" },
      "not a regular file" },
    { { "punch", testData("punch_tiny.yaml"), "--out", dir + "/o", "--set", "packing.file=" + dir + "/huge.csv" },
      "is 2147483649 bytes, more than the 2048 MiB" },
    { { "punch", dir + "/fifo", "--out", dir + "/o" }, "not a regular file" },
    { { "scene", dir + "/zero", "--out", dir + "/o" }, "not a regular file" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE(cases[k].first.back());
    expectOneLineRefusal(runRidgeDem(cases[k].first, "hostile_files_" + std::to_string(k), timeout), cases[k].second);
  }
  // resume of a directory whose checkpoint.bin is a FIFO (it hung) or /dev/zero (bad_alloc).
  for (const std::string& special : { std::string("/dev/zero"), dir + "/fifo" })
  {
    SCOPED_TRACE(special);
    const std::string run_dir = freshDirectory("hostile_files_resume");
    fs::create_symlink(special, run_dir + "/checkpoint.bin");
    expectOneLineRefusal(runRidgeDem({ "resume", run_dir }, "hostile_files_resume_run", timeout),
                         "not a regular file");
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

// A second hostile retest of the CLI, each finding through the real binary (or, for the commit
// of the outputs, OutputSet itself): a command file whose last command lies far off ran without
// end, past the step bound; an option given twice (`--out A --out B`, `--set run.seed=2 --set
// run.seed=3`) silently took the last; options that do nothing (`--jobs` with `--collect`,
// `--scaling-max` without `--scaling`) and an empty bench path were taken without a word; a sweep
// or a calibration whose runs could not start packed keels and wrote tables before failing; a
// commit that failed half-way left the new run's files among the old; a keel larger than the
// machine's memory ended in std::bad_alloc; a domain too small for the blocks gave an empty range;
// a config of the other scenario and a deeply nested override were not named as such.
#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "csv_writers.h"
#include "run_job.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

/// Sets or clears the immutable attribute of `path` (which not even root may rename); false when
/// the file system or the user cannot (the tests that need it are then skipped).
bool setImmutable(const std::string& path, bool on)
{
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    return false;
  int flags = 0;
  bool done = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
  if (done)
  {
    flags = on ? (flags | FS_IMMUTABLE_FL) : (flags & ~FS_IMMUTABLE_FL);
    done = ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
  }
  ::close(fd);
  return done;
}

TEST(SecondRetest, ACommandFileWhoseLastCommandIsFarOffIsRefusedByTheStepBound)
{
  // The run lasts until the file's last command has been taken: 1e300 s ran (holding still) until
  // killed, and 1e9 s would be days of steps.
  for (const char* last : { "1e300", "1e9" })
  {
    const std::string commands =
        writeTempFile(std::string("far_") + last + ".csv", std::string("time_s,velocity_mps\n0,0\n") + last + ",0.03\n");
    const std::string out = freshDirectory(std::string("far_out_") + last) + "/out";
    const CliRun run = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--set", "drive.mode=command",
                                     "--set", "drive.command_file=" + commands },
                                   std::string("far_") + last, "timeout 60 ");  // it ran without end
    expectOneLineRefusal(run, "drive.command_file: ");
    EXPECT_NE(run.stderr_text.find("the file's last time_s plus drive.command_timeout_s"), std::string::npos)
        << run.stderr_text;
    EXPECT_FALSE(fs::exists(out)) << last;
  }
  // A replay within the bound still runs.
  const std::string commands = writeTempFile("near.csv", "time_s,velocity_mps\n0,0.03\n0.2,0.03\n");
  const CliRun near = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", freshDirectory("near_out"), "--set",
                                    "drive.mode=command", "--set", "drive.command_file=" + commands },
                                  "near");
  EXPECT_EQ(near.exit_code, 0) << near.stderr_text;
}

TEST(SecondRetest, AnOptionGivenTwiceIsRefusedInEverySubcommand)
{
  const std::string dir = freshDirectory("twice");
  const std::string a = dir + "/a", b = dir + "/b";
  const std::string config = testData("punch_tiny.yaml"), sweep = testData("sweep_tiny.yaml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "punch", config, "--out", a, "--out", b }, "command line: --out: given twice" },
    { { "punch", config, "--out", a, "--set", "run.seed=2", "--set", "run.seed=3" }, "--set run.seed: given twice" },
    { { "punch", config, "--out", a, "--checkpoint-interval-s", "10", "--checkpoint-interval-s", "20" },
      "--checkpoint-interval-s: given twice" },
    { { "scene", testData("pair_collision.yaml"), "--out", a, "--vtk", "--vtk" }, "--vtk: given twice" },
    { { "structure", testData("structure_slabs_tiny.yaml"), "--out", a, "--out", b }, "--out: given twice" },
    { { "bench", "--particles", "100", "--steps", "10", "--particles", "200" }, "--particles: given twice" },
    { { "bench", "--particles", "100", "--json", a + ".json", "--json", b + ".json" }, "--json: given twice" },
    { { "sweep", sweep, "--out", a, "--out", b }, "--out: given twice" },
    { { "sweep", sweep, "--out", a, "--jobs", "1", "--jobs", "2" }, "--jobs: given twice" },
    { { "calibrate", config, "--target-peak-n", "1e4", "--out", a, "--seeds", "1", "--seeds", "2" },
      "--seeds: given twice" },
    { { "resume", a, "--checkpoint-interval-s", "1", "--checkpoint-interval-s", "2" },
      "--checkpoint-interval-s: given twice" },
  };
  int k = 0;
  for (const auto& [args, expected] : cases)
  {
    SCOPED_TRACE(args.front() + " " + expected);
    expectOneLineRefusal(runRidgeDem(args, "twice_" + std::to_string(k++)), expected);
    EXPECT_FALSE(fs::exists(a));
    EXPECT_FALSE(fs::exists(b));
    EXPECT_FALSE(fs::exists(b + ".json"));
  }
  // --set may repeat for different keys.
  const CliRun two_keys = runRidgeDem({ "punch", config, "--out", a, "--set", "run.seed=2", "--set",
                                        "run.final_displacement_m=0.01" },
                                      "twice_keys");
  EXPECT_EQ(two_keys.exit_code, 0) << two_keys.stderr_text;
}

TEST(SecondRetest, OptionsThatWouldDoNothingEmptyBenchPathsAndStrayBlanksAreRefused)
{
  const std::string dir = freshDirectory("nothing");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "sweep", "--collect", dir, "--jobs", "5" }, "--jobs: applies to running a sweep" },
    { { "sweep", "--collect", dir, "--slurm" }, "--slurm: applies to running a sweep" },
    { { "sweep", "--collect", dir, "--out", dir + "/x" }, "--out: applies to running a sweep" },
    { { "bench", "--particles", "10", "--steps", "10", "--scaling-max", "5000" },
      "--scaling-max: applies only with --scaling" },
    { { "bench", "--particles", "10", "--steps", "10", "--punch-displacement-m", "0.01" },
      "--punch-displacement-m: applies only with --punch" },
    { { "bench", "--particles", "10", "--steps", "10", "--json", "" }, "--json: needs a file name" },
    { { "bench", "--particles", "10", "--steps", "10", "--punch", "" }, "--punch: needs a file name" },
    { { "bench", "--particles", "10", "--steps", "10", "--packing", "" }, "--packing: needs a file name" },
    // Parsed alike: ",1" and "0 " were refused, "1," and " 0" taken.
    { { "bench", "--particles", "10", "--steps", "10", "--threads", "1," }, "--threads: '1,' ends with a comma" },
    { { "sweep", "--run-one", dir, " 0" }, "--run-one: ' 0' is not an integer" },
  };
  int k = 0;
  for (const auto& [args, expected] : cases)
  {
    SCOPED_TRACE(expected);
    expectOneLineRefusal(runRidgeDem(args, "nothing_" + std::to_string(k++)), expected);
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(SecondRetest, ASweepOrCalibrationWhoseRunsCannotStartIsRefusedBeforeAnyKeel)
{
  // drive.mode command without a command file: ridge_dem punch refuses it up front, and so must
  // the sweep and the calibration, before they pack keels and write tables.
  const std::string dir = freshDirectory("unstartable");
  fs::copy_file(testData("punch_tiny.yaml"), dir + "/base.yaml");
  std::ofstream(dir + "/sweep.yaml") << "base: base.yaml\nset: {drive.mode: [command]}\nseeds: [1]\n";
  expectOneLineRefusal(runRidgeDem({ "sweep", dir + "/sweep.yaml", "--out", dir + "/sweep_out" }, "unstartable_sweep"),
                       "drive.command_file: missing");
  expectOneLineRefusal(runRidgeDem({ "sweep", dir + "/sweep.yaml", "--out", dir + "/slurm_out", "--slurm" },
                                   "unstartable_slurm"),
                       "drive.command_file: missing");
  expectOneLineRefusal(runRidgeDem({ "calibrate", dir + "/base.yaml", "--target-peak-n", "1e4", "--out",
                                     dir + "/cal_out", "--seeds", "1", "--set", "drive.mode=command" },
                                   "unstartable_calibrate"),
                       "drive.command_file: missing");
  for (const char* out : { "sweep_out", "slurm_out", "cal_out" })
    EXPECT_FALSE(fs::exists(dir + "/" + out)) << out;
}

TEST(SecondRetest, ACommitThatCannotMoveAnOlderOutputAsideLeavesTheOlderRunWhole)
{
  const std::string out = freshDirectory("commit_aside");
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "commit_aside_1").exit_code, 0);
  const auto before = directoryContents(out);
  if (!setImmutable(out + "/summary.json", true))
    GTEST_SKIP() << "this file system or user cannot make a file immutable";
  const CliRun second = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--set", "run.seed=2" },
                                    "commit_aside_2");
  setImmutable(out + "/summary.json", false);
  EXPECT_EQ(second.exit_code, 1) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("cannot move the older " + out + "/summary.json aside"), std::string::npos)
      << second.stderr_text;
  EXPECT_NE(second.stderr_text.find(out + " keeps the older outputs"), std::string::npos) << second.stderr_text;
  // Before, force.csv and keel.csv were already seed 2's when the rename failed.
  EXPECT_EQ(directoryContents(out), before);
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(SecondRetest, ACommitThatCannotPlaceANewOutputPutsTheOlderOnesBack)
{
  const std::string out = freshDirectory("commit_place");
  for (const char* name : { "a.csv", "b.csv", "c.csv" })
    std::ofstream(out + "/" + name) << "older " << name << "\n";
  const auto before = directoryContents(out);
  {
    OutputSet outputs(out, { "a.csv", "b.csv", "c.csv" }, "test");
    for (const char* name : { "a.csv", "b.csv", "c.csv" })
      std::ofstream(outputs.stagedPath(name)) << "newer " << name << "\n";
    const std::string stuck = out + "/.c.csv.partial";
    if (!setImmutable(stuck, true))
      GTEST_SKIP() << "this file system or user cannot make a file immutable";
    try
    {
      outputs.commit();
      ADD_FAILURE() << "commit placed an immutable file";
    }
    catch (const std::runtime_error& e)
    {
      EXPECT_NE(std::string(e.what()).find("cannot rename " + stuck + " to " + out + "/c.csv"), std::string::npos)
          << e.what();
    }
    setImmutable(stuck, false);
  }  // the set removes what it staged
  EXPECT_EQ(directoryContents(out), before);
}

TEST(SecondRetest, ADomainTooSmallForTheBlocksNamesTheDomain)
{
  // It said "geometry.keel.radius_max_m: 0.4725 is outside the allowed range [0.2275, 0.125]": an
  // empty range, and nothing about the domain the user had changed.
  const std::string config = std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
  const CliRun run = runRidgeDem({ "structure", config, "--out", freshDirectory("small_domain") + "/out", "--set",
                                   "geometry.domain.length_m=1" },
                                 "small_domain");
  expectOneLineRefusal(run, "geometry.keel.radius_max_m: the domain allows blocks of at most 0.125 m (an eighth of "
                            "the smaller of geometry.domain.length_m and width_m), less than radius_min_m 0.2275");
}

TEST(SecondRetest, AConfigOfTheOtherScenarioAndADeeplyNestedOverrideSayWhatTheyAre)
{
  // Both said "geometry.domain_radius_m: missing required key" (a structure config where a punch
  // config goes) and "cannot parse the override value: bad file" (yaml-cpp's depth guard).
  const std::string structure = std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
  const std::string punch = std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml";
  // (A sweep takes either: Sweep.AStructureBaseRunsTheStructureOverSeedsWithItsOwnColumns.)
  const std::string dir = freshDirectory("other_scenario");
  const std::string is_structure = "structure: this is a structure config (it has a structure: section)";
  expectOneLineRefusal(runRidgeDem({ "punch", structure, "--out", dir + "/punch" }, "other_punch"), is_structure);
  expectOneLineRefusal(runRidgeDem({ "bench", "--particles", "10", "--steps", "10", "--punch", structure }, "other_bench"),
                       is_structure);
  expectOneLineRefusal(runRidgeDem({ "structure", punch, "--out", dir + "/structure" }, "other_structure"),
                       "structure: missing: this is a punch config");
  const std::string nested = std::string(60000, '[') + std::string(60000, ']');
  expectOneLineRefusal(runRidgeDem({ "scene", testData("pair_collision.yaml"), "--out", dir + "/scene", "--set",
                                     "duration_s=" + nested },
                                   "nested"),
                       "duration_s: cannot parse the override value: nested more than ");
  for (const char* out : { "punch", "structure", "scene" })
    EXPECT_FALSE(fs::exists(dir + "/" + out)) << out;
}

TEST(SecondRetest, AKeelLargerThanTheMachinesMemoryIsRefusedBeforePacking)
{
  // About 6.7e7 blocks (a 100 m domain, 20 m of keel, blocks of 0.1-0.12 m): the packing ended in
  // "ridge_dem: std::bad_alloc" under a memory limit, and without one it would have run the
  // machine out of memory.
  const double memory_bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory_bytes > 6.0e7 * kPackingBytesPerSphere)
    GTEST_SKIP() << "this machine could pack the keel";
  const std::string out = freshDirectory("memory") + "/out";
  const CliRun run = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--set",
                                   "geometry.domain_radius_m=100", "--set", "geometry.indenter.diameter_m=3", "--set",
                                   "geometry.keel.thickness_m=20", "--set", "packing.max_blocks=100000000", "--set",
                                   "geometry.keel.radius_min_m=0.1", "--set", "geometry.keel.radius_max_m=0.12" },
                                 "memory", "ulimit -v 4000000; ");  // an older build allocates: let it fail fast
  expectOneLineRefusal(run, "geometry.keel: a keel of about ");
  EXPECT_NE(run.stderr_text.find("GiB of this machine's memory"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out));
}
}  // namespace
}  // namespace ice_ridge_dem::test

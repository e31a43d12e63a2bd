// ridge_dem punch and structure --checkpoint-interval-s and ridge_dem resume through the real
// binary: a run killed with SIGKILL after a checkpoint and resumed writes the uninterrupted run's
// force.csv byte for byte; bad options and bad checkpoints are refused with one line and exit 2.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

/// The quick punch on one thread, 0.9 m: about 100 000 steps, two seconds or more (several
/// checkpoints 0.3 s apart, however fast the machine is that day).
std::vector<std::string> quickPunch(const std::string& out)
{
  return { "punch", std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml", "--out", out, "--set", "run.threads=1",
           "--set", "run.final_displacement_m=0.9", "--snapshots" };
}

/// The quick punch with its ParaView series (a sample every 0.5 s: 60 sets of files).
std::vector<std::string> quickPunchVtk(const std::string& out)
{
  std::vector<std::string> args = quickPunch(out);
  args.insert(args.end(), { "--set", "run.output_interval_s=0.5", "--vtk" });
  return args;
}

/// A small punch on slab blocks on one thread, 0.9 m, with its snapshots: about 80 000 steps of
/// 150 member spheres.
std::vector<std::string> slabPunch(const std::string& out)
{
  return { "punch", testData("punch_slabs_tiny.yaml"), "--out", out, "--set", "run.threads=1",
           "--set", "run.final_displacement_m=0.9", "--snapshots" };
}

/// summary.json without its wall-clock figures.
nlohmann::json withoutWallClock(nlohmann::json summary)
{
  for (const char* key : { "wall_s", "real_time_factor", "ns_per_particle_step", "packing_wall_s" })
  {
    EXPECT_TRUE(summary.contains(key)) << key;
    summary.erase(key);
  }
  return summary;
}

/// Which file stands at `path`, as (inode, modification time in ns, size); all 0 when none. Each
/// checkpoint is a new file renamed into place; its inode alone may be the freed one of the file
/// it replaced, so the time and size tell it apart too.
std::tuple<ino_t, long long, long long> fileAt(const std::string& path)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    return { 0, 0, 0 };
  return { st.st_ino, st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec, static_cast<long long>(st.st_size) };
}

/// The quick structure run on one thread: about 12 000 steps, a few seconds.
std::vector<std::string> quickStructure(const std::string& out)
{
  return { "structure", std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml", "--out", out, "--set",
           "run.threads=1" };
}

/// Runs `command(whole)` to its end, then `command(cut)` with checkpoints, killed with SIGKILL after
/// its second checkpoint, and `ridge_dem resume cut`: the outputs must be the uninterrupted run's.
void checkKillAndResume(const std::string& name, std::vector<std::string> (*command)(const std::string&),
                        const std::vector<const char*>& outputs)
{
  const std::string dir = freshDirectory(name);
  const std::string whole = dir + "/whole", cut = dir + "/cut";
  ASSERT_EQ(runBinary(command(whole), dir + "/whole.stderr"), 0) << readText(dir + "/whole.stderr");
  EXPECT_FALSE(fs::exists(whole + "/checkpoint.bin"));

  std::vector<std::string> args = command(cut);
  args.insert(args.end(), { "--checkpoint-interval-s", "0.3" });
  const int group = startBinaryGroup(args, dir + "/cut.stderr");
  // The first checkpoint is written once the keel is packed (step 0); kill after a later one,
  // which replaces it under a new inode.
  const std::string checkpoint = cut + "/checkpoint.bin";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  const std::tuple<ino_t, long long, long long> none{ 0, 0, 0 };
  std::tuple<ino_t, long long, long long> first = none;
  while (std::chrono::steady_clock::now() < deadline)
  {
    const auto now = fileAt(checkpoint);
    if (first == none)
      first = now;
    else if (now != none && now != first)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(kill(-group, SIGKILL), 0);
  waitForProcess(group);
  ASSERT_NE(first, none) << readText(dir + "/cut.stderr");
  ASSERT_TRUE(fs::exists(checkpoint)) << readText(dir + "/cut.stderr");
  ASSERT_FALSE(fs::exists(cut + "/force.csv")) << "the run ended before the kill: the test proves nothing";

  ASSERT_EQ(runBinary({ "resume", cut }, dir + "/resume.stderr"), 0) << readText(dir + "/resume.stderr");
  const std::string resumed_log = readText(dir + "/resume.stderr");
  EXPECT_NE(resumed_log.find("from step "), std::string::npos) << resumed_log;
  EXPECT_EQ(resumed_log.find("from step 0 "), std::string::npos) << "resumed from the first checkpoint: " << resumed_log;
  EXPECT_EQ(readText(cut + "/force.csv"), readText(whole + "/force.csv"));
  EXPECT_GT(readText(whole + "/force.csv").size(), 1000u);
  for (const char* output : outputs)
    EXPECT_EQ(readText(cut + "/" + output), readText(whole + "/" + output)) << output;
  const nlohmann::json a = nlohmann::json::parse(readText(whole + "/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(readText(cut + "/summary.json"));
  EXPECT_EQ(withoutWallClock(b), withoutWallClock(a));
  EXPECT_FALSE(fs::exists(checkpoint)) << "a finished run's checkpoint is removed";
  EXPECT_FALSE(fs::exists(checkpoint + ".partial"));
  for (const auto& entry : fs::directory_iterator(cut))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
  // The ParaView series, when the run writes one: the same files, byte for byte (the samples
  // before the checkpoint from the killed process, the later ones from the resumed one).
  if (fs::exists(whole + "/vtk"))
  {
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(whole + "/vtk"))
    {
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(readText(cut + "/vtk/" + name), readText(entry.path().string())) << name;
      ++files;
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(cut + "/vtk"), fs::directory_iterator()),
              static_cast<std::ptrdiff_t>(files));
    EXPECT_GT(files, 100u);
  }
}

TEST(Resume, APunchKilledAfterACheckpointAndResumedWritesTheUninterruptedRunsOutputs)
{
  checkKillAndResume("resume_kill", quickPunch,
                     { "keel.csv", "snapshot_peak_bonds.csv", "snapshot_peak_particles.csv", "snapshot_end_bonds.csv",
                       "snapshot_end_particles.csv", "particle_properties.csv" });
}

TEST(Resume, APunchWithItsVtkSeriesKilledAndResumedWritesTheUninterruptedRunsFiles)
{
  checkKillAndResume("resume_vtk", quickPunchVtk, { "keel.csv", "snapshot_end_bonds.csv" });
}

TEST(Resume, APunchOnSlabBlocksKilledAndResumedWritesTheUninterruptedRunsOutputs)
{
  // The checkpoint holds the slabs (their poses and members); the resumed run rebuilds them to
  // the same bits.
  checkKillAndResume("resume_slabs", slabPunch,
                     { "slabs.csv", "snapshot_peak_bonds.csv", "snapshot_end_particles.csv", "particle_properties.csv" });
  const fs::path whole = fs::temp_directory_path() / ("ice_ridge_dem_tests_" + std::to_string(::getpid())) /
                         "resume_slabs" / "whole";  // freshDirectory's
  const nlohmann::json summary = nlohmann::json::parse(readText((whole / "summary.json").string()));
  EXPECT_EQ(summary["particle_count"], summary["clump_count"]);
  EXPECT_EQ(summary["sphere_count"].get<int>(), 6 * summary["clump_count"].get<int>());
}

TEST(Resume, AStructureRunKilledAfterACheckpointAndResumedWritesTheUninterruptedRunsOutputs)
{
  checkKillAndResume("resume_structure", quickStructure,
                     { "keel.csv", "snapshot_peak_bonds.csv", "snapshot_end_particles.csv", "particle_properties.csv" });
}

/// The one line of stderr, or all of it when there is more than one.
std::string oneLine(const std::string& text)
{
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  return text.substr(0, text.find('\n'));
}

TEST(Resume, BadCheckpointIntervalsAreRefusedNamingTheOptionAndItsRange)
{
  const std::string config = testData("punch_tiny.yaml");
  for (const char* bad : { "0", "-1", "abc", "1e9", "nan", "inf", "" })
  {
    const std::string out = freshDirectory("resume_bad_interval") + "/out";
    const std::string err = out + ".stderr";
    EXPECT_EQ(runBinary({ "punch", config, "--out", out, "--checkpoint-interval-s", bad }, err), 2) << bad;
    EXPECT_EQ(oneLine(readText(err)), std::string("ridge_dem punch: command line: --checkpoint-interval-s: '") + bad +
                                          "' is not a number in (0, 604800]");
    EXPECT_FALSE(fs::exists(out)) << "nothing is written";
  }
  const std::string out = freshDirectory("resume_missing_interval") + "/out";
  EXPECT_EQ(runBinary({ "punch", config, "--out", out, "--checkpoint-interval-s" }, out + ".stderr"), 2);
  EXPECT_EQ(oneLine(readText(out + ".stderr")), "ridge_dem punch: command line: --checkpoint-interval-s: needs a value");
  EXPECT_EQ(runBinary({ "resume", out, "--checkpoint-interval-s", "0" }, out + ".stderr"), 2);
  EXPECT_EQ(oneLine(readText(out + ".stderr")),
            "ridge_dem resume: command line: --checkpoint-interval-s: '0' is not a number in (0, 604800]");
  EXPECT_EQ(runBinary({ "resume" }, out + ".stderr"), 2);
  EXPECT_EQ(oneLine(readText(out + ".stderr")), "ridge_dem resume: command line: expected: resume DIR "
                                                "[--checkpoint-interval-s T]");
}

TEST(Resume, ADirectoryWithoutACheckpointOrWithABadOneIsRefused)
{
  const std::string dir = freshDirectory("resume_refused");
  const std::string err = dir + "/stderr";
  EXPECT_EQ(runBinary({ "resume", dir }, err), 2);
  EXPECT_EQ(oneLine(readText(err)).find("ridge_dem resume: " + dir + ": no checkpoint"), 0u) << readText(err);

  // A real checkpoint of the tiny punch, then spoiled in three ways.
  const std::string run = dir + "/run";
  const std::vector<std::string> args = { "punch", testData("punch_tiny.yaml"), "--out", run, "--set", "run.threads=1",
                                          "--checkpoint-interval-s", "1000" };
  const int group = startBinaryGroup(args, dir + "/punch.stderr");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (!fs::exists(run + "/checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(-group, SIGKILL);
  waitForProcess(group);
  const std::string path = run + "/checkpoint.bin";
  ASSERT_TRUE(fs::exists(path)) << readText(dir + "/punch.stderr");
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  const auto refused = [&](const std::string& spoiled, const std::string& reason) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << spoiled;
    EXPECT_EQ(runBinary({ "resume", run }, err), 2) << reason;
    EXPECT_EQ(oneLine(readText(err)).find("ridge_dem resume: " + path + ": cannot resume: " + reason), 0u)
        << readText(err);
  };
  refused(bytes.substr(0, bytes.size() / 2), "truncated: ");
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x01;
  refused(corrupt, "corrupt: its checksum does not match its contents");
  std::string version = bytes;
  version[8] = 99;
  refused(version, "checkpoint format version 99, this ridge_dem reads version " +
                       std::to_string(kCheckpointFormatVersion) + " only");
  // And whole again, it resumes to the end.
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(runBinary({ "resume", run }, err), 0) << readText(err);
  EXPECT_TRUE(fs::exists(run + "/force.csv"));
}
}  // namespace
}  // namespace ice_ridge_dem::test

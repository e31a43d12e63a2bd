// The defects the rerun of issue 13's hostile test found (scripts/bad_input_survey,
// docs/bad_input_survey.md), each as it was found: bad input is exit 2 and one line naming the key
// (or the option, or the file) and what is allowed; nothing runs and nothing is written. A case
// that used to run forever is run under `timeout`, so that it fails instead of hanging.
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

const std::string kTimeout = "timeout -s KILL 120 ";

std::string quickConfig()
{
  return std::string(RIDGE_CONFIG_DIR) + "/punch_quick.yaml";
}

/// Exit 2, one line, every text of `expected` in it, no number of 30 digits, no output written.
void expectRefusalHoldingAll(const CliRun& run, const std::vector<std::string>& expected)
{
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1) << run.stderr_text;
  for (const std::string& text : expected)
    EXPECT_NE(run.stderr_text.find(text), std::string::npos) << "'" << text << "' not in: " << run.stderr_text;
  EXPECT_FALSE(std::regex_search(run.stderr_text, std::regex("[0-9]{30}"))) << run.stderr_text;
  for (const char* output : { "particles.csv", "summary.json", "keel.csv", "force.csv" })
    EXPECT_FALSE(fs::exists(run.out_dir + "/" + output)) << output;
}

/// `text` with `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// "duration_s.=1" set duration_s (a run of 1 s instead of a refusal); "..=1" and ".duration_s=1"
// were "unknown key" naming no key.
TEST(BadInputSurvey, AnOverrideWithAnEmptyKeyIsRefusedNamingIt)
{
  const std::string scene = testData("pair_collision.yaml");
  for (const std::string path : { "duration_s.", "..", ".duration_s", "material..density_kgpm3" })
    expectRefusalHoldingAll(runCli("scene", scene, { path + "=1" }, "survey_empty_key"),
                         { path + ": an empty key in the dotted path" });
}

// A misspelt required key was reported as missing, naming the key the user did not write.
TEST(BadInputSurvey, AMisspeltRequiredKeyIsNamedBesideTheMissingOne)
{
  const std::string punch = writeTempFile(
      "survey_misspelt_keel.yaml", replaced(readText(quickConfig()), "keel: {thickness_m:", "keel: {thcikness_m:"));
  expectRefusalHoldingAll(runCli("punch", punch, {}, "survey_misspelt_punch"),
                       { "geometry.keel.thickness_m: missing required key (found geometry.keel.thcikness_m: a "
                         "misspelling of thickness_m?)" });
  const std::string scene = writeTempFile(
      "survey_misspelt_scene.yaml",
      replaced(readText(testData("pair_collision.yaml")), "duration_s:", "durtaion_s:"));
  expectRefusalHoldingAll(runCli("scene", scene, {}, "survey_misspelt_scene"),
                       { "duration_s: missing required key (found durtaion_s: a misspelling of duration_s?)" });
  const std::string no_particles = writeTempFile(
      "survey_misspelt_particles.yaml", replaced(readText(testData("pair_collision.yaml")), "particles:", "partciles:"));
  expectRefusalHoldingAll(runCli("scene", no_particles, {}, "survey_misspelt_particles"),
                       { "particles: a scene needs at least one particle (found partciles" });
  const std::string wall = writeTempFile(
      "survey_misspelt_wall.yaml", replaced(readText(example("kinematic_push.yaml")), "type: cylinder", "tpye: cylinder"));
  expectRefusalHoldingAll(runCli("scene", wall, {}, "survey_misspelt_wall"),
                       { "walls.0.type: missing required key (plane | cylinder | ring) (found walls.0.tpye: a "
                         "misspelling of type?)" });
  // A key two edits away is another key, not a typo: radius_min_m removed says nothing of radius_max_m.
  const std::string removed = writeTempFile("survey_removed_min.yaml",
                                            replaced(readText(quickConfig()), "radius_min_m: 0.2275, ", ""));
  const CliRun run = runCli("punch", removed, {}, "survey_removed_min");
  expectRefusalHoldingAll(run, { "geometry.keel.radius_min_m: missing required key" });
  EXPECT_EQ(run.stderr_text.find("misspelling"), std::string::npos) << run.stderr_text;
}

// The schedule's check came before the unknown keys: a misspelt `kinematic` was reported as a
// schedule on a free particle, naming neither the misspelt key nor the one to set.
TEST(BadInputSurvey, AMisspeltKinematicIsNamedAndTheScheduleCheckNamesTheKeyToSet)
{
  const std::string raft = readText(example("bonded_raft.yaml"));
  const std::string misspelt =
      writeTempFile("survey_kinematic.yaml", replaced(raft, "kinematic: true", "kniematic: true"));
  expectRefusalHoldingAll(runCli("scene", misspelt, { "duration_s=0.01" }, "survey_kinematic"),
                       { "particles.7.kniematic: unknown key (did you mean 'kinematic'?)" });
  const std::string removed = writeTempFile("survey_no_kinematic.yaml", replaced(raft, "kinematic: true", ""));
  expectRefusalHoldingAll(runCli("scene", removed, { "duration_s=0.01" }, "survey_no_kinematic"),
                       { "particles.7.velocity_schedule: only a kinematic particle (particles.7.kinematic: true)" });
}

// A bad command line of scene or punch printed the whole usage (eight lines) naming nothing.
TEST(BadInputSurvey, ABadCommandLineIsOneLineNamingTheArgument)
{
  const std::string scene = testData("pair_collision.yaml");
  const std::string out = freshDirectory("survey_command_line") + "/out";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "scene", scene, "--out" }, "ridge_dem scene: command line: --out: needs a value" },
    { { "scene", scene, "--out", out, "--set" }, "ridge_dem scene: command line: --set: needs a value" },
    { { "scene", scene, "--out", "" }, "ridge_dem scene: command line: --out: needs a directory" },
    { { "scene", scene, "--out", out, "--snapshots" }, "ridge_dem scene: command line: --snapshots: unknown argument "
                                                       "(usage: ridge_dem scene SCENE.yaml --out DIR" },
    { { "scene", "--out", out }, "ridge_dem scene: command line: no input file (usage: ridge_dem scene" },
    { { "punch", quickConfig() }, "ridge_dem punch: command line: --out: missing (usage: ridge_dem punch" },
    { { "punch", quickConfig(), "--out", out, "--frobnicate" }, "command line: --frobnicate: unknown argument" },
    { { "punch", quickConfig(), quickConfig(), "--out", out }, "a second input file" },
    { { "frobnicate", "x" }, "ridge_dem: unknown subcommand 'frobnicate'" },
  };
  for (const auto& [args, message] : cases)
  {
    const int code = runBinary(args, out + ".stderr");
    const std::string text = readText(out + ".stderr");
    EXPECT_EQ(code, 2) << message;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_NE(text.find(message), std::string::npos) << "expected '" << message << "', got: " << text;
    EXPECT_FALSE(fs::exists(out));
  }
  // No subcommand: the usage on stderr, exit 2; asked for, on stdout and exit 0 (as rosrun
  // users and scripts expect of --help).
  EXPECT_EQ(runBinary({}, out + ".stderr"), 2);
  EXPECT_NE(readText(out + ".stderr").find("usage: ridge_dem scene"), std::string::npos);
  const CliRun help = runRidgeDem({ "--help" }, "survey_help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.stdout_text.find("usage: ridge_dem scene"), std::string::npos);
}

// Punch values in their ranges but absurd: a modulus of 1e-300 crashed in the packing ("cannot
// create std::vector larger than max_size()", exit 1), blocks of 1e-300 m and a bond step fraction
// of 1e-300 started runs that never end; a density or a step fraction of 1e-300 was refused
// naming run.indenter_velocity_mps only.
TEST(BadInputSurvey, AbsurdPunchValuesAreRefusedNamingTheirKey)
{
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
    { "material.youngs_modulus_pa=1e-300", { "material.youngs_modulus_pa: 1e-300", "[1e+07, 1e+13]" } },
    { "material.youngs_modulus_pa=1e5", { "material.youngs_modulus_pa: 100000", "[1e+07, 1e+13]" } },
    { "geometry.keel.radius_min_m=1e-300", { "geometry.keel.radius_min_m", "[0.0001, 10]" } },
    { "run.time_step_bond_fraction=1e-300", { "run.time_step_bond_fraction: 1e-300", "[0.0001, 1]" } },
    { "material.density_kgpm3=1e-300", { "run.indenter_velocity_mps", "material.density_kgpm3" } },
    { "run.time_step_fraction=1e-300", { "run.time_step_fraction: 1e-300", "[0.0001, 1]" } },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    SCOPED_TRACE(cases[k].first);
    const std::string out = freshDirectory("survey_absurd_punch_" + std::to_string(k));
    const CliRun run = runRidgeDem({ "punch", quickConfig(), "--out", out + "/out", "--set", "run.threads=1", "--set",
                                     "run.final_displacement_m=0.001", "--set", cases[k].first },
                                   "survey_absurd_punch_run_" + std::to_string(k), kTimeout);
    expectRefusalHoldingAll(run, cases[k].second);
    EXPECT_FALSE(fs::exists(out + "/out"));
  }
  // The bounds leave the shipped values and a stiff, thin-disk keel alone.
  const CliRun fine = runCli("punch", quickConfig(),
                             { "run.threads=1", "run.final_displacement_m=0.001", "bond.normal_stiffness_npm3=1e9",
                               "bond.disk_scale=0.1", "material.youngs_modulus_pa=1e7" },
                             "survey_absurd_punch_fine");
  EXPECT_EQ(fine.exit_code, 0) << fine.stderr_text;
}

// A scene of a modulus of 1e-300 was refused naming output_interval_s with a time step of 150
// digits and no word of where it came from; a disk scale of 1e-300 ran into NaN (exit 3,
// "the energy grew by -nan J").
TEST(BadInputSurvey, AbsurdSceneValuesAreRefusedSayingWhy)
{
  expectRefusalHoldingAll(runCli("scene", testData("pair_collision.yaml"), { "material.youngs_modulus_pa=1e-300" },
                              "survey_scene_modulus"),
                       { "output_interval_s: 0.1 s: must be at least the time step, 1.17",
                         "material.density_kgpm3, youngs_modulus_pa" });
  expectRefusalHoldingAll(runCli("scene", example("bonded_raft.yaml"), { "duration_s=0.01", "bond.disk_scale=1e-300" },
                              "survey_scene_disk"),
                       { "bond.disk_scale: 1e-300 is outside the allowed range [0.001, 1]" });
}

// A checkpoint.bin that is a directory was exit 1, "basic_filebuf::underflow error reading the file".
TEST(BadInputSurvey, ACheckpointThatIsADirectoryIsRefused)
{
  const std::string dir = freshDirectory("survey_checkpoint_dir");
  fs::create_directories(dir + "/checkpoint.bin");
  EXPECT_EQ(runBinary({ "resume", dir }, dir + ".stderr"), 2);
  const std::string text = readText(dir + ".stderr");
  EXPECT_EQ(text, "ridge_dem resume: " + dir + "/checkpoint.bin: cannot resume: a directory, not a checkpoint file\n");
}

/// A directory nobody may write in, also for root (chattr +i); "" when this file system cannot.
std::string unwritableDirectory(const std::string& name)
{
  const std::string dir = freshDirectory(name) + "/out";
  fs::create_directories(dir);
  if (std::system(("chattr +i " + shellQuoted(dir) + " 2>/dev/null").c_str()) != 0)
  {
    chmod(dir.c_str(), 0555);
    if (std::ofstream(dir + "/probe"))  // root without chattr
    {
      fs::remove(dir + "/probe");
      return "";
    }
  }
  return dir;
}

void makeWritable(const std::string& dir)
{
  (void)std::system(("chattr -i " + shellQuoted(dir) + " 2>/dev/null").c_str());
  chmod(dir.c_str(), 0755);
}

// An --out that exists but takes no files was found only when the first output was written,
// after the packing; bench found a bad --json after the whole benchmark, and announced packing
// before it read a bad --packing file.
TEST(BadInputSurvey, AnUnwritableOutputIsRefusedBeforeAnythingRuns)
{
  const std::string dir = unwritableDirectory("survey_unwritable");
  if (dir.empty())
    GTEST_SKIP() << "no directory here refuses root's files";
  const CliRun run = runRidgeDem({ "punch", quickConfig(), "--out", dir, "--set", "run.threads=1" },
                                 "survey_unwritable_run");
  makeWritable(dir);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find("ridge_dem: cannot write in the output directory " + dir + ": "), 0u)
      << run.stderr_text;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1) << run.stderr_text;

  const std::string out = freshDirectory("survey_bench_json");
  const CliRun json = runRidgeDem({ "bench", "--particles", "10", "--steps", "1", "--threads", "1", "--json",
                                    out + "/no/such/dir/bench.json" },
                                  "survey_bench_json_run");
  EXPECT_EQ(json.exit_code, 1) << json.stderr_text;
  EXPECT_EQ(json.stderr_text, "ridge_dem bench: --json: cannot write " + out +
                                  "/no/such/dir/bench.json: No such file or directory\n");
  const std::string bad_packing = writeTempFile("survey_bench_packing.csv", "id,radius_m,x_m,y_m,z_m\n0,0.3,0,0\n");
  const CliRun packing = runRidgeDem({ "bench", "--particles", "10", "--steps", "1", "--threads", "1", "--packing",
                                       bad_packing },
                                     "survey_bench_packing_run");
  EXPECT_EQ(packing.exit_code, 2) << packing.stderr_text;
  EXPECT_EQ(packing.stderr_text, "ridge_dem bench: --packing: " + bad_packing +
                                     ": line 2: expected 5 columns id,radius_m,x_m,y_m,z_m, found 4\n");
}

// Calibrating an integer key (run.seed) ran a step and then failed, exit 1 ("expected an integer,
// found '5.068'"), leaving a calibration.json.
TEST(BadInputSurvey, CalibratingAnIntegerKeyIsRefused)
{
  const std::string out = freshDirectory("survey_calibrate_seed") + "/out";
  EXPECT_EQ(runBinary({ "calibrate", testData("punch_tiny.yaml"), "--out", out, "--target-peak-n", "1e5",
                        "--parameter", "run.seed", "--seeds", "1" },
                      out + ".stderr"),
            2);
  const std::string text = readText(out + ".stderr");
  EXPECT_NE(text.find("run.seed: an integer key (1); --parameter needs a real-valued key"), std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(fs::exists(out));
}
}  // namespace
}  // namespace ice_ridge_dem::test

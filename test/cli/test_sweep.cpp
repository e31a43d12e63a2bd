// ridge_dem sweep through the real binary: the sweep file's validation, runs.csv, one keel per
// seed, resume after a kill, paths no shell may read, and the Slurm array script.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "test_support.h"

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

const std::vector<std::string> kResultColumns = { "seed", "peak_force_n", "displacement_at_peak_m", "failure_mode",
                                                  "bonds_broken", "plug_shear_stress_pa", "wall_s", "status" };

/// A sweep file in a fresh directory, its base the tiny punch of test/data.
std::string sweepFile(const std::string& name, const std::string& body)
{
  return writeTempFile(name + ".yaml", "base: " + testData("punch_tiny.yaml") + "\n" + body);
}

struct Rejection
{
  std::string body;     ///< the sweep file after its base line
  std::string key;      ///< must be named
  std::string allowed;  ///< must appear too
};

TEST(SweepValidation, BadSweepFilesExitTwoWithOneLineNamingTheKeyAndWriteNothing)
{
  const std::vector<Rejection> cases = {
    { "set: {bond.strengh_pa: [1e5]}\nseeds: [1]\n", "bond.strengh_pa", "did you mean 'strength_pa'" },
    { "set: {bond.strength_pa: []}\nseeds: [1]\n", "set.bond.strength_pa", "empty list" },
    { "set: {bond.strength_pa: 1e5}\nseeds: [1]\n", "set.bond.strength_pa", "expected a list" },
    { "set: {bond.strength_pa: [1e15]}\nseeds: [1]\n", "bond.strength_pa", "[1000, 1e+09]" },
    { "set: {bond.strength_pa: [1e5, 1.0e5]}\nseeds: [1]\n", "set.bond.strength_pa", "listed twice" },
    { "set: {bond.bogus_key: [1]}\nseeds: [1]\n", "bond.bogus_key", "unknown key" },
    { "set: {bond: [1]}\nseeds: [1]\n", "set.bond", "expected a mapping" },
    { "set: {run.seed: [1, 2]}\nseeds: [1]\n", "set.run.seed", "under 'seeds'" },
    { "set: {}\nseeds: [1]\n", "set", "at least one dotted key" },
    { "set: {bond.strength_pa: [1e5]}\nseeds: []\n", "seeds", "give 1 to 100" },
    { "set: {bond.strength_pa: [1e5]}\nseeds: [1, -3]\n", "seeds", "'-3' is not an integer in [0, 2147483647]" },
    { "set: {bond.strength_pa: [1e5]}\nseeds: [1, 1]\n", "seeds", "listed twice" },
    { "set: {bond.strength_pa: [1e5]}\nseeds: [one]\n", "seeds", "'one' is not an integer" },
    { "set: {bond.strength_pa: [1e5]}\n", "seeds", "missing required key" },
    { "sett: {bond.strength_pa: [1e5]}\nseeds: [1]\n", "sett", "did you mean 'set'" },
    { "set: {bond.strength_pa: [1e5]}\nseeds: [1]\ndesign: one_at_time\n", "design", "grid | one_at_a_time" },
    { "set: {bond.disk_scale: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0], bond.shear_factor: [0.5, 1, 1.5, "
      "2, 2.5, 3, 3.5, 4, 4.5, 5, 0.1]}\nseeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n",
      "set", "more than 1000 runs" },
  };
  for (std::size_t c = 0; c < cases.size(); ++c)
  {
    const std::string file = sweepFile("bad_sweep_" + std::to_string(c), cases[c].body);
    const std::string out = freshDirectory("sweep_rejected") + "/out";
    const std::string err = fs::path(file).parent_path().string() + "/stderr.txt";
    EXPECT_EQ(runBinary({ "sweep", file, "--out", out }, err), 2) << cases[c].body;
    const std::string text = readText(err);
    EXPECT_EQ(text.find('\n'), text.size() - 1) << "expected one line, got: " << text;
    EXPECT_NE(text.find(file), std::string::npos) << text;
    EXPECT_NE(text.find(cases[c].key), std::string::npos) << "key " << cases[c].key << " not in: " << text;
    EXPECT_NE(text.find(cases[c].allowed), std::string::npos) << "'" << cases[c].allowed << "' not in: " << text;
    EXPECT_FALSE(fs::exists(out)) << "a rejected sweep must not write anything: " << cases[c].body;
  }
}

TEST(SweepValidation, BadCommandLinesExitTwoNamingTheOptionAndItsRange)
{
  const std::string file = sweepFile("good_sweep", "set: {bond.strength_pa: [1e5]}\nseeds: [1]\n");
  const std::string dir = freshDirectory("sweep_bad_options");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "sweep", file, "--out", dir + "/a", "--jobs", "0" }, "--jobs: '0' is not an integer in [1, 64]" },
    { { "sweep", file, "--out", dir + "/a", "--jobs", "65" }, "--jobs: '65' is not an integer in [1, 64]" },
    { { "sweep", file, "--out", dir + "/a", "--jobs", "two" }, "--jobs: 'two' is not an integer" },
    { { "sweep", file }, "expected SWEEP.yaml --out DIR" },
    { { "sweep", "--collect", dir + "/nothing_here" }, "not a sweep directory" },
  };
  for (const auto& [args, message] : cases)
  {
    EXPECT_EQ(runBinary(args, dir + "/stderr.txt"), 2) << message;
    EXPECT_NE(readText(dir + "/stderr.txt").find(message), std::string::npos) << readText(dir + "/stderr.txt");
    EXPECT_FALSE(fs::exists(dir + "/a"));
  }
}

TEST(Sweep, RunsTheGridOverSeedsIntoRunsCsvWithOneKeelPerSeed)
{
  const std::string out = freshDirectory("sweep_grid") + "/out";
  const std::string err = out + ".stderr";
  ASSERT_EQ(runBinary({ "sweep", testData("sweep_tiny.yaml"), "--out", out, "--jobs", "2" }, err), 0) << readText(err);
  const CsvTable table = readCsv(out + "/runs.csv");
  std::vector<std::string> header = { "bond.strength_pa", "run.final_displacement_m" };
  header.insert(header.end(), kResultColumns.begin(), kResultColumns.end());
  EXPECT_EQ(table.header, header);
  ASSERT_EQ(table.rows.size(), 4u);  // 2 strengths x 1 displacement x 2 seeds, seeds fastest
  const std::vector<double> strengths = { 5e4, 5e4, 2e5, 2e5 }, seeds = { 1, 2, 1, 2 };
  for (std::size_t r = 0; r < 4; ++r)
  {
    EXPECT_EQ(table.at(r, "bond.strength_pa"), strengths[r]);
    EXPECT_EQ(table.at(r, "seed"), seeds[r]);
    EXPECT_EQ(table.text[r][table.column("status")], "ok");
    // The row is the run's own summary, and the plug shear stress is peak / (pi D h_k).
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(out + "/runs/000" + std::to_string(r) + "/summary.json"));
    EXPECT_EQ(table.at(r, "peak_force_n"), s["peak_force_n"].get<double>());
    EXPECT_EQ(s["config"]["bond"]["strength_pa"].get<double>(), strengths[r]);
    EXPECT_EQ(s["seed"].get<double>(), seeds[r]);
    EXPECT_NEAR(table.at(r, "plug_shear_stress_pa"),
                s["peak_force_n"].get<double>() / (kPi * 0.8 * s["keel_thickness_m"].get<double>()),
                1e-9 * table.at(r, "plug_shear_stress_pa"));
    EXPECT_GT(table.at(r, "wall_s"), 0.0);
  }
  // One keel per seed, packed once: both runs of a seed start from the same blocks.
  EXPECT_TRUE(fs::exists(out + "/keels/seed_1.csv"));
  EXPECT_TRUE(fs::exists(out + "/keels/seed_2.csv"));
  EXPECT_EQ(readText(out + "/runs/0000/keel.csv"), readText(out + "/keels/seed_1.csv"));
  EXPECT_EQ(readText(out + "/runs/0002/keel.csv"), readText(out + "/keels/seed_1.csv"));
  EXPECT_EQ(readText(out + "/runs/0003/keel.csv"), readText(out + "/keels/seed_2.csv"));
  EXPECT_NE(readText(out + "/keels/seed_1.csv"), readText(out + "/keels/seed_2.csv"));
  // GNU parallel ran them: its joblog has every task, each exited 0.
  const std::string joblog = readText(out + "/parallel.joblog");
  for (int k = 0; k < 4; ++k)
    EXPECT_NE(joblog.find("--run-one " + out + " " + std::to_string(k)), std::string::npos) << joblog;
}

TEST(Sweep, AStructureBaseRunsTheStructureOverSeedsWithItsOwnColumns)
{
  // A time-step study of the keel against the structure, as docs/time_step_study.md asks of a
  // cluster (there: 250 seeds a step), at the size of a test: two steps, one seed,
  // 0.1 m of travel with the steady mean from 0.05 m (the base's 0.3 m lies beyond that travel,
  // so each value is checked with the other settings, not with the base's alone).
  const std::string base = std::string(RIDGE_CONFIG_DIR) + "/structure_quick.yaml";
  const std::string head = "base: " + base + "\nset:\n  run.time_step_fraction: [0.3, 0.4]\n  structure.travel_m: [0.1]\n";
  const std::string sweep = writeTempFile("sweep_structure.yaml", head + "  structure.steady_from_m: [0.05]\nseeds: [1]\n");
  const std::string dir = freshDirectory("sweep_structure"), out = dir + "/out", err = out + ".stderr";
  // Without the steady start the travel is refused, naming both, before anything is written.
  expectOneLineRefusal(runRidgeDem({ "sweep", writeTempFile("sweep_structure_bad.yaml", head + "seeds: [1]\n"), "--out",
                                     dir + "/bad" },
                                   "sweep_structure_bad"),
                       "set.structure.travel_m: " + base + ": structure.steady_from_m: 0.3 is outside");
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  ASSERT_EQ(runBinary({ "sweep", sweep, "--out", out, "--jobs", "1" }, err), 0) << readText(err);
  const CsvTable table = readCsv(out + "/runs.csv");
  EXPECT_EQ(table.header,
            (std::vector<std::string>{ "run.time_step_fraction", "structure.travel_m", "structure.steady_from_m",
                                       "seed", "peak_horizontal_force_n", "displacement_at_peak_m",
                                       "mean_horizontal_force_n", "peak_to_iso19906", "mean_to_iso19906",
                                       "bonds_broken", "wall_s", "status" }));
  ASSERT_EQ(table.rows.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r)
  {
    EXPECT_EQ(table.text[r][table.column("status")], "ok");
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(out + "/runs/000" + std::to_string(r) + "/summary.json"));
    EXPECT_EQ(table.at(r, "peak_horizontal_force_n"), s["peak_horizontal_force_n"].get<double>());
    EXPECT_EQ(table.at(r, "mean_horizontal_force_n"), s["mean_horizontal_force_n"].get<double>());
    EXPECT_GT(table.at(r, "peak_horizontal_force_n"), table.at(r, "mean_horizontal_force_n"));
    EXPECT_GT(table.at(r, "mean_horizontal_force_n"), 0.0);  // the cylinder is pushing through the keel
    EXPECT_EQ(s["config"]["run"]["time_step_fraction"].get<double>(), r == 0 ? 0.3 : 0.4);
  }
  EXPECT_NE(table.at(0, "peak_horizontal_force_n"), table.at(1, "peak_horizontal_force_n"));
  // One keel for the seed, and a run of the sweep is `ridge_dem structure` with its settings, to the bit.
  EXPECT_EQ(readText(out + "/runs/0001/keel.csv"), readText(out + "/keels/seed_1.csv"));
  const std::string direct = dir + "/direct";
  ASSERT_EQ(runBinary({ "structure", base, "--out", direct, "--set", "run.time_step_fraction=0.4", "--set",
                        "structure.travel_m=0.1", "--set", "structure.steady_from_m=0.05" },
                      direct + ".stderr"),
            0)
      << readText(direct + ".stderr");
  EXPECT_EQ(readText(direct + "/force.csv"), readText(out + "/runs/0001/force.csv"));
  EXPECT_EQ(nlohmann::json::parse(readText(out + "/sweep.json"))["scenario"], "structure");

  // The study's table from the sweep: each fraction's mean against the first one's.
  const std::string table_md = dir + "/table.md";
  const std::string study = "/usr/bin/python3 " + std::string(RIDGE_TEST_DATA) +
                            "/../../scripts/time_step_study.py --from-sweep " + out + " --markdown " + table_md +
                            " >" + table_md + ".log 2>&1";
  ASSERT_EQ(std::system(study.c_str()), 0) << readText(table_md + ".log");
  const std::string text = readText(table_md);
  char row[64];
  std::snprintf(row, sizeof row, "| 0.4 | 0.000294 | %.1f | ", table.at(1, "peak_horizontal_force_n") / 1e3);
  EXPECT_NE(text.find(row), std::string::npos) << text;
  EXPECT_NE(text.find("| 0.3 | 0.00022 | "), std::string::npos) << text;
}

TEST(Sweep, TheStructuresTimeStepStudyPlansAsASlurmArrayOfItsRuns)
{
  // config/studies/structure_time_step.yaml: four fractions x 250 keels, one thread a task.
  const std::string out = freshDirectory("sweep_structure_study") + "/out";
  ASSERT_EQ(runBinary({ "sweep", std::string(RIDGE_CONFIG_DIR) + "/studies/structure_time_step.yaml", "--out", out,
                        "--slurm" },
                      out + ".stderr"),
            0)
      << readText(out + ".stderr");
  const std::string script = readText(out + "/sweep.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-999\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=1\n"), std::string::npos) << script;
  const nlohmann::json plan = nlohmann::json::parse(readText(out + "/sweep.json"));
  EXPECT_EQ(plan["scenario"], "structure");
  EXPECT_EQ(plan["keel_dir"], out + "/keels");  // one keel a seed, shared by its four runs
  EXPECT_TRUE(fs::is_empty(out + "/runs"));     // planned, nothing run
}

TEST(Sweep, OneAtATimeVariesEachKeyAroundTheBaseAndRunsTheBasePointOnce)
{
  const std::string file = sweepFile("oat_sweep",
                                     "design: one_at_a_time\nset:\n  bond.strength_pa: [6.5e4, 1.3e5]\n"
                                     "  bond.disk_scale: [0.25, 0.5]\n  run.final_displacement_m: [0.05]\nseeds: [1]\n"
                                     "# the base has strength 1.3e5 and disk scale 0.5: that point once; one displacement for all\n");
  const std::string out = freshDirectory("sweep_oat") + "/out";
  ASSERT_EQ(runBinary({ "sweep", file, "--out", out, "--slurm" }, out + ".stderr"), 0) << readText(out + ".stderr");
  const nlohmann::json plan = nlohmann::json::parse(std::ifstream(out + "/sweep.json"));
  ASSERT_EQ(plan["runs"].size(), 3u);
  EXPECT_EQ(plan["runs"][0]["values"], (std::vector<std::string>{ "65000.0", "0.5", "0.05" }));
  EXPECT_EQ(plan["runs"][1]["values"], (std::vector<std::string>{ "130000.0", "0.5", "0.05" }));
  EXPECT_EQ(plan["runs"][2]["values"], (std::vector<std::string>{ "130000.0", "0.25", "0.05" }));
}

TEST(Sweep, AKeelFileOfTheSweepIsRelativeToItAndNoKeelIsPackedThen)
{
  const std::string file = sweepFile("keel_file_sweep", "set:\n  packing.file: [keels/mine.csv]\n"
                                                        "  bond.strength_pa: [1e5]\nseeds: [1]\n");
  const std::string out = freshDirectory("sweep_keel_file") + "/out";
  // The keel file is read when the sweep is planned, not when its run starts: missing, refused.
  ASSERT_EQ(runBinary({ "sweep", file, "--out", out, "--slurm" }, out + ".stderr"), 2);
  EXPECT_NE(readText(out + ".stderr").find("set.packing.file: "), std::string::npos) << readText(out + ".stderr");
  EXPECT_NE(readText(out + ".stderr").find("keels/mine.csv: no such file"), std::string::npos)
      << readText(out + ".stderr");
  EXPECT_FALSE(fs::exists(out + "/sweep.json"));
  const CliRun keel = runCli("punch", testData("punch_tiny.yaml"), { "run.final_displacement_m=0.01" }, "sweep_keel");
  ASSERT_EQ(keel.exit_code, 0) << keel.stderr_text;
  fs::create_directories(fs::path(file).parent_path() / "keels");
  fs::copy_file(keel.out_dir + "/keel.csv", fs::path(file).parent_path() / "keels/mine.csv");
  ASSERT_EQ(runBinary({ "sweep", file, "--out", out, "--slurm" }, out + ".stderr"), 0) << readText(out + ".stderr");
  const nlohmann::json plan = nlohmann::json::parse(std::ifstream(out + "/sweep.json"));
  EXPECT_EQ(plan["keel_dir"], "");  // a swept packing key: every run loads its own
  const std::string expected = "packing.file=" + (fs::path(file).parent_path() / "keels/mine.csv").string();
  const auto overrides = plan["runs"][0]["overrides"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(overrides.begin(), overrides.end(), expected), overrides.end()) << plan.dump();
}

TEST(Sweep, ASecondRunSkipsFinishedRunsAndAKilledSweepRedoesOnlyTheCutRun)
{
  const std::string out = freshDirectory("sweep_resume") + "/out";
  const std::vector<std::string> args = { "sweep", testData("sweep_resume.yaml"), "--out", out, "--jobs", "1" };
  const int group = startBinaryGroup(args, out + ".stderr1");
  // Wait until the fast first run is done and the slow second one has started, then kill it all.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (!(fs::exists(out + "/runs/0000/summary.json") && fs::exists(out + "/runs/0001/run.log")) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(-group, SIGKILL), 0);
  waitForProcess(group);
  ASSERT_TRUE(fs::exists(out + "/runs/0000/summary.json")) << readText(out + ".stderr1");
  ASSERT_FALSE(fs::exists(out + "/runs/0001/summary.json")) << "the slow run ended before the kill: the test "
                                                               "proves nothing";
  const std::string first_summary = readText(out + "/runs/0000/summary.json");

  // --collect on the cut sweep: the killed run is reported, not hidden.
  ASSERT_EQ(runBinary({ "sweep", "--collect", out }, out + ".stderr2"), 0) << readText(out + ".stderr2");
  CsvTable table = readCsv(out + "/runs.csv");
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.text[0][table.column("status")], "ok");
  EXPECT_EQ(table.text[1][table.column("status")], "not finished (see run.log)");

  ASSERT_EQ(runBinary(args, out + ".stderr3"), 0) << readText(out + ".stderr3");
  table = readCsv(out + "/runs.csv");
  EXPECT_EQ(table.text[0][table.column("status")], "ok");
  EXPECT_EQ(table.text[1][table.column("status")], "ok");
  EXPECT_EQ(readText(out + "/runs/0000/summary.json"), first_summary) << "a finished run must not run again";
  // Both runs have the same keel and displacement, only a smaller step: nearly the same peak.
  EXPECT_NEAR(table.at(1, "peak_force_n"), table.at(0, "peak_force_n"), 0.2 * table.at(0, "peak_force_n"));

  // Another sweep into the same directory is refused, nothing touched.
  const std::string other = sweepFile("other_sweep", "set: {bond.strength_pa: [1e5]}\nseeds: [1]\n");
  EXPECT_EQ(runBinary({ "sweep", other, "--out", out }, out + ".stderr4"), 2);
  EXPECT_NE(readText(out + ".stderr4").find("holds another sweep"), std::string::npos) << readText(out + ".stderr4");
}

TEST(Sweep, PathsWithQuotesSemicolonsAndDollarsAreTakenLiterally)
{
  const std::string dir = freshDirectory("sweep_odd_paths") + "/it's; a \"dir\" $(touch PWNED) `touch PWNED2`";
  for (const char* stray : { "PWNED", "PWNED2" })
    fs::remove(stray);
  fs::create_directories(dir);
  fs::copy_file(testData("punch_tiny.yaml"), dir + "/base; rm -rf x.yaml");
  std::ofstream(dir + "/sweep.yaml") << "base: \"base; rm -rf x.yaml\"\nset: {run.final_displacement_m: [0.02]}\n"
                                        "seeds: [1]\n";
  const std::string out = dir + "/out 'x'; $HOME";
  ASSERT_EQ(runBinary({ "sweep", dir + "/sweep.yaml", "--out", out }, dir + "/stderr.txt"), 0)
      << readText(dir + "/stderr.txt");
  EXPECT_EQ(readCsv(out + "/runs.csv").text.at(0).back(), "ok");
  EXPECT_TRUE(fs::exists(out + "/runs/0000/force.png")) << "gnuplot, too, must read the paths literally";
  for (const char* stray : { "PWNED", "PWNED2" })
  {
    EXPECT_FALSE(fs::exists(stray));
    EXPECT_FALSE(fs::exists(fs::path(dir).parent_path() / stray));
  }
  // The Slurm script quotes them as single words too: bash -n reads it, and a dry run of its
  // exec line (with echo in front) prints the paths unchanged.
  const std::string slurm_out = dir + "/slurm 'y'";
  ASSERT_EQ(runBinary({ "sweep", dir + "/sweep.yaml", "--out", slurm_out, "--slurm" }, dir + "/stderr.txt"), 0);
  std::string script = readText(slurm_out + "/sweep.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-0\n"), std::string::npos) << script;
  const std::size_t exec = script.find("\nexec ");
  ASSERT_NE(exec, std::string::npos);
  const std::string dry = freshDirectory("sweep_dry_run");
  std::ofstream(dry + "/dry.sh") << "SLURM_ARRAY_TASK_ID=0\nprintf '%s\\n' " << script.substr(exec + 6);
  ASSERT_EQ(std::system(("bash -n " + dry + "/dry.sh && bash " + dry + "/dry.sh > " + dry + "/words.txt").c_str()), 0);
  EXPECT_EQ(readText(dry + "/words.txt"), fs::canonical(RIDGE_DEM_BINARY).string() + "\nsweep\n--run-one\n" + slurm_out + "\n0\n");
}
}  // namespace
}  // namespace ice_ridge_dem::test

// Issue 13, items 8, 9 and 15: outputs are written under temporary names and renamed together, so
// that a failed or interrupted run leaves the previous outputs as they were; a write error (a full
// disk, here a file size limit) is an error with a non-zero exit, never a summary saying "ok"; the
// plot never runs a path as code; summaries hold no null.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
namespace fs = std::filesystem;

/// A file size limit of 16 kB for the run, its signal ignored: a write beyond it fails with EFBIG,
/// as on a full disk.
const std::string kFileSizeLimit = "trap '' XFSZ; ulimit -f 32; ";

TEST(Outputs, AWriteErrorIsAnErrorAndLeavesThePreviousOutputs)
{
  const std::string out = freshDirectory("outputs_write_error_dir");
  std::ofstream(out + "/summary.json") << "{\"previous\": true}\n";
  std::ofstream(out + "/particles.csv") << "previous\n";
  // 0.1 s written every 1e-4 s: particles.csv grows far beyond the limit.
  const CliRun run =
      runRidgeDem({ "scene", testData("pair_collision.yaml"), "--out", out, "--set", "output_interval_s=2.5e-4" },
                  "outputs_write_error", kFileSizeLimit);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("cannot write " + out + "/.particles.csv.partial: File too large"),
            std::string::npos)
      << run.stderr_text;
  EXPECT_EQ(readText(out + "/summary.json"), "{\"previous\": true}\n");
  EXPECT_EQ(readText(out + "/particles.csv"), "previous\n");
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(Outputs, APunchWriteErrorIsAnError)
{
  const std::string out = freshDirectory("outputs_punch_write_error_dir");
  // force.csv of 0.4 m at 0.5 mm per row is beyond the limit; keel.csv is not.
  const CliRun run = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--set",
                                   "run.final_displacement_m=0.4", "--set", "run.output_interval_s=0.001" },
                                 "outputs_punch_write_error", kFileSizeLimit);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("force.csv.partial: File too large"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  EXPECT_FALSE(fs::exists(out + "/keel.csv")) << "one run's outputs or none";
}

TEST(Outputs, APictureThatCannotBeWrittenIsAnErrorNamingIt)
{
  // The tiny punch's force.csv, keel.csv and summary.json fit in the limit; its 40 kB force.png
  // does not. It used to exit 0 without the picture, blaming matplotlib.
  const std::string out = freshDirectory("outputs_png_write_error_dir");
  const CliRun run =
      runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "outputs_png_write_error", kFileSizeLimit);
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("cannot write " + out + "/.force.png.partial: File too large"), std::string::npos)
      << run.stderr_text;
  EXPECT_EQ(run.stderr_text.find("matplotlib"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out + "/summary.json")) << "one run's outputs or none";
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(Outputs, AKilledRunLeavesThePreviousRunsOutputsTogether)
{
  // A long run killed as soon as its keel is packed and saved: keel.csv used to be replaced at
  // once, so a new seed's keel stood beside the old run's summary.
  const std::string out = freshDirectory("outputs_killed_dir");
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "outputs_killed_1").exit_code, 0);
  const std::string keel = readText(out + "/keel.csv"), summary = readText(out + "/summary.json");
  std::ofstream(out + "/keel.before") << keel;
  const std::string q_out = shellQuoted(out);
  const std::string run = shellQuoted(ridgeDemBinary()) + " punch " + shellQuoted(testData("punch_tiny.yaml")) +
                          " --out " + q_out + " --set run.seed=2 --set run.final_displacement_m=1.5" +
                          " --set run.indenter_velocity_mps=0.01 2>/dev/null & pid=$!; " +
                          // Wait (at most 5 min) until the new keel is saved, staged or in place.
                          "for i in $(seq 3000); do [ -e " + q_out + "/.keel.csv.partial ] && break; cmp -s " +
                          q_out + "/keel.csv " + q_out + "/keel.before || break; sleep 0.1; done; " +
                          "kill -0 $pid && kill -KILL $pid && wait $pid; echo $? > " + q_out + "/killed";
  ASSERT_EQ(std::system(("sh -c " + shellQuoted(run)).c_str()), 0);
  ASSERT_EQ(readText(out + "/killed"), "137\n") << "the run ended before it was killed";
  EXPECT_EQ(readText(out + "/keel.csv"), keel);
  EXPECT_EQ(readText(out + "/summary.json"), summary);
}

TEST(Outputs, AnUnwritableOutputDirectoryIsAClearError)
{
  const std::string file = writeTempFile("not_a_directory", "x\n");
  const CliRun run = runCli("scene", testData("pair_collision.yaml"), {}, "outputs_unwritable");
  ASSERT_EQ(run.exit_code, 0);
  const CliRun bad = runRidgeDem({ "scene", testData("pair_collision.yaml"), "--out", file + "/out" },
                                 "outputs_unwritable_run");
  EXPECT_EQ(bad.exit_code, 1) << bad.stderr_text;
  EXPECT_NE(bad.stderr_text.find("cannot create the output directory " + file + "/out"), std::string::npos)
      << bad.stderr_text;
}

TEST(Outputs, ANewRunReplacesEveryOutputOfTheOldOne)
{
  const std::string out = freshDirectory("outputs_replace_dir");
  ASSERT_EQ(runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "outputs_replace_1").exit_code, 0);
  std::ofstream(out + "/force.png") << "stale";  // as if the new run could not plot
  const CliRun second = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out, "--set", "run.seed=2" },
                                    "outputs_replace_2");
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  EXPECT_NE(readText(out + "/force.png"), "stale");
  EXPECT_NE(readText(out + "/summary.json").find("\"seed\": 2"), std::string::npos);
}

TEST(Outputs, ThePlotNeverRunsAPathAsCode)
{
  // gnuplot used to read `set output '<DIR>/force.png'` from a script built with the path: this
  // directory name closed the quote and ran a shell command.
  const std::string cwd = freshDirectory("outputs_injection");
  const std::string out = cwd + "/out'; system('touch PWNED'); x='$(touch PWNED2)";
  const CliRun run = runRidgeDem({ "punch", testData("punch_tiny.yaml"), "--out", out }, "outputs_injection_run",
                                 "cd " + shellQuoted(cwd) + " && ");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_FALSE(fs::exists(cwd + "/PWNED"));
  EXPECT_FALSE(fs::exists(cwd + "/PWNED2"));
  EXPECT_GT(fs::file_size(out + "/force.png"), 1000u) << run.stderr_text;
  std::ifstream png(out + "/force.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(Outputs, AnUnstableRunsSummaryHoldsNoNullAndTheLastGoodLedger)
{
  // Far too large a step for the stiffness: the pair meets after 12 good steps and flies apart
  // at the 13th (11.7 m/s, above max_speed_mps = 5). The summary's ledger used to be that of the
  // blown-up state (22 495 J of kinetic energy, where energy.csv ends at 1487 J).
  const CliRun run = runCli("scene", testData("pair_collision.yaml"),
                            { "time_step_s=0.004", "output_interval_s=0.004", "solver.max_speed_mps=5",
                              "particles.0.position_m=[-0.5, 0, 0]", "particles.1.position_m=[0.5, 0, 0]",
                              "particles.0.velocity_mps=[3, 0, 0]", "particles.1.velocity_mps=[-3, 0, 0]" },
                            "outputs_unstable");
  ASSERT_EQ(run.exit_code, 3) << run.stderr_text;
  const std::string text = readText(run.out_dir + "/summary.json");
  EXPECT_EQ(text.find("null"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  const nlohmann::json s = run.summary();
  EXPECT_EQ(s["status"], "unstable");
  const CsvTable energy = run.csv("energy.csv");
  ASSERT_GE(energy.rows.size(), 10u);
  EXPECT_DOUBLE_EQ(s["energy_time_s"].get<double>(), energy.last()[energy.column("time_s")]);
  EXPECT_NEAR(s["energy"]["balance_j"].get<double>(), energy.last()[energy.column("balance_j")],
              1e-6 * std::abs(energy.last()[energy.column("balance_j")]));
}
}  // namespace

/// `scene` with its particle lines in another order (`reorder` of the list of them).
std::string withParticlesReordered(const std::string& scene, void (*reorder)(std::vector<std::string>&))
{
  const std::size_t at = scene.find("particles:\n") + std::string("particles:\n").size();
  std::vector<std::string> lines;
  std::istringstream rest(scene.substr(at));
  for (std::string line; std::getline(rest, line);)
    if (line.find("- {id:") != std::string::npos)
      lines.push_back(line);
  reorder(lines);
  std::string out = scene.substr(0, at);
  for (const std::string& line : lines)
    out += line + "\n";
  return out;
}

/// The rows of a CSV after its header, by their first two fields (time and id, or the pair).
std::map<std::string, std::string> rowsByKey(const std::string& csv, int key_fields)
{
  std::map<std::string, std::string> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  for (; std::getline(in, line);)
  {
    std::size_t end = 0;
    for (int k = 0; k < key_fields; ++k)
      end = line.find(',', end) + 1;
    rows[line.substr(0, end)] = line.substr(end);
  }
  return rows;
}

// Issue 28: a scene's particles in any order run the same (the World sorts them into its own
// order) and the outputs keep the file's order and ids.
TEST(Outputs, AShuffledSceneRunsTheSameAndWritesItsParticlesInTheFilesOrder)
{
  const std::string scene = readText(example("buoyant_rise.yaml"));
  const std::string shuffled = writeTempFile("shuffled_rise.yaml", withParticlesReordered(scene, [](std::vector<std::string>& l) {
    std::shuffle(l.begin(), l.end(), std::mt19937(42));
  }));
  const std::vector<std::string> overrides{ "duration_s=0.3", "output_interval_s=0.1", "solver.threads=2" };
  const CliRun a = runCli("scene", example("buoyant_rise.yaml"), overrides, "rise_in_order");
  const CliRun b = runCli("scene", shuffled, overrides, "rise_shuffled");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  const std::string pa = readText(a.out_dir + "/particles.csv"), pb = readText(b.out_dir + "/particles.csv");
  EXPECT_EQ(rowsByKey(pa, 2), rowsByKey(pb, 2));  // every particle, every time: the same to the digit
  EXPECT_NE(pa, pb);                               // ... in another order of rows: the file's
  const CsvTable rows = b.csv("particles.csv");
  std::vector<int> ids_in_file;
  std::istringstream lines(readText(shuffled).substr(readText(shuffled).find("particles:")));
  for (std::string line; std::getline(lines, line);)
    if (const std::size_t at = line.find("{id: "); at != std::string::npos)
      ids_in_file.push_back(std::stoi(line.substr(at + 5)));
  ASSERT_EQ(ids_in_file.size(), 300u);
  for (std::size_t k = 0; k < ids_in_file.size(); ++k)
    EXPECT_EQ(static_cast<int>(rows.at(k, "id")), ids_in_file[k]) << "row " << k;
}

TEST(Outputs, AReversedBondedSceneBreaksTheSameBondsAndWritesThemByItsIds)
{
  const std::string chain = readText(testData("bonded_chain.yaml"));
  const std::string reversed = writeTempFile("reversed_chain.yaml", withParticlesReordered(chain, [](std::vector<std::string>& l) {
    std::reverse(l.begin(), l.end());
  }));
  const std::vector<std::string> overrides{ "bond.strength_pa=2e4", "duration_s=0.3" };  // the ceiling bond breaks
  const CliRun a = runCli("scene", testData("bonded_chain.yaml"), overrides, "chain_in_order");
  const CliRun b = runCli("scene", reversed, overrides, "chain_reversed");
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  ASSERT_EQ(b.exit_code, 0) << b.stderr_text;
  EXPECT_EQ(rowsByKey(readText(a.out_dir + "/particles.csv"), 2), rowsByKey(readText(b.out_dir + "/particles.csv"), 2));
  // The bonds by their pair, either way round: the same states and loads.
  const auto bonds = [](const std::string& csv) {
    std::map<std::string, std::string> out;
    for (auto [key, value] : rowsByKey(csv, 3))
    {
      std::istringstream fields(key);
      std::string t, x, y;
      std::getline(fields, t, ',');
      std::getline(fields, x, ',');
      std::getline(fields, y, ',');
      if (y != "-1" && std::stoi(x) > std::stoi(y))
        std::swap(x, y);
      out[t + "," + x + "," + y] = value;
    }
    return out;
  };
  const std::map<std::string, std::string> ba = bonds(readText(a.out_dir + "/bonds.csv"));
  EXPECT_EQ(ba, bonds(readText(b.out_dir + "/bonds.csv")));
  EXPECT_NE(readText(a.out_dir + "/bonds.csv").find(",broken,"), std::string::npos);
  // In the reversed file's order of ids: the pair (2, 1) is written 2 first.
  EXPECT_NE(readText(b.out_dir + "/bonds.csv").find(",2,1,"), std::string::npos);
}
}  // namespace ice_ridge_dem::test

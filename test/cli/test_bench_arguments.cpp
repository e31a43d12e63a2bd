// Issue 13, items 5 and 15: `ridge_dem bench` counts are whole numbers within bounds that say why
// (--threads 100000 was a SIGSEGV, --particles 1e9 packed one block, --particles abc was exit 1
// "stol"), and a packing without bonds prints no inf per bond-step; issue 11, item 6: the thread
// rows and the punch in the JSON.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace ice_ridge_dem::test
{
namespace
{
TEST(BenchArguments, BadCountsAreBadInputWithTheAllowedRange)
{
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
    { { "--threads", "100000" }, "--threads: 100000 is outside the allowed range [1, 64] (the most threads a step may use" },
    { { "--threads", "0" }, "--threads: 0 is outside the allowed range [1, 64]" },
    { { "--particles", "1e9" }, "--particles: '1e9' is not a whole number; allowed: an integer in [1, 2000000]" },
    { { "--particles", "abc" }, "--particles: 'abc' is not a whole number" },
    { { "--particles", "99999999999999999999" }, "--particles: 99999999999999999999 is outside the allowed range" },
    { { "--particles", "3000000" }, "[1, 2000000] (the bound of a punch keel" },
    { { "--steps", "-5" }, "--steps: -5 is outside the allowed range [1, 1000000000]" },
    { { "--steps", "12x" }, "--steps: '12x' is not a whole number" },
    { { "--seed", "" }, "--seed: '' is not a whole number" },
    { { "--threads", "1,,2" }, "--threads: '' is not a whole number" },
    { { "--threads", "1,two" }, "--threads: 'two' is not a whole number" },
    { { "--threads", "" }, "--threads: '' names no thread count" },
    { { "--threads" }, "unknown or incomplete argument '--threads'" },
    { { "--repeats", "0" }, "--repeats: 0 is outside the allowed range [1, 100]" },
    { { "--repeats", "101" }, "--repeats: 101 is outside the allowed range [1, 100] (a hundred rounds" },
    { { "--repeats", "2.5" }, "--repeats: '2.5' is not a whole number" },
    { { "--punch-displacement-m", "0" }, "--punch-displacement-m: '0' is not a number in (0, 1] m" },
    { { "--punch-displacement-m", "nan" }, "--punch-displacement-m: 'nan' is not a number in (0, 1] m" },
    { { "--punch", "no_such_config.yaml" }, "--punch: " },
    { { "--bogus", "1" }, "unknown or incomplete argument '--bogus'" },
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    std::vector<std::string> args = { "bench" };
    args.insert(args.end(), cases[k].first.begin(), cases[k].first.end());
    const CliRun run = runRidgeDem(args, "bench_bad_" + std::to_string(k));
    EXPECT_EQ(run.exit_code, 2) << cases[k].second << ": " << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find('\n'), run.stderr_text.size() - 1) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(cases[k].second), std::string::npos) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("bench: packing"), std::string::npos) << "nothing runs: " << run.stderr_text;
  }
}

TEST(BenchArguments, APackingWithoutBondsPrintsNoInfinity)
{
  // Three blocks under the lid touch nothing closer than the 2 cm bond gap.
  const CliRun run = runRidgeDem({ "bench", "--particles", "3", "--steps", "5", "--threads", "1" }, "bench_no_bonds");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("bonded: bonds           0"), std::string::npos) << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("n/a"), std::string::npos) << run.stdout_text;
  EXPECT_EQ(run.stdout_text.find("inf"), std::string::npos) << run.stdout_text;
  EXPECT_EQ(run.stdout_text.find("nan"), std::string::npos) << run.stdout_text;
}

TEST(BenchArguments, JsonHoldsTheFiguresItPrintsForEveryThreadCountAndThePunch)
{
  const std::string json_path = freshDirectory("bench_json") + "/bench.json";
  const CliRun run = runRidgeDem({ "bench", "--particles", "60", "--steps", "20", "--threads", "2,1,2", "--punch",
                                   testData("punch_tiny.yaml"), "--punch-displacement-m", "0.01", "--json",
                                   json_path },
                                 "bench_json_run");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(readText(json_path));
  EXPECT_EQ(j["particles"], 60);
  EXPECT_EQ(j["steps"], 20);
  // The list sorted, without repeats: one row per thread count.
  ASSERT_EQ(j["threads"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
  {
    const nlohmann::json& row = j["threads"][k];
    EXPECT_EQ(row["threads"], static_cast<int>(k + 1));
    for (const char* key : { "ns_per_particle_step", "us_per_step", "real_time_factor", "bonded_ns_per_particle_step" })
      EXPECT_GT(row[key].get<double>(), 0.0) << key;
    // The printed row and the JSON agree (one decimal printed).
    char printed[64];
    std::snprintf(printed, sizeof printed, "%7d  %8.1f", row["threads"].get<int>(),
                  row["ns_per_particle_step"].get<double>());
    EXPECT_NE(run.stdout_text.find(printed), std::string::npos) << printed << " in " << run.stdout_text;
  }
  for (const char* key : { "time_step_s", "contacts_per_particle" })
    EXPECT_GT(j[key].get<double>(), 0.0) << key;
  // The punch: the same run, so the same steps and peak, on either thread count.
  ASSERT_EQ(j["punch"].size(), 2u);
  EXPECT_GT(j["punch"][0]["steps"].get<double>(), 0.0);
  EXPECT_EQ(j["punch"][0]["steps"], j["punch"][1]["steps"]);
  EXPECT_EQ(j["punch"][0]["peak_force_n"], j["punch"][1]["peak_force_n"]);
  EXPECT_GT(j["punch"][0]["real_time_factor"].get<double>(), 0.0);
  EXPECT_FALSE(j.contains("scaling")) << "the scaling row runs on --scaling only";
}

/// The median of `rounds`, formed here for the test: the middle value, or the mean of the middle two.
double medianOfRounds(const nlohmann::json& rounds)
{
  std::vector<double> v = rounds.get<std::vector<double>>();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

TEST(BenchArguments, RepeatsTimeEveryCaseInRoundsAndReportTheMedians)
{
  // Four rounds: an even count, so a median is the mean of the middle two timings.
  const std::string json_path = freshDirectory("bench_repeats") + "/bench.json";
  const long particles = 60, steps = 20;
  const CliRun run = runRidgeDem({ "bench", "--particles", std::to_string(particles), "--steps", std::to_string(steps),
                                   "--threads", "1,2", "--repeats", "4", "--punch", testData("punch_tiny.yaml"),
                                   "--punch-displacement-m", "0.01", "--json", json_path },
                                 "bench_repeats_run");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_NE(run.stdout_text.find("repeats                 4 rounds"), std::string::npos) << run.stdout_text;
  const nlohmann::json j = nlohmann::json::parse(readText(json_path));
  EXPECT_EQ(j["repeats"], 4);
  ASSERT_EQ(j["threads"].size(), 2u);
  const double particle_steps = static_cast<double>(particles * steps);
  for (const nlohmann::json& row : j["threads"])
  {
    ASSERT_EQ(row["unbonded_round_s"].size(), 4u);
    ASSERT_EQ(row["bonded_round_s"].size(), 4u);
    EXPECT_DOUBLE_EQ(row["ns_per_particle_step"].get<double>(),
                     1e9 * medianOfRounds(row["unbonded_round_s"]) / particle_steps);
    EXPECT_DOUBLE_EQ(row["bonded_ns_per_particle_step"].get<double>(),
                     1e9 * medianOfRounds(row["bonded_round_s"]) / particle_steps);
  }
  ASSERT_EQ(j["punch"].size(), 2u);
  for (const nlohmann::json& row : j["punch"])
  {
    ASSERT_EQ(row["round_wall_s"].size(), 4u);
    EXPECT_DOUBLE_EQ(row["wall_s"].get<double>(), medianOfRounds(row["round_wall_s"]));
  }
}
}  // namespace
}  // namespace ice_ridge_dem::test

// runs.csv: one row per run of a sweep, from the runs' summary.json.
#include <filesystem>
#include <sstream>

#include "csv_writers.h"

#include "sweep_runner.h"

namespace ice_ridge_dem
{
namespace
{
namespace fs = std::filesystem;

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text)
{
  if (text.find_first_of(",\"\n\r") == std::string::npos)
    return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string jsonField(const nlohmann::json& summary, const char* key)
{
  if (!summary.contains(key))
    return "";
  const nlohmann::json& v = summary[key];
  return v.is_string() ? v.get<std::string>() : v.dump();  // dump: shortest round-trip form of a double
}
}  // namespace

std::vector<nlohmann::json> sweepSummaries(const std::string& out_dir, const SweepPlan& plan)
{
  std::vector<nlohmann::json> out;
  for (const SweepRun& run : plan.runs)
  {
    const nlohmann::json s = readJsonFile(sweepRunDir(out_dir, run.index) + "/summary.json").value_or(nlohmann::json());
    out.push_back(s.is_object() ? s : nlohmann::json());
  }
  return out;
}

int collectSweep(const std::string& out_dir, const SweepPlan& plan)
{
  const std::vector<nlohmann::json> summaries = sweepSummaries(out_dir, plan);
  const std::string path = out_dir + "/runs.csv";
  // Written whole or not at all: a full disk is an error (exit 1), never a short table.
  std::ostringstream out;
  // The scenario's own results from its summary.json, named as there.
  const std::vector<const char*> results =
      plan.scenario == Scenario::Structure
          ? std::vector<const char*>{ "peak_horizontal_force_n", "displacement_at_peak_m", "mean_horizontal_force_n",
                                      "peak_to_iso19906", "mean_to_iso19906", "bonds_broken", "wall_s" }
          : std::vector<const char*>{ "peak_force_n", "displacement_at_peak_m", "failure_mode", "bonds_broken",
                                      "plug_shear_stress_pa", "wall_s" };
  for (const std::string& key : plan.keys)
    out << csvField(key) << ",";
  out << "seed";
  for (const char* key : results)
    out << "," << key;
  out << ",status\n";
  int missing = 0;
  for (const SweepRun& run : plan.runs)
  {
    const nlohmann::json& s = summaries[static_cast<std::size_t>(run.index)];
    for (const std::string& value : run.values)
      out << csvField(value) << ",";
    out << run.seed;
    for (const char* key : results)
      out << "," << csvField(jsonField(s, key));
    std::string status = jsonField(s, "status");
    if (s.is_null())
    {
      ++missing;
      status = fs::exists(sweepRunDir(out_dir, run.index) + "/run.log") ? "not finished (see run.log)" : "not run";
    }
    out << "," << csvField(status) << "\n";
  }
  replaceFile(path, out.str());
  return missing;
}
}  // namespace ice_ridge_dem

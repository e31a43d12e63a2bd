#include "sweep_plan.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/file_read.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "run_job.h"

namespace ice_ridge_dem
{
namespace
{
namespace fs = std::filesystem;

std::vector<std::string> splitDotted(const std::string& key)
{
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1)
    parts.push_back(key.substr(start, dot - start));
  parts.push_back(key.substr(start));
  return parts;
}

/// The value of a dotted key in a resolved config (a const walk: it adds nothing to the tree).
std::string resolvedValue(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t depth = 0)
{
  if (!node.IsDefined())
    return "";
  if (depth == parts.size())
    return node.IsScalar() ? node.Scalar() : std::string();
  if (!node.IsMap() || !node[parts[depth]])
    return "";
  return resolvedValue(node[parts[depth]], parts, depth + 1);
}

/// Loads the base (a punch or a structure config) with the overrides; a ConfigError is re-thrown
/// naming the sweep file and `key`.
RunConfig loadRun(const SweepGrid& grid, const std::vector<std::string>& overrides, const std::string& error_file,
                  const std::string& key)
{
  try
  {
    RunConfig config = loadRunFile(grid.base_config, overrides);
    checkReplayable(config, grid.base_config);  // as ridge_dem punch or structure would
    return config;
  }
  catch (const ConfigError& e)
  {
    throw ConfigError(error_file, key, e.what());
  }
}

/// The value combinations: every grid point, or one key at a time (-1: the base's value; a key
/// with a single value is a setting of every run, not a point of its own).
std::vector<std::vector<int>> combinations(const SweepGrid& grid)
{
  std::vector<std::vector<int>> out;
  const std::size_t n = grid.keys.size();
  if (grid.one_at_a_time)
  {
    std::vector<int> fixed(n, -1);
    for (std::size_t k = 0; k < n; ++k)
      if (grid.values[k].size() == 1)
        fixed[k] = 0;
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t v = 0; v < grid.values[k].size() && grid.values[k].size() > 1; ++v)
      {
        std::vector<int> combo = fixed;
        combo[k] = static_cast<int>(v);
        out.push_back(combo);
      }
    if (out.empty())
      out.push_back(fixed);
    return out;
  }
  std::vector<int> combo(n, 0);
  while (true)
  {
    out.push_back(combo);
    if (out.size() > static_cast<std::size_t>(kMaxSweepRuns))
      return out;  // the caller rejects it; stop before the product grows further
    std::size_t k = n;
    while (k > 0 && ++combo[k - 1] == static_cast<int>(grid.values[k - 1].size()))
      combo[--k] = 0;
    if (k == 0)
      return out;
  }
}
}  // namespace

std::string configValue(const RunConfig& config, const std::string& dotted_key)
{
  return resolvedValue(config.toYaml(), splitDotted(dotted_key));
}

bool keyChangesTheKeel(const std::string& key)
{
  for (const char* prefix : { "material.", "water.", "geometry.", "packing." })
    if (key.rfind(prefix, 0) == 0)
      return true;
  return false;
}

SweepGrid readSweepFile(const std::string& file)
{
  const YAML::Node root = loadYamlFile(file);
  const YamlMap top(root, file, "");
  for (const char* key : { "base", "set", "seeds", "design" })
    top.accept(key);
  top.finish();  // a misspelt key first, with its "did you mean", before it is missed as required
  SweepGrid grid;
  if (!top.has("base"))
    top.fail("base", "missing required key: the punch or structure config the sweep starts from");
  const fs::path base = top.text("base", "");
  grid.base_config = (base.is_absolute() ? base : fs::absolute(file).parent_path() / base).lexically_normal().string();
  if (!fs::is_regular_file(grid.base_config))
    top.fail("base", "cannot read the config " + grid.base_config);
  grid.one_at_a_time = top.choice("design", { "grid", "one_at_a_time" }, "grid") == "one_at_a_time";

  const YamlMap set = top.map("set");
  for (const auto& entry : root["set"])
  {
    const std::string key = entry.first.as<std::string>();
    if (key == "run.seed")
      set.fail(key, "the seeds are the sweep's own key: list them under 'seeds'");
    const std::vector<YAML::Node> values = set.sequence(key);
    if (values.empty())
      set.fail(key, "an empty list: give at least one value");
    if (values.size() > static_cast<std::size_t>(kMaxSweepValues))
      set.fail(key, std::to_string(values.size()) + " values, at most " + std::to_string(kMaxSweepValues) + " allowed");
    std::vector<std::string> texts;
    for (std::size_t v = 0; v < values.size(); ++v)
    {
      if (!values[v].IsScalar())
        set.fail(key, "value " + std::to_string(v + 1) + " is not a single value");
      // A keel file, like the base, is relative to the sweep file (the tasks may start elsewhere).
      // Each value is kept as YAML text that reads back as the same value (an override is
      // parsed as YAML: a path with " #" in it must come back whole).
      const fs::path text = values[v].Scalar();
      const bool relative_file = key == "packing.file" && !text.empty() && text.is_relative();
      const YAML::Node value =
          relative_file ? YAML::Node((fs::absolute(file).parent_path() / text).lexically_normal().string()) : values[v];
      texts.push_back(yamlText(value));
    }
    grid.keys.push_back(key);
    grid.values.push_back(texts);
  }
  if (grid.keys.empty())
    top.fail("set", "no keys to sweep: give at least one dotted key with a list of values");
  if (grid.keys.size() > static_cast<std::size_t>(kMaxSweepKeys))
    top.fail("set", std::to_string(grid.keys.size()) + " keys, at most " + std::to_string(kMaxSweepKeys) + " allowed");

  if (!top.has("seeds"))
    top.fail("seeds", "missing required key: a list of seeds, e.g. [1, 2, 3]");
  const std::vector<YAML::Node> seeds = top.sequence("seeds");
  if (seeds.empty() || seeds.size() > static_cast<std::size_t>(kMaxSweepSeeds))
    top.fail("seeds", std::to_string(seeds.size()) + " seeds: give 1 to " + std::to_string(kMaxSweepSeeds));
  for (const YAML::Node& node : seeds)
  {
    long seed = -1;
    if (!node.IsScalar() || !YAML::convert<long>::decode(node, seed) || seed < 0 || seed > kMaxSeed)
      top.fail("seeds", "'" + (node.IsScalar() ? node.Scalar() : std::string("a list")) +
                            "' is not an integer in [0, " + std::to_string(kMaxSeed) + "]");
    if (std::find(grid.seeds.begin(), grid.seeds.end(), static_cast<std::uint64_t>(seed)) != grid.seeds.end())
      top.fail("seeds", std::to_string(seed) + " is listed twice");
    grid.seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  return grid;
}

std::string configFileHash(const std::string& path)
{
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a64(readRegularFile(path, file_bounds::kConfig))));
  return hex;
}

SweepPlan makeSweepPlan(const SweepGrid& grid, const std::string& error_file, const std::string& keel_dir)
{
  SweepPlan plan;
  plan.base_config = grid.base_config;
  try
  {
    plan.base_config_hash = configFileHash(grid.base_config);
  }
  catch (const FileReadError& e)
  {
    throw ConfigError(error_file, "base", e.what());
  }
  plan.keys = grid.keys;
  const RunConfig base = loadRun(grid, grid.base_overrides, error_file, "base");
  plan.scenario = base.scenario();
  try
  {
    readConfiguredKeel(base.keel(), base.packingFile(), grid.base_config);  // the base's own keel file, checked now too
  }
  catch (const ConfigError& e)
  {
    throw ConfigError(error_file, "base", e.what());
  }
  const bool keel_changes = std::any_of(grid.keys.begin(), grid.keys.end(), keyChangesTheKeel);
  plan.keel_dir = keel_changes || !base.packingFile().empty() ? std::string() : keel_dir;

  // The sweep's settings (its one-value keys, set in every run) together on the base, so that a
  // key whose range depends on another (structure.steady_from_m below structure.travel_m) is
  // checked against the value its runs have; when they fail, the one without which the others
  // load is named.
  const auto settingsWithout = [&](std::size_t skip) {
    std::vector<std::string> settings = grid.base_overrides;
    for (std::size_t j = 0; j < grid.keys.size(); ++j)
      if (j != skip && grid.values[j].size() == 1)
        settings.push_back(grid.keys[j] + "=" + grid.values[j][0]);
    return settings;
  };
  const auto loads = [&](const std::vector<std::string>& overrides) {
    try
    {
      loadRun(grid, overrides, error_file, "set");
      return true;
    }
    catch (const ConfigError&)
    {
      return false;
    }
  };
  const std::vector<std::string> settings = settingsWithout(grid.keys.size());
  if (!loads(settings))
  {
    for (std::size_t j = 0; j < grid.keys.size(); ++j)
      if (grid.values[j].size() == 1 && loads(settingsWithout(j)))
        loadRun(grid, settings, error_file, "set." + grid.keys[j]);  // throws, naming the setting
    loadRun(grid, settings, error_file, "set");  // throws: the settings do not load together
  }
  // Then each value on them, so that a bad value is reported with its own key.
  for (std::size_t k = 0; k < grid.keys.size(); ++k)
  {
    std::set<std::string> seen;
    for (const std::string& value : grid.values[k])
    {
      std::vector<std::string> overrides = settings;
      overrides.push_back(grid.keys[k] + "=" + value);
      const RunConfig config = loadRun(grid, overrides, error_file, "set." + grid.keys[k]);
      if (grid.keys[k] == "packing.file")  // read and checked now, not when its run starts
        try
        {
          readConfiguredKeel(config.keel(), config.packingFile(), error_file);
        }
        catch (const ConfigError& e)
        {
          throw ConfigError(error_file, "set.packing.file", e.what());
        }
      const std::string resolved = configValue(config, grid.keys[k]);
      if (resolved.empty())
        throw ConfigError(error_file, "set." + grid.keys[k],
                          std::string("not a single value of the ") + config.name() + " config");
      if (!seen.insert(resolved).second)
        throw ConfigError(error_file, "set." + grid.keys[k], "the value " + value + " is listed twice");
    }
  }

  const std::vector<std::vector<int>> combos = combinations(grid);
  if (combos.size() * grid.seeds.size() > static_cast<std::size_t>(kMaxSweepRuns))
    throw ConfigError(error_file, "set", "more than " + std::to_string(kMaxSweepRuns) + " runs (values x seeds)");
  std::set<std::string> resolved_configs;  // one_at_a_time: the base point once, not once per key
  for (const std::vector<int>& combo : combos)
  {
    std::vector<std::string> overrides = grid.base_overrides;
    for (std::size_t k = 0; k < grid.keys.size(); ++k)
      if (combo[k] >= 0)
        overrides.push_back(grid.keys[k] + "=" + grid.values[k][static_cast<std::size_t>(combo[k])]);
    const RunConfig config = loadRun(grid, overrides, error_file, "set");
    plan.threads_per_run = std::max(plan.threads_per_run, config.keel().threads);
    const YAML::Node resolved = config.toYaml();
    if (!resolved_configs.insert(YAML::Dump(resolved)).second)
      continue;
    std::vector<std::string> values;
    for (const std::string& key : grid.keys)
      values.push_back(resolvedValue(resolved, splitDotted(key)));
    for (const std::uint64_t seed : grid.seeds)
    {
      SweepRun run;
      run.index = static_cast<int>(plan.runs.size());
      run.seed = seed;
      run.values = values;
      run.overrides = overrides;
      run.overrides.push_back("run.seed=" + std::to_string(seed));
      plan.runs.push_back(run);
    }
  }
  return plan;
}

nlohmann::json sweepPlanToJson(const SweepPlan& plan)
{
  nlohmann::json runs = nlohmann::json::array();
  for (const SweepRun& run : plan.runs)
    runs.push_back({ { "index", run.index }, { "seed", run.seed }, { "values", run.values },
                     { "overrides", run.overrides } });
  return { { "base_config", plan.base_config },     { "scenario", scenarioName(plan.scenario) },
           { "base_config_hash", plan.base_config_hash },
           { "keys", plan.keys },               { "keel_dir", plan.keel_dir },
           { "threads_per_run", plan.threads_per_run }, { "runs", runs } };
}

SweepPlan sweepPlanFromJson(const nlohmann::json& json, const std::string& file)
{
  const auto corrupt = [&](const std::string& what) { return ConfigError(file, "", "not a sweep plan: " + what); };
  SweepPlan plan;
  try
  {
    if (!json.is_object())
      throw corrupt("not a JSON object");
    plan.base_config = json.at("base_config").get<std::string>();
    plan.base_config_hash = json.at("base_config_hash").get<std::string>();
    // A plan written before sweeps took structure configs has no scenario: a punch sweep.
    const std::string scenario = json.value("scenario", std::string("punch"));
    if (scenario != "punch" && scenario != "structure")
      throw corrupt("its scenario '" + scenario + "' is neither punch nor structure");
    plan.scenario = scenario == "structure" ? Scenario::Structure : Scenario::Punch;
    plan.keys = json.at("keys").get<std::vector<std::string>>();
    plan.keel_dir = json.at("keel_dir").get<std::string>();
    plan.threads_per_run = json.at("threads_per_run").get<int>();
    if (plan.threads_per_run < 1 || plan.threads_per_run > kMaxThreads)
      throw corrupt("threads_per_run " + std::to_string(plan.threads_per_run) + " is outside [1, " +
                    std::to_string(kMaxThreads) + "]");
    if (plan.keys.empty() || plan.keys.size() > static_cast<std::size_t>(kMaxSweepKeys))
      throw corrupt(std::to_string(plan.keys.size()) + " keys");
    const nlohmann::json& runs = json.at("runs");
    if (!runs.is_array() || runs.empty() || runs.size() > static_cast<std::size_t>(kMaxSweepRuns))
      throw corrupt("its runs are not a list of 1 to " + std::to_string(kMaxSweepRuns));
    for (const nlohmann::json& entry : runs)
    {
      SweepRun run;
      run.index = entry.at("index").get<int>();
      run.seed = entry.at("seed").get<std::uint64_t>();
      run.values = entry.at("values").get<std::vector<std::string>>();
      run.overrides = entry.at("overrides").get<std::vector<std::string>>();
      if (run.index != static_cast<int>(plan.runs.size()))
        throw corrupt("run " + std::to_string(plan.runs.size()) + " has the index " + std::to_string(run.index));
      if (run.values.size() != plan.keys.size())
        throw corrupt("run " + std::to_string(run.index) + " has " + std::to_string(run.values.size()) +
                      " values for " + std::to_string(plan.keys.size()) + " keys");
      plan.runs.push_back(run);
    }
  }
  catch (const nlohmann::json::exception& e)
  {
    throw corrupt(e.what());
  }
  return plan;
}
}  // namespace ice_ridge_dem

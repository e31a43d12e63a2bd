#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ice_ridge_dem/config/run_config.h"

namespace ice_ridge_dem
{
/// Upper bounds of what a sweep file may ask for (a 1000-run study of the paper keel takes about
/// seven hours on two cores; Slurm's default MaxArraySize is 1001). The seeds may use every run:
/// a chaotic scenario is judged on the means of 250 seeds a point (docs/time_step_study.md).
constexpr int kMaxSweepRuns = 1000;
constexpr int kMaxSweepKeys = 8;
constexpr int kMaxSweepValues = 100;
constexpr int kMaxSweepSeeds = kMaxSweepRuns;
constexpr long kMaxSeed = 2147483647L;

/// What to run: a base punch or structure config, the values per dotted key and the seeds.
struct SweepGrid
{
  std::string base_config;                  ///< absolute path of the punch or structure config
  std::vector<std::string> base_overrides;  ///< applied first ("key=value", as --set)
  std::vector<std::string> keys;            ///< dotted keys of the base config
  std::vector<std::vector<std::string>> values;  ///< per key, its values as YAML scalars
  std::vector<std::uint64_t> seeds;
  /// Vary one key at a time, the others at the base's value (keys with a single value set every run);
  /// else the full grid.
  bool one_at_a_time = false;
};

/// One run of a sweep.
struct SweepRun
{
  int index = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;     ///< per swept key, its resolved value (as summary.json's config has it)
  std::vector<std::string> overrides;  ///< base overrides, swept keys and run.seed, as --set
};

/// The runs of a sweep, each validated against the base config. Seeds vary fastest, so the first
/// jobs of a sweep are its distinct seeds (each packs its keel once when keels are shared).
struct SweepPlan
{
  std::string base_config;
  Scenario scenario = Scenario::Punch;  ///< the base's: every run is a `ridge_dem punch` or `structure` run
  /// FNV-1a of the base config's bytes when the sweep was planned: a sweep resumed after the
  /// base was edited would mix two configs in one table, and is refused instead.
  std::string base_config_hash;
  std::vector<std::string> keys;
  std::vector<SweepRun> runs;
  std::string keel_dir;  ///< where the one keel per seed is kept; "" when every run packs its own
  int threads_per_run = 1;
};

/// The value of a dotted key in a resolved config, as summary.json's config has it; "" when the
/// key is not a single value of it.
std::string configValue(const RunConfig& config, const std::string& dotted_key);

/// Whether runs that differ only in `key` can share one packed keel per seed: the packing reads
/// the material, the water, the geometry, the packing keys and the seed, nothing else.
bool keyChangesTheKeel(const std::string& key);

/// Reads and validates a sweep file (keys `base`, `set`, `seeds`, optional `design: grid |
/// one_at_a_time`); throws ConfigError naming the file and the key.
SweepGrid readSweepFile(const std::string& file);

/// The runs of a grid, each config loaded and validated; a bad value throws ConfigError naming
/// `error_file` and the key. `keel_dir` is used when no swept key changes the keel and the base
/// config does not load a keel of its own.
SweepPlan makeSweepPlan(const SweepGrid& grid, const std::string& error_file, const std::string& keel_dir);

nlohmann::json sweepPlanToJson(const SweepPlan& plan);
/// The plan of a sweep.json, checked: throws ConfigError naming `file` when it is not one (a
/// missing or mistyped field, run indices out of order, a run's values not one per key).
SweepPlan sweepPlanFromJson(const nlohmann::json& json, const std::string& file);
/// The hash of a base config file as a plan records it (base_config_hash).
std::string configFileHash(const std::string& path);
}  // namespace ice_ridge_dem

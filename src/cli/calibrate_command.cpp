// ridge_dem calibrate: the value of one config key whose seed-mean peak meets a measured peak.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calibration.h"
#include "cli_options.h"
#include "commands.h"
#include "csv_writers.h"
#include "dir_lock.h"
#include "run_job.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "sweep_runner.h"

namespace ice_ridge_dem
{
namespace
{
namespace fs = std::filesystem;

constexpr int kMaxCalibrationSteps = 12;

struct CalibrateCommandLine
{
  std::string config;
  std::string out_dir;
  std::string parameter = "bond.strength_pa";
  double target_peak_n = 0.0;
  double tolerance = 0.03;
  std::vector<std::uint64_t> seeds = { 1, 2, 3 };
  std::vector<std::string> overrides;
  int jobs = 0;
};

CalibrateCommandLine parseCalibrateCommandLine(const std::vector<std::string>& args)
{
  CalibrateCommandLine cmd;
  refuseRepeatedOptions(args);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--out")
      cmd.out_dir = optionValue(args, k);
    else if (args[k] == "--target-peak-n")
      cmd.target_peak_n = parseNumberOption("--target-peak-n", optionValue(args, k), 0.0, 1e10);
    else if (args[k] == "--parameter")
      cmd.parameter = optionValue(args, k);
    else if (args[k] == "--seeds")
      cmd.seeds = parseSeedsOption("--seeds", optionValue(args, k));
    else if (args[k] == "--tolerance")
      cmd.tolerance = parseNumberOption("--tolerance", optionValue(args, k), 0.0, 0.5);
    else if (args[k] == "--set")
      cmd.overrides.push_back(optionValue(args, k));
    else if (args[k] == "--jobs")
      cmd.jobs = static_cast<int>(parseIntegerOption("--jobs", optionValue(args, k), 1, kMaxSweepJobs));
    else if (cmd.config.empty() && args[k].rfind("--", 0) != 0)
      cmd.config = args[k];
    else
      throw ConfigError("command line", args[k], "unknown argument");
  }
  if (cmd.config.empty() || cmd.out_dir.empty() || cmd.target_peak_n <= 0.0)
    throw ConfigError("command line", "", "expected CONFIG.yaml --target-peak-n F --out DIR");
  return cmd;
}

/// The parameter's value in the config (with its overrides): a positive number, or a ConfigError.
double startingValue(const CalibrateCommandLine& cmd)
{
  const PunchConfig config = loadPunchFile(cmd.config, cmd.overrides);
  checkReplayable(config.spec.drive, config.command_file, cmd.config);  // before any keel is packed
  const std::string text = configValue(RunConfig(config), cmd.parameter);
  if (text.empty())  // not a key: let the config's reader say so, with its "did you mean"
  {
    std::vector<std::string> probe = cmd.overrides;
    probe.push_back(cmd.parameter + "=1");
    loadPunchFile(cmd.config, probe);
    throw ConfigError(cmd.config, cmd.parameter, "not a single value of the punch config");
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !(v > 0.0) || !std::isfinite(v))
    throw ConfigError(cmd.config, cmd.parameter, "'" + text + "' is not a positive number to calibrate");
  // The resolved config writes every real with a point or an exponent (1.0e+05, 2.0): a bare
  // integer is a count or a seed, which the secant's steps (5.068) cannot take.
  if (text.find_first_of(".eE") == std::string::npos)
    throw ConfigError(cmd.config, cmd.parameter,
                      "an integer key (" + text + "); --parameter needs a real-valued key such as bond.strength_pa");
  return v;
}

/// What a calibration is of (DIR/calibration_plan.json): a rerun of the same command into its DIR
/// goes on from its finished steps, any other calibration there is refused.
nlohmann::json calibrationPlan(const CalibrateCommandLine& cmd)
{
  const std::string config = fs::absolute(cmd.config).lexically_normal().string();
  return { { "config", config },           { "config_hash", configFileHash(config) },
           { "overrides", cmd.overrides }, { "parameter", cmd.parameter },
           { "target_peak_n", cmd.target_peak_n }, { "tolerance", cmd.tolerance },
           { "seeds", cmd.seeds } };
}

/// Why DIR cannot take this calibration ("" when it can: a new DIR, or one of the same
/// calibration cut before its answer).
std::string whyNotInto(const std::string& out_dir, const nlohmann::json& plan)
{
  std::error_code ec;
  if (fs::exists(out_dir + "/calibration.json", ec))
    return "holds a finished calibration (calibration.json): give another --out, or remove it to calibrate again";
  const std::string plan_path = out_dir + "/calibration_plan.json";
  if (fs::exists(plan_path, ec))
  {
    std::string why;
    const std::optional<nlohmann::json> old = readJsonFile(plan_path, &why);
    if (!old)
      return "holds a calibration_plan.json that cannot be read (" + why + ")";
    if (*old != plan)
      return "holds another calibration (of " + old->value("parameter", std::string("?")) + " to a peak of " +
             old->value("target_peak_n", nlohmann::json()).dump() + " N; its plan differs from this one, or its "
             "config was edited): give another --out";
    return "";
  }
  if (fs::exists(out_dir + "/steps", ec))
    return "holds calibration steps without a calibration_plan.json: give another --out";
  return "";
}

struct StepResult
{
  CalibrationPoint point;
  double peak_min_n = 0.0, peak_max_n = 0.0;
  std::vector<std::string> failure_modes;
};
}  // namespace

int runCalibrateCommand(const std::vector<std::string>& args)
{
  CalibrateCommandLine cmd;
  double value = 0.0;
  try
  {
    cmd = parseCalibrateCommandLine(args);
    value = startingValue(cmd);
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem calibrate: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string out_dir = fs::absolute(cmd.out_dir).lexically_normal().string();
  fs::create_directories(out_dir);
  // One calibration per directory, never two at once: its steps' sweeps and its answer would mix.
  const DirectoryLock lock(out_dir, "ridge_dem calibrate " + cmd.config + " --out " + out_dir);
  const nlohmann::json calibration_plan = calibrationPlan(cmd);
  if (const std::string why = whyNotInto(out_dir, calibration_plan); !why.empty())
  {
    std::fprintf(stderr, "ridge_dem calibrate: --out %s %s\n", out_dir.c_str(), why.c_str());
    return kExitBadInput;
  }
  replaceFile(out_dir + "/calibration_plan.json", calibration_plan.dump(1) + "\n");
  nlohmann::json runs = nlohmann::json::array(), steps = nlohmann::json::array();
  std::vector<CalibrationPoint> points;
  std::vector<StepResult> results;
  bool converged = false;
  for (int step = 0; step < kMaxCalibrationSteps && !converged; ++step)
  {
    SweepGrid grid{ fs::absolute(cmd.config).lexically_normal().string(), cmd.overrides, { cmd.parameter },
                    { { shortestNumber(value) } }, cmd.seeds, false };
    char name[16];
    std::snprintf(name, sizeof name, "/steps/%02d", step);
    const std::string step_dir = out_dir + name;
    SweepPlan plan;
    try
    {
      plan = makeSweepPlan(grid, cmd.config, out_dir + "/keels");
      writeSweepPlan(step_dir, plan);
    }
    catch (const ConfigError& e)
    {
      std::fprintf(stderr, "ridge_dem calibrate: step %d left the allowed values: %s\n", step, e.what());
      break;
    }
    if (runSweepLocal(step_dir, plan, cmd.jobs > 0 ? cmd.jobs : defaultJobs(plan.threads_per_run)) != kExitOk)
    {
      std::fprintf(stderr, "ridge_dem calibrate: a run of step %d failed; see %s/runs.csv\n", step, step_dir.c_str());
      return kExitFailure;
    }
    StepResult result;
    result.point.value = value;
    result.peak_min_n = 1e300;
    result.peak_max_n = -1e300;
    for (const nlohmann::json& s : sweepSummaries(step_dir, plan))
    {
      const double peak = s.at("peak_force_n").get<double>();
      result.point.peak_mean_n += peak / static_cast<double>(cmd.seeds.size());
      result.peak_min_n = std::min(result.peak_min_n, peak);
      result.peak_max_n = std::max(result.peak_max_n, peak);
      result.failure_modes.push_back(s.at("failure_mode").get<std::string>());
      runs.push_back({ { "value", value }, { "seed", s.at("seed") }, { "peak_force_n", peak },
                       { "failure_mode", s.at("failure_mode") } });
    }
    steps.push_back({ { "value", value }, { "peak_mean_n", result.point.peak_mean_n },
                      { "peak_min_n", result.peak_min_n }, { "peak_max_n", result.peak_max_n } });
    points.push_back(result.point);
    results.push_back(result);
    const double off = result.point.peak_mean_n / cmd.target_peak_n - 1.0;
    converged = std::abs(off) <= cmd.tolerance;
    std::fprintf(stderr, "ridge_dem calibrate: step %d: %s = %s: seed-mean peak %.1f kN (%.1f to %.1f), %+.1f %%\n",
                 step, cmd.parameter.c_str(), shortestNumber(value).c_str(), result.point.peak_mean_n / 1e3,
                 result.peak_min_n / 1e3, result.peak_max_n / 1e3, 100.0 * off);
    if (!converged)
      value = nextCalibrationValue(points, cmd.target_peak_n);
  }
  if (results.empty())
    return kExitFailure;
  // The answer: the last step when it converged, else the step closest to the target.
  const StepResult& best = converged ? results.back()
                                     : *std::min_element(results.begin(), results.end(), [&](auto& a, auto& b) {
                                         return std::abs(a.point.peak_mean_n - cmd.target_peak_n) <
                                                std::abs(b.point.peak_mean_n - cmd.target_peak_n);
                                       });
  const nlohmann::json report = { { "parameter", cmd.parameter },       { "value", best.point.value },
                                  { "target_peak_n", cmd.target_peak_n }, { "tolerance", cmd.tolerance },
                                  { "converged", converged },           { "peak_mean_n", best.point.peak_mean_n },
                                  { "peak_min_n", best.peak_min_n },    { "peak_max_n", best.peak_max_n },
                                  { "seeds", cmd.seeds },               { "failure_modes", best.failure_modes },
                                  { "steps", steps },                   { "runs", runs } };
  replaceFile(out_dir + "/calibration.json", report.dump(2) + "\n");
  std::fprintf(stderr, "ridge_dem calibrate: %s %s = %s (seed-mean peak %.1f kN, target %.1f kN); %s/calibration.json\n",
               converged ? "converged:" : "NOT converged, closest:", cmd.parameter.c_str(),
               shortestNumber(best.point.value).c_str(), best.point.peak_mean_n / 1e3, cmd.target_peak_n / 1e3,
               out_dir.c_str());
  return converged ? kExitOk : kExitFailure;
}
}  // namespace ice_ridge_dem

// ridge_dem sweep: a grid of punch runs over seeds, through GNU parallel or a Slurm job array.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_options.h"
#include "commands.h"
#include "dir_lock.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "sweep_runner.h"

namespace ice_ridge_dem
{
namespace
{
namespace fs = std::filesystem;

struct SweepCommandLine
{
  std::string sweep_file;
  std::string out_dir;
  std::string collect_dir;
  std::string task_dir;
  int task_index = -1;
  int jobs = 0;  ///< 0: one job per core's worth of run.threads
  bool slurm = false;
};

SweepCommandLine parseSweepCommandLine(const std::vector<std::string>& args)
{
  SweepCommandLine cmd;
  refuseRepeatedOptions(args);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--out")
      cmd.out_dir = optionValue(args, k);
    else if (args[k] == "--jobs")
      cmd.jobs = static_cast<int>(parseIntegerOption("--jobs", optionValue(args, k), 1, kMaxSweepJobs));
    else if (args[k] == "--slurm")
      cmd.slurm = true;
    else if (args[k] == "--collect")
      cmd.collect_dir = optionValue(args, k);
    else if (args[k] == "--run-one")
    {
      cmd.task_dir = optionValue(args, k);
      cmd.task_index = static_cast<int>(parseIntegerOption("--run-one", optionValue(args, k), 0, kMaxSweepRuns - 1));
    }
    else if (cmd.sweep_file.empty() && args[k].rfind("--", 0) != 0)
      cmd.sweep_file = args[k];
    else
      throw ConfigError("command line", args[k], "unknown argument");
  }
  if (!cmd.collect_dir.empty() && (cmd.jobs != 0 || cmd.slurm || !cmd.out_dir.empty()))
    throw ConfigError("command line", cmd.jobs != 0 ? "--jobs" : cmd.slurm ? "--slurm" : "--out",
                      "applies to running a sweep (SWEEP.yaml --out DIR), not to --collect DIR");
  const int modes = !cmd.sweep_file.empty() + !cmd.collect_dir.empty() + !cmd.task_dir.empty();
  if (modes != 1 || (!cmd.sweep_file.empty() && cmd.out_dir.empty()))
    throw ConfigError("command line", "", "expected SWEEP.yaml --out DIR [--jobs N] [--slurm], or --collect DIR");
  return cmd;
}

/// An absolute path: the tasks (and Slurm's nodes) may start in another directory.
std::string absolute(const std::string& path)
{
  return fs::absolute(path).lexically_normal().string();
}
}  // namespace

int runSweepCommand(const std::vector<std::string>& args)
{
  SweepCommandLine cmd;
  SweepPlan plan;
  std::string out_dir;
  // One sweep at a time in a directory (its tasks lock their own runs): a second one into the
  // same --out, or a --collect while it runs, is refused naming the first one's pid.
  std::unique_ptr<DirectoryLock> lock;
  try
  {
    cmd = parseSweepCommandLine(args);
    if (!cmd.task_dir.empty())
      return runSweepTask(absolute(cmd.task_dir), cmd.task_index);
    if (!cmd.collect_dir.empty())
    {
      out_dir = absolute(cmd.collect_dir);
      if (std::error_code ec; !fs::is_directory(out_dir, ec))
        throw ConfigError(out_dir, "", "no such directory: not a sweep directory (give the --out of a sweep)");
      lock = std::make_unique<DirectoryLock>(out_dir, "ridge_dem sweep --collect " + out_dir);
      plan = readSweepPlan(out_dir);
      const int missing = collectSweep(out_dir, plan);
      std::fprintf(stderr, "ridge_dem sweep: %zu of %zu runs done; table %s/runs.csv\n", plan.runs.size() - missing,
                   plan.runs.size(), out_dir.c_str());
      return kExitOk;
    }
    out_dir = absolute(cmd.out_dir);
    plan = makeSweepPlan(readSweepFile(cmd.sweep_file), cmd.sweep_file, out_dir + "/keels");
    fs::create_directories(out_dir);
    lock = std::make_unique<DirectoryLock>(out_dir, "ridge_dem sweep " + cmd.sweep_file + " --out " + out_dir);
    writeSweepPlan(out_dir, plan);
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem sweep: %s\n", e.what());
    return kExitBadInput;
  }
  if (cmd.slurm)
  {
    const std::string script = writeSlurmScript(out_dir, plan, cmd.jobs);
    std::printf("%s\n", script.c_str());
    std::fprintf(stderr, "ridge_dem sweep: %zu runs as a Slurm array: sbatch %s; then ridge_dem sweep --collect %s\n",
                 plan.runs.size(), script.c_str(), out_dir.c_str());
    return kExitOk;
  }
  return runSweepLocal(out_dir, plan, cmd.jobs > 0 ? cmd.jobs : defaultJobs(plan.threads_per_run));
}
}  // namespace ice_ridge_dem

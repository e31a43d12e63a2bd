// Running a sweep: one task per run, locally through GNU parallel or as a Slurm array task.
#include "sweep_runner.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <unistd.h>

#include "commands.h"
#include "csv_writers.h"
#include "dir_lock.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/file_read.h"
#include "ice_ridge_dem/engine/punch.h"
#include "packing_io.h"
#include "process.h"

namespace ice_ridge_dem
{
namespace
{
namespace fs = std::filesystem;

std::string planPath(const std::string& out_dir)
{
  return out_dir + "/sweep.json";
}

std::string selfPath()
{
  return fs::read_symlink("/proc/self/exe").string();
}

/// A word for a POSIX shell, single-quoted: nothing in it is expanded or ends the word.
std::string shellWord(const std::string& s)
{
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The seed's keel in the plan's keel directory, packed by the first task that needs it; the
/// other tasks of the seed wait on the lock and then load it.
std::string sharedKeel(const SweepPlan& plan, const SweepRun& run)
{
  const std::string keel = plan.keel_dir + "/seed_" + std::to_string(run.seed) + ".csv";
  fs::create_directories(plan.keel_dir);
  const FileLock lock(keel + ".lock");
  if (fs::exists(keel))
    return keel;
  const RunConfig config = loadRunFile(plan.base_config, run.overrides);
  std::fprintf(stderr, "ridge_dem sweep: packing the keel of seed %llu for every run of that seed...\n",
               static_cast<unsigned long long>(run.seed));
  const Keel packed = packKeel(config.keel());
  std::fprintf(stderr, "ridge_dem sweep: keel of seed %llu: %zu blocks, thickness %.2f m, porosity %.3f%s\n",
               static_cast<unsigned long long>(run.seed), packed.blockCount(), packed.thickness_m, packed.porosity,
               packed.settled ? "" : " (NOT settled)");
  if (packed.slabs.empty())
    writePackingCsv(keel + ".partial", packed.blocks);
  else
    writeSlabsCsv(keel + ".partial", packed.slabs);
  fs::rename(keel + ".partial", keel);  // a task killed while packing leaves no half keel
  return keel;
}

}  // namespace

std::string sweepRunDir(const std::string& out_dir, int index)
{
  char name[16];
  std::snprintf(name, sizeof name, "%04d", index);
  return out_dir + "/runs/" + name;
}

void writeSweepPlan(const std::string& out_dir, const SweepPlan& plan)
{
  const nlohmann::json json = sweepPlanToJson(plan);
  std::error_code ec;
  if (fs::exists(planPath(out_dir), ec))
  {
    const std::optional<nlohmann::json> old = readJsonFile(planPath(out_dir));
    if (old == json)
      return;
    nlohmann::json same_but_hash = json;
    if (old && old->is_object() && old->contains("base_config_hash"))
      same_but_hash["base_config_hash"] = (*old)["base_config_hash"];
    if (old == same_but_hash)
      throw ConfigError(planPath(out_dir), "",
                        "the base config " + plan.base_config + " changed since this sweep began (its runs ran on "
                        "the old one: a table of both would mix two configs); restore it, or give another --out");
    throw ConfigError(planPath(out_dir), "", "this directory holds another sweep; give another --out");
  }
  fs::create_directories(out_dir + "/runs");
  replaceFile(planPath(out_dir), json.dump(1) + "\n");
}

SweepPlan readSweepPlan(const std::string& out_dir)
{
  std::string why;
  const std::optional<nlohmann::json> json = readJsonFile(planPath(out_dir), &why);
  if (!json)
    throw ConfigError(planPath(out_dir), "", "cannot read it: " + why + " (not a sweep directory?)");
  return sweepPlanFromJson(*json, planPath(out_dir));
}

int runSweepTask(const std::string& out_dir, int index)
{
  const SweepPlan plan = readSweepPlan(out_dir);
  if (index < 0 || index >= static_cast<int>(plan.runs.size()))
    throw ConfigError(planPath(out_dir), "", "no run " + std::to_string(index) + " (the sweep has " +
                                                 std::to_string(plan.runs.size()) + ")");
  // A task may start hours after the plan (a Slurm array): never on an edited base.
  std::string base_now;
  try
  {
    base_now = configFileHash(plan.base_config);
  }
  catch (const FileReadError& e)
  {
    throw ConfigError(planPath(out_dir), "base_config", e.what());
  }
  if (base_now != plan.base_config_hash)
    throw ConfigError(planPath(out_dir), "base_config",
                      plan.base_config + " changed since this sweep was planned: its runs would mix two configs; "
                      "restore it, or plan a new sweep into another --out");
  const SweepRun& run = plan.runs[static_cast<std::size_t>(index)];
  const std::string dir = sweepRunDir(out_dir, index);
  char label[64];
  std::snprintf(label, sizeof label, "run %d/%zu (seed %llu)", index + 1, plan.runs.size(),
                static_cast<unsigned long long>(run.seed));
  fs::create_directories(dir);
  // One task at a time per run: a sweep killed at once (SIGKILL to its process group) leaves the
  // runs GNU parallel had started going in groups of their own, and a second sweep must wait
  // for such a run rather than write the same outputs beside it.
  const std::string lock_path = dir + ".lock";
  std::unique_ptr<FileLock> lock = FileLock::tryLock(lock_path);
  if (!lock)
  {
    std::fprintf(stderr, "ridge_dem sweep: %s is still running in an earlier task (%s held); waiting for it\n",
                 label, lock_path.c_str());
    lock = std::make_unique<FileLock>(lock_path);
  }
  if (fs::exists(dir + "/summary.json"))
  {
    std::fprintf(stderr, "ridge_dem sweep: %s finished before, skipped\n", label);
    return kExitOk;
  }

  // The run's own messages go to its run.log; this task prints one line when it is done.
  const int terminal = ::dup(fileno(stderr));
  if (!std::freopen((dir + "/run.log").c_str(), "w", stderr))
    throw std::runtime_error("cannot write " + dir + "/run.log");
  CommandLine cmd{ plan.base_config, dir, run.overrides };
  int code = kExitFailure;
  try
  {
    if (!plan.keel_dir.empty())
      cmd.overrides.push_back(quotedOverride("packing.file", sharedKeel(plan, run)));
    code = plan.scenario == Scenario::Structure ? runStructureCommand(cmd) : runPunchCommand(cmd);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "ridge_dem sweep: %s\n", e.what());
  }
  std::fflush(stderr);
  ::dup2(terminal, fileno(stderr));
  ::close(terminal);

  const nlohmann::json summary = readJsonFile(dir + "/summary.json").value_or(nlohmann::json());
  if (!summary.is_object())
  {
    std::fprintf(stderr, "ridge_dem sweep: %s failed (exit %d), see %s/run.log\n", label, code, dir.c_str());
    return code == kExitOk ? kExitFailure : code;
  }
  // The scenario's peak, then what tells its runs apart: the punch's failure mode, the structure's
  // steady mean.
  const bool structure = plan.scenario == Scenario::Structure;
  char detail[64];
  if (structure)
    std::snprintf(detail, sizeof detail, "steady mean %.1f kN", summary.value("mean_horizontal_force_n", 0.0) / 1e3);
  else
    std::snprintf(detail, sizeof detail, "%s", summary.value("failure_mode", "").c_str());
  std::fprintf(stderr, "ridge_dem sweep: %s %s: peak %.1f kN at %.3f m, %s, %.1f s\n", label,
               summary.value("status", "").c_str(),
               summary.value(structure ? "peak_horizontal_force_n" : "peak_force_n", 0.0) / 1e3,
               summary.value("displacement_at_peak_m", 0.0), detail, summary.value("wall_s", 0.0));
  return kExitOk;
}

int runSweepLocal(const std::string& out_dir, const SweepPlan& plan, int jobs)
{
  const std::string tasks = out_dir + "/tasks.txt";
  {
    std::ofstream out(tasks);
    for (const SweepRun& run : plan.runs)
      out << run.index << "\n";
  }
  // -q quotes every word of the command for the shell parallel starts it with: the paths are
  // passed as they are, whatever characters they hold. --resume-failed skips the tasks the joblog
  // has as done and redoes those that failed or were killed (a task skips a finished run itself too).
  std::vector<std::string> argv = { "parallel", "--will-cite", "-q", "--jobs", std::to_string(jobs),
                                    "--joblog", out_dir + "/parallel.joblog", "--resume-failed",
                                    "--arg-file", tasks };
  if (::isatty(fileno(stderr)))
    argv.push_back("--bar");
  for (const std::string& word : { selfPath(), std::string("sweep"), std::string("--run-one"), out_dir,
                                   std::string("{}") })
    argv.push_back(word);
  std::fprintf(stderr, "ridge_dem sweep: %zu runs, %d at a time, %d thread(s) each (joblog %s/parallel.joblog)\n",
               plan.runs.size(), jobs, plan.threads_per_run, out_dir.c_str());
  // OpenMP threads that share a core wait for each other at every barrier of the step.
  const long processors = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (jobs > 1 && processors > 0 && static_cast<long>(jobs) * plan.threads_per_run > processors)
    std::fprintf(stderr,
                 "ridge_dem sweep: warning: %d jobs x %d threads is more than the %ld processors; runs that share "
                 "cores slow each other far more than in proportion: use --set run.threads=1 (or fewer jobs)\n",
                 jobs, plan.threads_per_run, processors);
  const int code = runProgram(argv);
  if (code == 127)
  {
    std::fprintf(stderr, "ridge_dem sweep: cannot start GNU parallel (Debian package 'parallel')\n");
    return kExitFailure;
  }
  const int missing = collectSweep(out_dir, plan);
  std::fprintf(stderr, "ridge_dem sweep: %zu of %zu runs done; table %s/runs.csv\n", plan.runs.size() - missing,
               plan.runs.size(), out_dir.c_str());
  return missing == 0 ? kExitOk : kExitFailure;
}

std::string writeSlurmScript(const std::string& out_dir, const SweepPlan& plan, int jobs)
{
  const std::string path = out_dir + "/sweep.sbatch";
  std::ofstream out(path);
  out << "#!/bin/bash\n"
      << "# A Slurm job array written by `ridge_dem sweep --slurm`: one run per task, into the\n"
      << "# sweep directory's runs/NNNN. Submit with `sbatch sweep.sbatch` (resubmitting skips finished\n"
      << "# runs) and build runs.csv afterwards with `ridge_dem sweep --collect DIR`.\n"
      << "#SBATCH --job-name=ridge_dem_sweep\n"
      << "#SBATCH --array=0-" << plan.runs.size() - 1 << (jobs > 0 ? "%" + std::to_string(jobs) : "") << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=" << plan.threads_per_run << "\n"
      << "exec " << shellWord(selfPath()) << " sweep --run-one " << shellWord(out_dir)
      << " \"${SLURM_ARRAY_TASK_ID}\"\n";
  out.close();
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return path;
}
}  // namespace ice_ridge_dem

#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_plan.h"

namespace ice_ridge_dem
{
/// Upper bound of --jobs.
constexpr int kMaxSweepJobs = 64;

/// DIR/runs/0007: one run's directory (its summary.json, force.csv, keel.csv and run.log).
std::string sweepRunDir(const std::string& out_dir, int index);

/// Writes DIR/sweep.json (the plan every task reads). A DIR that holds another sweep is a
/// ConfigError: resuming is for the same plan only.
void writeSweepPlan(const std::string& out_dir, const SweepPlan& plan);
SweepPlan readSweepPlan(const std::string& out_dir);

/// One task of a sweep (`ridge_dem sweep --run-one DIR INDEX`, run by GNU parallel or a Slurm array
/// task): skips a finished run, packs (or waits for) the seed's shared keel, runs the punch with its
/// log in the run's run.log and prints one line. Returns 0 when the run has its summary.json.
int runSweepTask(const std::string& out_dir, int index);

/// Runs every unfinished task through GNU parallel with `jobs` jobs (a joblog, resumable), then
/// collects. Returns the exit code: 0 when every run has its summary.
int runSweepLocal(const std::string& out_dir, const SweepPlan& plan, int jobs);

/// DIR/sweep.sbatch: a Slurm job array, one task per run (at most `jobs` at once when jobs > 0).
std::string writeSlurmScript(const std::string& out_dir, const SweepPlan& plan, int jobs);

/// The result of each run (its summary.json, or null when it has none), in run order.
std::vector<nlohmann::json> sweepSummaries(const std::string& out_dir, const SweepPlan& plan);

/// Writes DIR/runs.csv from the runs' summaries; returns the number of runs without a summary.
int collectSweep(const std::string& out_dir, const SweepPlan& plan);
}  // namespace ice_ridge_dem

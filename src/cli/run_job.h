#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/engine/driven_run.h"
#include "punch_snapshots.h"

namespace ice_ridge_dem
{
class OutputSet;

/// A driven run of `ridge_dem punch`, `ridge_dem structure` or `ridge_dem resume`: what the run
/// needs besides the DrivenRun to go on and to write its outputs as an uninterrupted run would.
struct RunJob
{
  RunConfig config;
  std::string input;                   ///< the config file (messages)
  std::string out_dir;
  Keel keel;                           ///< keel.csv and the summary's keel figures
  bool keel_loaded = false;            ///< from packing.file (or packed)
  double packing_wall_s = 0.0;
  double run_wall_s = 0.0;             ///< wall time the run took before this process (resume)
  double checkpoint_interval_s = 0.0;  ///< wall time between checkpoints; 0: none
  bool snapshots = false;              ///< --snapshots (a structure run always takes them, for its pictures)
  bool vtk = false;                    ///< --vtk: DIR/vtk, a ParaView series of every output sample
};

/// The outputs of a run of `scenario` in DIR (OutputSet's names).
std::vector<std::string> runOutputNames(Scenario scenario);

/// The checkpoint of a run in DIR.
std::string checkpointPath(const std::string& out_dir);

/// A run's checkpoint payload: the setup (kind, scenario, resolved config and its hash, keel),
/// the job, the snapshots so far and the run (DrivenRun::saveState).
std::string runCheckpointPayload(const RunJob& job, const DrivenRun& run, const PunchSnapshots& snapshots);

/// A run loaded from a checkpoint payload, ready to go on.
struct ResumedRun
{
  RunJob job;
  std::unique_ptr<DrivenRun> run;
  PunchSnapshots snapshots;
};
/// Builds the run again from the payload's config and keel and loads its state. Throws
/// StateError (or ConfigError for a config this build refuses) naming what does not fit.
ResumedRun resumeRun(const std::string& payload, const std::string& name);

/// The CLI runs headless, its commands only from drive.command_file: throws ConfigError (key
/// drive.command_file of `input`) when the drive takes commands and the config names no file to
/// replay (the body would hold still to the end of time).
void checkReplayable(const RunConfig& config, const std::string& input);
/// The same of a drive section and its command file ("": none), for the runs a sweep or a
/// calibration plans, checked before any of them starts.
void checkReplayable(const DriveSettings& drive, const std::string& command_file, const std::string& input);

/// The heap a packing takes per sphere, about: a million blocks packed in 1.6 GB resident
/// (docs/benchmarks.md), stepping then takes about 0.9 KiB a block.
constexpr double kPackingBytesPerSphere = 2048.0;
/// Throws ConfigError (key geometry.keel of `input`) when the keel the run would pack (none when
/// `loaded` holds it) needs more memory than the machine has, so that it is refused before
/// anything is allocated or written, not ended by std::bad_alloc or the kernel's OOM killer.
void checkKeelFitsMemory(const RunConfig& config, const KeelFile& loaded, const std::string& input);

/// The keel of a new run: packed from the config and seed, or its packing.file's blocks
/// (`loaded`, read and checked already). Prints what it did on stderr as `command`.
void prepareKeel(RunJob& job, const KeelFile& loaded, const char* command);

/// Runs `run` to its end, writing a checkpoint every job.checkpoint_interval_s (and at once when
/// the run is new), then the outputs into `outputs` (the scenario's: writePunchOutputs or
/// writeStructureOutputs); removes the checkpoint when the run has ended. Returns the exit code.
/// `command` prefixes messages.
int finishRun(RunJob& job, DrivenRun& run, PunchSnapshots& snapshots, OutputSet& outputs, const char* command);

/// What both scenarios' force.csv add in the drive modes beyond the schedule (the schedule's
/// file stays as it always was): `velocity_mps` when commands drive the body, and
/// `relative_displacement_m,relative_velocity_mps` of a compliant body from its support.
std::string driveColumnsHeader(const DriveSettings& drive);
std::string driveColumns(const DriveSettings& drive, const DrivenSample& sample);
/// The drive's part of summary.json: its mode, the commands taken, a compliant body's figures
/// and energy ledger.
nlohmann::json driveSummary(const DrivenRun& run);

/// The scenario's outputs (force.csv, its plots, its summary keys) once the run has ended, staged
/// in `outputs`; `summary` holds the keys every run has and gets the scenario's. A plot that
/// cannot be made is a warning on stderr, as `command`. Returns the run's result in a line
/// ("peak 843.0 kN at 0.017 m, critical breakage").
std::string writePunchOutputs(const RunJob& job, const DrivenRun& run, OutputSet& outputs, nlohmann::json& summary,
                              const char* command);
std::string writeStructureOutputs(const RunJob& job, const DrivenRun& run, OutputSet& outputs,
                                  nlohmann::json& summary, const char* command);
}  // namespace ice_ridge_dem

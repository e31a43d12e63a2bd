#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/engine/punch.h"
#include "punch_snapshots.h"

namespace ice_ridge_dem
{
class OutputSet;

/// A punch run of `ridge_dem punch` or `ridge_dem resume`: what the run needs besides the
/// PunchRun to go on and to write its outputs as an uninterrupted run would.
struct PunchJob
{
  PunchConfig config;
  std::string input;                   ///< the config file (messages)
  std::string out_dir;
  Keel keel;                           ///< keel.csv and the summary's keel figures
  bool keel_loaded = false;            ///< from packing.file (or packed)
  double packing_wall_s = 0.0;
  double run_wall_s = 0.0;             ///< wall time the run took before this process (resume)
  double checkpoint_interval_s = 0.0;  ///< wall time between checkpoints; 0: none
  bool snapshots = false;              ///< --snapshots
};

/// The outputs of a punch run in DIR (OutputSet's names).
std::vector<std::string> punchOutputNames();

/// The checkpoint of a run in DIR.
std::string checkpointPath(const std::string& out_dir);

/// A punch checkpoint's payload: its kind, the resolved config (a copy and its hash), the job,
/// the snapshots so far and the run (PunchRun::saveState).
std::string punchCheckpointPayload(const PunchJob& job, const PunchRun& run, const PunchSnapshots& snapshots);

/// A run loaded from a checkpoint payload, ready to go on.
struct ResumedPunch
{
  PunchJob job;
  std::unique_ptr<PunchRun> run;
  PunchSnapshots snapshots;
};
/// Builds the run again from the payload's config and keel and loads its state. Throws
/// StateError (or ConfigError for a config this build refuses) naming what does not fit.
ResumedPunch resumePunch(const std::string& payload, const std::string& name);

/// Runs `run` to its end, writing a checkpoint every job.checkpoint_interval_s (and at once when
/// the run is new), then the outputs into `outputs`; removes the checkpoint when the run has
/// ended. Returns the exit code. `command` prefixes messages.
int finishPunch(PunchJob& job, PunchRun& run, PunchSnapshots& snapshots, OutputSet& outputs, const char* command);
}  // namespace ice_ridge_dem

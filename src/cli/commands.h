#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/engine/particles.h"

namespace ice_ridge_dem
{
/// Parsed command line of one ridge_dem subcommand.
struct CommandLine
{
  std::string input;                   ///< the YAML file
  std::string out_dir;                 ///< --out
  std::vector<std::string> overrides;  ///< --set key=value, in order
  bool snapshots = false;              ///< punch --snapshots: bond snapshots at the peak and the end
  bool vtk = false;                    ///< --vtk: ParaView files of every output sample in DIR/vtk (vtk_output.h)
  double checkpoint_interval_s = 0.0;  ///< punch and structure --checkpoint-interval-s: wall time between checkpoints (0: none)
};

/// Bounds of --checkpoint-interval-s, s of wall time: (0, a week].
constexpr double kMaxCheckpointIntervalS = 604800.0;

/// Exit codes shared by all subcommands.
enum ExitCode
{
  kExitOk = 0,
  kExitFailure = 1,    ///< an I/O error or another runtime failure
  kExitBadInput = 2,   ///< a bad command line or configuration
  kExitUnstable = 3,   ///< the simulation went unstable and was stopped
};

int runSceneCommand(const CommandLine& cmd);
int runPunchCommand(const CommandLine& cmd);
int runStructureCommand(const CommandLine& cmd);
int runResumeCommand(const std::vector<std::string>& args);
int runBenchCommand(const std::vector<std::string>& args);
int runSweepCommand(const std::vector<std::string>& args);
int runCalibrateCommand(const std::vector<std::string>& args);
}  // namespace ice_ridge_dem

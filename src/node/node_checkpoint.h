#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/engine/driven_run.h"
#include "phase_machine.h"
#include "section.h"

/// The node's checkpoints (~save_checkpoint, ~checkpoint): the setup and run as `ridge_dem`
/// saves them (saveRunSetup, DrivenRun::saveState), of a punch or a structure config alike, and
/// the node's own state of the run. No ROS: tested without a master (test/node/test_node_checkpoint.cpp).
namespace ice_ridge_dem::node
{
/// The node's own state of a run, besides the DrivenRun (the run driver's).
struct NodeRunState
{
  Phase phase = Phase::Ready;   ///< never Packing: there is no run to save while packing
  uint32_t run_id = 0;
  bool run_active = false;      ///< a started run has not ended (its end closes the bag)
  double clock_offset_s = 0.0;  ///< the node's clock is clock_offset_s + the run's time
  double next_clock_s = 0.0;    ///< run time of the next /clock
  /// The velocity and travel of the current run; the config's are those of the next run
  /// (dynamic_reconfigure may have changed them since the run started).
  double run_velocity_mps = 0.0, run_travel_m = 0.0;
  std::vector<BondPlace> break_places;  ///< where the run's bonds broke (the markers draw them there)
};

/// A run as a node checkpoint holds it.
struct NodeCheckpoint
{
  RunConfig config;  ///< the node's config: the next run's values
  Keel keel;
  std::unique_ptr<DrivenRun> run;  ///< built from runConfig() and loaded
  NodeRunState state;

  /// The config the run was made from: the node's, with the run's velocity and travel.
  RunConfig runConfig() const;
};

/// The payload of a node checkpoint (for writeCheckpointFile): the setup of kind
/// "ridge_sim_node", the node's state, then the run.
std::string nodeCheckpointPayload(const RunConfig& config, const Keel& keel, const DrivenRun& run,
                                  const NodeRunState& state);
/// Reads a node checkpoint file and builds its run again. Throws StateError with the reason (it
/// cannot be read, is truncated, corrupt, of another format version or of `ridge_dem`),
/// ConfigError when this build refuses the config it holds.
NodeCheckpoint readNodeCheckpoint(const std::string& path);
}  // namespace ice_ridge_dem::node

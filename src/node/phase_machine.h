#pragma once

#include <string>

namespace ice_ridge_dem::node
{
/// Phases of the node.
enum class Phase
{
  Packing,  ///< building the keel (at start and after reset)
  Ready,    ///< keel packed and bonded, waiting for start_punch
  Running,
  Paused,
  Done,     ///< reached the final displacement
  Stopped,  ///< stopped by stop_punch
  Failed,   ///< the run went unstable
};
const char* phaseName(Phase phase);

/// What happens to the node: a service call (Start ... SaveCheckpoint) or the engine's news.
enum class PhaseEvent
{
  Start,        ///< ~start_punch
  Pause,        ///< ~pause true
  Resume,       ///< ~pause false
  Stop,         ///< ~stop_punch
  Reset,        ///< ~reset
  ChangeBonds,  ///< ~set_bond_params (the phase stays)
  SaveCheckpoint,  ///< ~save_checkpoint (the phase stays)
  Step,         ///< ~step: lockstep steps of a paused run (the phase stays), or of a new run on a ready keel
  KeelReady,    ///< the packing ended
  Finished,     ///< the run reached its final displacement (running, or in a ~step)
  Unstable,     ///< the run stopped as unstable
};

struct PhaseTransition
{
  bool accepted = false;
  Phase phase = Phase::Packing;  ///< the phase after the event (unchanged when refused)
  std::string reason;            ///< why refused ("" when accepted)
};

/// The node's phase machine, in one place: the phase after `event` in `phase`, or the phase
/// unchanged and the reason a user reads. No ROS, no state.
PhaseTransition nextPhase(Phase phase, PhaseEvent event);
}  // namespace ice_ridge_dem::node

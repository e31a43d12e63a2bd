#pragma once

#include <string>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
/// The start of every punch checkpoint, of `ridge_dem punch` and of the node alike: its kind (who
/// wrote it), a copy of the resolved config with its hash, and the keel (its blocks as packed and
/// its figures). A run is built again from these (PunchRun(config.spec, keel)) before its state
/// is loaded (PunchRun::loadState).
void savePunchSetup(StateWriter& out, const std::string& kind, const PunchConfig& config, const Keel& keel);
/// Reads what savePunchSetup wrote. Throws StateError when the checkpoint is of another kind or
/// its config does not match its hash, ConfigError (naming `name`) when this build refuses the
/// config.
void loadPunchSetup(StateReader& in, const std::string& kind, const std::string& name, PunchConfig& config, Keel& keel);
}  // namespace ice_ridge_dem

#pragma once

#include <string>

#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
/// The start of every checkpoint of a driven run, of `ridge_dem` and of the node alike: its kind
/// (who wrote it), the scenario, a copy of the resolved config with its hash, and the keel (its
/// blocks as packed and its figures). A run is built again from these (RunConfig::makeRun(keel))
/// before its state is loaded (DrivenRun::loadState).
void saveRunSetup(StateWriter& out, const std::string& kind, const RunConfig& config, const Keel& keel);
/// Reads what saveRunSetup wrote. Throws StateError when the checkpoint is of another kind or its
/// config does not match its hash, ConfigError (naming `name`) when this build refuses the config.
RunConfig loadRunSetup(StateReader& in, const std::string& kind, const std::string& name, Keel& keel);
}  // namespace ice_ridge_dem

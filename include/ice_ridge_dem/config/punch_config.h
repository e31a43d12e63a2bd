#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem
{
/// A punch config (docs/cli.md, "Punch-through test"), validated against the paper's ranges.
struct PunchConfig
{
  PunchSpec spec;
  std::string packing_file;  ///< a saved keel.csv to reuse instead of packing ("" packs anew)
  long max_blocks = 0;       ///< packing.max_blocks: a larger keel is refused (limits.h)
  std::string command_file;  ///< drive.command_file, absolute ("": none); its commands are in spec.drive.replay
};

/// The allowed range of run.indenter_velocity_mps, m/s: [limits::kMinIndenterVelocityMps,
/// limits::kMaxIndenterVelocityMps] = [1e-4, 1]. The node's start_punch, ~punch goal and
/// dynamic_reconfigure check their velocity against the same range.
Range indenterVelocityRange();
/// The allowed range of run.final_displacement_m, m: (0, keel thickness + layer thickness].
Range finalDisplacementRange(const PunchGeometry& geometry);

/// Reads and validates a punch config, with "key.path=value" overrides applied first. Throws
/// ConfigError naming the file, the key and the allowed range.
PunchConfig loadPunchFile(const std::string& file, const std::vector<std::string>& overrides = {});
/// The same from a parsed YAML tree.
PunchConfig readPunchConfig(const YAML::Node& root, const std::string& file);

/// The fully resolved config (every key, defaults included) in the file's own layout.
YAML::Node punchConfigToYaml(const PunchConfig& config);
}  // namespace ice_ridge_dem

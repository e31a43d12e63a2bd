#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/structure.h"

namespace ice_ridge_dem
{
/// A structure config (docs/structure.md): the punch's shared sections
/// (keel_sections.h) with geometry.domain (a box) instead of the cylinder, a `structure` section
/// and the design-code reference's inputs.
struct StructureConfig
{
  StructureSpec spec;
  std::string packing_file;  ///< a saved keel.csv to reuse instead of packing ("" packs anew)
  long max_blocks = 0;       ///< packing.max_blocks
  std::string command_file;  ///< drive.command_file, absolute ("": none); its commands are in spec.keel.drive.replay
  /// iso19906.cohesion_pa: the keel's apparent cohesion c of the ISO 19906 keel load, taken from
  /// a punch run of the same keel and bonds (its summary's plug_shear_stress_pa).
  double iso_cohesion_pa = 0.0;
  /// iso19906.friction_angle_deg: the keel's friction angle phi; by default atan(material.friction),
  /// the blocks' sliding friction taken for the rubble's internal friction.
  double iso_friction_angle_deg = 0.0;
};

/// The allowed range of structure.travel_m, m: (0, the room the domain leaves ahead of the
/// structure], its front a block's diameter short of the downstream wall at the end. The node's
/// start_punch and dynamic_reconfigure check a structure run's travel against it too.
Range structureTravelRange(const StructureSpec& spec);

/// Reads and validates a structure config, with "key.path=value" overrides applied first. Throws
/// ConfigError naming the file, the key and the allowed range.
StructureConfig loadStructureFile(const std::string& file, const std::vector<std::string>& overrides = {});
/// The same from a parsed YAML tree.
StructureConfig readStructureConfig(const YAML::Node& root, const std::string& file);

/// The fully resolved config (every key, defaults included) in the file's own layout.
YAML::Node structureConfigToYaml(const StructureConfig& config);
}  // namespace ice_ridge_dem

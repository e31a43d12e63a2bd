#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem
{
// The sections a punch config and a structure config share: the keel's material and water, its
// blocks and layer, the packing, the freeze bonds and the step settings, read into the PunchSpec
// the keel's generator takes, with the same keys, ranges and defaults in both files. Each
// scenario reads its own keys around them (the domain, the indenter or the structure).

/// A real number as a YAML scalar that reads back as one, in the shortest form that gives the
/// same double (1e+08, 0.03, 2.0): summary.json's echo of a config then keeps it a JSON real.
std::string yamlReal(double value);

/// `material` and `water` (both finished), and that the ice floats.
void readMaterialAndWater(const YamlMap& top, PunchSpec& spec);
/// Whether the config asks for slab blocks (packing.block_shape: slab): read before the geometry,
/// whose sphere radius keys a slab keel leaves out.
bool slabBlocksRequested(const YamlMap& top);
/// geometry.keel and geometry.consolidated_layer (both finished); the largest block radius is
/// at most `max_block_radius_m` (a quarter of the domain's smallest half extent, which
/// `max_block_radius_from` names for the message); with slab blocks the radius keys must be absent.
void readKeelAndLayer(const YamlMap& geometry, PunchGeometry& g, double max_block_radius_m,
                      const std::string& max_block_radius_from, bool slab_blocks);
/// `packing` (finished), and the keel's size against packing.max_blocks (the domain and the
/// keel read already).
void readPackingSection(const YamlMap& top, PunchSpec& spec, std::string& packing_file, long& max_blocks);
/// The shared keys of `bond`: create, gap_m, the bond law, bond_to_layer and bond_to_wall. The
/// caller reads its own geometry switch and finishes the section.
void readBondSection(const YamlMap& bond, PunchSpec& spec);
/// The shared keys of `run`: the time step fractions, seed, output interval, threads, work chunks
/// and skin. The caller reads its own keys and finishes the section.
void readRunSection(const YamlMap& run, PunchSpec& spec);
/// `drive` (optional: absent, the schedule; finished): drive.mode (schedule | command |
/// compliant), and the keys of that mode: command_timeout_s and command_file when commands move
/// the body (mode command, or compliant with support: command), mass_kg, stiffness_npm,
/// damping_ratio and support when compliant; a key of another mode is refused by name. The
/// command file is read (its path made absolute, into `command_file`), and a compliant body must
/// be slow enough for the step (ten steps a radian at the largest step the keel can have). Reads
/// the run section first.
void readDriveSection(const YamlMap& top, PunchSpec& spec, std::string& command_file);
/// The drive section as read (the keys of its mode), into `node`.
void driveSectionToYaml(YAML::Node& node, const DriveSettings& drive, const std::string& command_file);
/// The largest step a keel of the spec can run at, s: time_step_fraction of the Rayleigh step of
/// a block of geometry.keel.radius_max_m (the smallest block and the bonds make it smaller).
double largestKeelTimeStepS(const PunchSpec& spec);

/// Rejects a run of more than limits::kMaxRunSteps steps; `run_time_s` is the run's length,
/// named by `key` with `length_from` (e.g. "run.final_displacement_m over
/// run.indenter_velocity_mps"). The step is at most time_step_fraction of the Rayleigh step of
/// the largest block.
void checkKeelRunLength(const YamlMap& top, const PunchSpec& spec, const std::string& key, double run_time_s,
                        const std::string& length_from);

/// The shared sections as read, into `node` in the file's layout (every key, defaults included).
void keelSectionsToYaml(YAML::Node& node, const PunchSpec& spec, const std::string& packing_file, long max_blocks);
}  // namespace ice_ridge_dem

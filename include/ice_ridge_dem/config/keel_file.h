#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/engine/particles.h"

namespace ice_ridge_dem
{
/// The header of a packing file (keel.csv): one block per row, at rest.
constexpr const char* kPackingCsvHeader = "id,radius_m,x_m,y_m,z_m";

/// The header of a keel of slab blocks (slabs.csv): one row per member sphere, its slab's id,
/// its own id and radius, its centre in the world, its offset in the slab's frame and the slab's
/// pose (centre of mass and the quaternion of its frame), so that a keel read back is the keel
/// that was packed, to the bit.
constexpr const char* kSlabsCsvHeader =
    "slab_id,id,radius_m,x_m,y_m,z_m,offset_x_m,offset_y_m,offset_z_m,slab_x_m,slab_y_m,slab_z_m,qw,qx,qy,qz";

/// A keel read from a file: sphere blocks (keel.csv) or slab blocks (slabs.csv).
struct KeelFile
{
  std::vector<ParticleSpec> blocks;
  std::vector<ClumpSpec> slabs;
  bool empty() const { return blocks.empty() && slabs.empty(); }
  std::size_t blockCount() const { return blocks.size() + slabs.size(); }
};

/// Reads a slabs file; throws std::runtime_error naming the file and line on bad content (16
/// finite numbers a row, slab ids 0 to S-1 in runs of rows, member ids 0 to N-1 once each, one pose
/// per slab of unit quaternion, each centre where its pose and offset put it), with the slabs'
/// mass properties at `density_kgpm3` (as the packing integrated them: a run on the file is
/// the run on the packing, to the bit).
std::vector<ClumpSpec> readSlabsCsv(const std::string& path, double density_kgpm3);

/// Reads a packing file; throws std::runtime_error naming the file and line on bad content (every
/// row five finite numbers and a newline, ids 0 to N-1 once each, radii and coordinates in range).
std::vector<ParticleSpec> readPackingCsv(const std::string& path);

/// Why loaded blocks cannot be this spec's keel ("" when they can), naming the file's line (block
/// k is on line k + 2): overlaps, blocks far below the layer, a keel too thin or too thick for
/// geometry.keel.thickness_m or with too little ice (rows missing).
std::string checkLoadedKeel(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks, const std::string& path);

/// The same for a keel of slabs (packing.block_shape: slab).
std::string checkLoadedSlabKeel(const PunchSpec& spec, const std::vector<ClumpSpec>& slabs, const std::string& path);

/// The keel a punch config names in packing.file, read and checked against the config (empty
/// when it names none); throws ConfigError (key packing.file of `input`) naming the file and line.
/// The CLI (punch, bench, sweeps) and the node read a keel file through this one function.
/// A slab keel (packing.block_shape: slab) is read from a slabs file.
KeelFile readConfiguredKeel(const PunchConfig& config, const std::string& input);
/// The same for a keel of `spec` in `packing_file` ("" names none): the structure's keel.
KeelFile readConfiguredKeel(const PunchSpec& spec, const std::string& packing_file, const std::string& input);
}  // namespace ice_ridge_dem

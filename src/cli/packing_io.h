#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem
{
/// Writes a packing file: CSV kPackingCsvHeader, one block per row (read by readPackingCsv,
/// keel_file.h).
void writePackingCsv(const std::string& path, const std::vector<ParticleSpec>& particles);

/// The header of slabs.csv, a keel of slab blocks at rest: one row per member sphere, its slab's
/// id, its own id and radius and its centre in the world.
constexpr const char* kSlabsCsvHeader = "slab_id,id,radius_m,x_m,y_m,z_m";
/// Writes slabs.csv.
void writeSlabsCsv(const std::string& path, const std::vector<ClumpSpec>& slabs);
}  // namespace ice_ridge_dem

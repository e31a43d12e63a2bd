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

/// Writes a slabs file: CSV kSlabsCsvHeader (keel_file.h), read by readSlabsCsv.
void writeSlabsCsv(const std::string& path, const std::vector<ClumpSpec>& slabs);
}  // namespace ice_ridge_dem

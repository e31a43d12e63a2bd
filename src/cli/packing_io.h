#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/engine/particles.h"

namespace ice_ridge_dem
{
/// A packing file: CSV "id,radius_m,x_m,y_m,z_m", one block per row, at rest.
void writePackingCsv(const std::string& path, const std::vector<ParticleSpec>& particles);
/// Reads a packing file; throws std::runtime_error naming the file and line on bad content.
std::vector<ParticleSpec> readPackingCsv(const std::string& path);
}  // namespace ice_ridge_dem

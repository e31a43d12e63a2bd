#pragma once

#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem
{
/// `resort_gap_factor` of a scene's solver section or a run section (WorldSettings::
/// resort_gap_factor): 0 (never sort again after the build) or in [kMinResortGapFactor,
/// kMaxResortGapFactor]; absent, `fallback`.
double readResortGapFactor(const YamlMap& map, double fallback);
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/config/solver_config.h"

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
double readResortGapFactor(const YamlMap& map, double fallback)
{
  // Read within [0, kMaxResortGapFactor] (NaN and infinities are refused there), then the World's
  // one rule checked, which also leaves out (0, kMinResortGapFactor).
  const double factor = map.number("resort_gap_factor", Range::closed(0.0, kMaxResortGapFactor), fallback);
  if (!isResortGapFactor(factor))
    map.fail("resort_gap_factor", shortestNumber(factor) + " is not " + resortGapFactorRule());
  return factor;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/config/solver_config.h"

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
double readResortGapFactor(const YamlMap& map, double fallback)
{
  const double factor = map.number("resort_gap_factor", Range::closed(0.0, kMaxResortGapFactor), fallback);
  if (factor != 0.0 && factor < kMinResortGapFactor)
    map.fail("resort_gap_factor", shortestNumber(factor) + " is neither 0 (never sort again) nor in [" +
                                      shortestNumber(kMinResortGapFactor) + ", " +
                                      shortestNumber(kMaxResortGapFactor) + "]");
  return factor;
}
}  // namespace ice_ridge_dem

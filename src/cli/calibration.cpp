#include "calibration.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace ice_ridge_dem
{
namespace
{
// Rounded to `digits` significant digits, the nearest double to the decimal (1.3e8, not
// 129999999.99999999): the power of ten it scales by is always >= 1, hence exact.
double roundSignificant(double v, int digits)
{
  const int exponent = digits - 1 - static_cast<int>(std::floor(std::log10(v)));
  if (exponent >= 0)
  {
    const double scale = std::pow(10.0, exponent);
    return std::round(v * scale) / scale;
  }
  const double scale = std::pow(10.0, -exponent);
  return std::round(v / scale) * scale;
}

double logPeak(double peak_n)
{
  return std::log(std::max(peak_n, 1e-9));
}
}  // namespace

double nextCalibrationValue(const std::vector<CalibrationPoint>& points, double target_n)
{
  const CalibrationPoint& last = points.back();
  double next = last.value * (last.peak_mean_n > 0.0 ? target_n / last.peak_mean_n : 2.0);
  if (points.size() >= 2)
  {
    const CalibrationPoint& before = points[points.size() - 2];
    const double slope = (logPeak(last.peak_mean_n) - logPeak(before.peak_mean_n)) /
                         (std::log(last.value) - std::log(before.value));
    if (std::isfinite(slope) && std::abs(slope) > 1e-6)
      next = std::exp(std::log(last.value) + (std::log(target_n) - logPeak(last.peak_mean_n)) / slope);
  }
  // The tightest bracket: the points just below and just above the target in peak.
  std::optional<CalibrationPoint> below, above;
  for (const CalibrationPoint& p : points)
  {
    if (p.peak_mean_n <= target_n && (!below || p.peak_mean_n > below->peak_mean_n))
      below = p;
    if (p.peak_mean_n >= target_n && (!above || p.peak_mean_n < above->peak_mean_n))
      above = p;
  }
  if (below && above)
  {
    const double lo = std::min(below->value, above->value), hi = std::max(below->value, above->value);
    if (!(next > lo && next < hi) || !std::isfinite(next))
      next = std::sqrt(lo * hi);
  }
  else
  {
    next = std::clamp(std::isfinite(next) ? next : 10.0 * last.value, 0.1 * last.value, 10.0 * last.value);
  }
  const double rounded = roundSignificant(next, 4);
  for (const CalibrationPoint& p : points)
    if (p.value == rounded)
      return next;  // rounding would repeat a value already run: keep the exact one
  return rounded;
}
}  // namespace ice_ridge_dem

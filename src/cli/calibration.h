#pragma once

#include <vector>

namespace ice_ridge_dem
{
/// One evaluated value of a calibration: the parameter's value and the seed-mean peak it gave.
struct CalibrationPoint
{
  double value = 0.0;
  double peak_mean_n = 0.0;
};

/// The next value to try so that the seed-mean peak meets `target_n`, from the points so far (in
/// the order they were run; values > 0). The peak is taken as monotone in the value, in either
/// direction: the first step scales the value by target / peak (the peak is proportional to the
/// bond strength, docs/model.md section 5); after that a secant on log(peak) against log(value), kept
/// strictly inside the tightest bracket once the target is bracketed (a geometric bisection when
/// the secant leaves it) and within a factor of 10 per step before. The result is rounded to
/// four significant digits (values a config file can hold).
double nextCalibrationValue(const std::vector<CalibrationPoint>& points, double target_n);
}  // namespace ice_ridge_dem

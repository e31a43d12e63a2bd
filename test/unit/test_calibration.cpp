// Calibration to a target peak in process: the secant/bisection step on synthetic monotone trends
// (`ridge_dem calibrate` end to end on the tiny punch: test/cli/test_calibration_cli.cpp).
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "calibration.h"

namespace ice_ridge_dem
{
namespace
{
/// Steps of the calibration until the peak is within `tolerance` of the target (at most 12).
int stepsToConverge(const std::function<double(double)>& peak_of, double start, double target, double tolerance,
                    double* found = nullptr)
{
  std::vector<CalibrationPoint> points;
  double value = start;
  for (int step = 1; step <= 12; ++step)
  {
    points.push_back({ value, peak_of(value) });
    if (std::abs(points.back().peak_mean_n / target - 1.0) <= tolerance)
    {
      if (found)
        *found = value;
      return step;
    }
    value = nextCalibrationValue(points, target);
    EXPECT_GT(value, 0.0);
  }
  return 99;
}

TEST(Calibration, AProportionalTrendIsHitByTheFirstScaledStep)
{
  // The peak proportional to the strength (docs/model.md section 5): 1.3e5 x 792/616 in one step.
  double found = 0.0;
  EXPECT_EQ(stepsToConverge([](double s) { return 616e3 * s / 1.3e5; }, 1.3e5, 792e3, 1e-3, &found), 2);
  EXPECT_NEAR(found, 1.3e5 * 792.0 / 616.0, 100.0);
}

TEST(Calibration, ThePowerLawsAndOffsetsOfFigure4ConvergeInAFewSteps)
{
  // Rising less than proportionally, with a cohesionless offset (strength, disk scale) ...
  EXPECT_LE(stepsToConverge([](double s) { return 1.3e5 + 4e3 * std::pow(s / 1e3, 0.9); }, 1e5, 792e3, 0.01), 6);
  EXPECT_LE(stepsToConverge([](double b) { return 2e6 * b * b; }, 0.25, 792e3, 0.01), 6);
  // ... and falling with the value (stiffness: 1128 / 786 / 499 kN over 1e7 / 1e8 / 1e9).
  EXPECT_LE(stepsToConverge([](double k) { return 786e3 * std::pow(k / 1e8, -0.18); }, 1e8, 600e3, 0.01), 6);
}

TEST(Calibration, ABracketIsKeptAndBisectedWhenTheTrendIsNotSmooth)
{
  // A staircase (one keel's peak is not smooth at the 5 % level): the secant overshoots, the
  // bracket holds it, and bisection still lands inside the tolerance.
  const auto stairs = [](double s) { return 8e3 * std::floor(s / 1e4) + 100e3; };
  double found = 0.0;
  EXPECT_LT(stepsToConverge(stairs, 1e5, 700e3, 0.02, &found), 12);
  EXPECT_NEAR(stairs(found), 700e3, 0.02 * 700e3);
  // Every step stays strictly inside the bracket once there is one.
  const std::vector<CalibrationPoint> bracketed = { { 1e5, 500e3 }, { 2e5, 900e3 } };
  const double next = nextCalibrationValue(bracketed, 700e3);
  EXPECT_GT(next, 1e5);
  EXPECT_LT(next, 2e5);
}

TEST(Calibration, StepsAreRoundedToFourDigitsAndBoundedToAFactorOfTen)
{
  EXPECT_EQ(nextCalibrationValue({ { 1.3e5, 616e3 } }, 792e3), 1.671e5);
  EXPECT_EQ(nextCalibrationValue({ { 1e5, 1.0 } }, 792e3), 1e6);  // a peak of ~0: at most x10
  EXPECT_EQ(nextCalibrationValue({ { 1e5, 0.0 } }, 792e3), 2e5);
  // Past 10^4 the rounding is the double nearest the decimal: 1.3e8 prints as 1.3e8, never as
  // 129999999.99999999 in a message or a run's override.
  EXPECT_EQ(nextCalibrationValue({ { 1e8, 792e3 / 1.3 } }, 792e3), 1.3e8);
  EXPECT_EQ(nextCalibrationValue({ { 7e9, 792e3 / 1.2345678 } }, 792e3), 8.642e9);
}
}  // namespace
}  // namespace ice_ridge_dem

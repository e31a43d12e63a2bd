// The packing's progress hook (packing.h): it sees the packing time grow, may cancel, and
// changes nothing when it does not cancel.
#include <gtest/gtest.h>

#include <vector>

#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/punch.h"

using namespace ice_ridge_dem;

namespace
{
BuoyantPackingSpec smallPacking()
{
  BuoyantPackingSpec spec;
  spec.count = 40;
  spec.domain_radius_m = 1.5;
  spec.seed = 5;
  return spec;
}
}  // namespace

TEST(PackingProgress, SeesTheTimeGrowAndDoesNotChangeThePacking)
{
  const BuoyantPacking plain = packUnderLid(smallPacking());
  BuoyantPackingSpec spec = smallPacking();
  std::vector<double> times;
  spec.progress = [&times](double t) {
    times.push_back(t);
    return true;
  };
  const BuoyantPacking watched = packUnderLid(spec);
  ASSERT_EQ(times.size(), watched.steps);  // once per step, over every stage
  for (std::size_t k = 1; k < times.size(); ++k)
    ASSERT_GT(times[k], times[k - 1]) << k;  // one clock over the stages
  EXPECT_NEAR(times.back(), watched.sim_time_s, 1e-9 * watched.sim_time_s);
  ASSERT_EQ(plain.particles.size(), watched.particles.size());
  for (std::size_t k = 0; k < plain.particles.size(); ++k)
    EXPECT_EQ(plain.particles[k].position_m, watched.particles[k].position_m);
}

TEST(PackingProgress, FalseCancelsThePackingWithinAStep)
{
  BuoyantPackingSpec spec = smallPacking();
  int calls = 0;
  spec.progress = [&calls](double) { return ++calls < 25; };
  EXPECT_THROW(packUnderLid(spec), PackingCancelled);
  EXPECT_EQ(calls, 25);
}

TEST(PackingProgress, PackKeelPassesItOnAndCancels)
{
  PunchSpec spec;
  spec.geometry.domain_radius_m = 1.5;
  spec.geometry.keel_thickness_m = 0.6;
  spec.geometry.indenter_diameter_m = 0.6;
  spec.threads = 1;
  double last = 0.0;
  EXPECT_THROW(packKeel(spec,
                        [&last](double t) {
                          last = t;
                          return t < 0.5;
                        }),
               PackingCancelled);
  EXPECT_GE(last, 0.5);
  EXPECT_LT(last, 0.6);
}

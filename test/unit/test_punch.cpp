// The punch-through scenario in process: the failure-mode rule on synthetic histories and the
// geometry's closed forms (the quick config end to end through the real `ridge_dem punch`:
// test/cli/test_punch_cli.cpp).
#include <cmath>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

/// A synthetic history: force(d) and broken(d) sampled every millimetre up to 0.5 m.
template <typename Force, typename Broken>
std::vector<DrivenSample> history(Force force, Broken broken)
{
  std::vector<DrivenSample> h;
  for (int k = 0; k <= 500; ++k)
  {
    DrivenSample s;
    s.displacement_m = 1e-3 * k;
    s.time_s = s.displacement_m / 0.03;
    s.force_n = force(s.displacement_m);
    s.bonds.broken = static_cast<std::size_t>(broken(s.displacement_m));
    h.push_back(s);
  }
  return h;
}

TEST(FailureMode, SuddenDropWithABurstOfBreaksIsCritical)
{
  // Rises to 800 kN at 0.2 m, then loses 60 % within 1 cm while 300 of 1000 bonds break.
  const auto h = history([](double d) { return d < 0.2 ? 4e6 * d : (d < 0.21 ? 8e5 - 4.8e7 * (d - 0.2) : 3.2e5); },
                         [](double d) { return d < 0.2 ? 50 * d : (d < 0.21 ? 10 + 3e4 * (d - 0.2) : 310); });
  EXPECT_EQ(classifyFailure(h, 1000), FailureMode::Critical);
}

TEST(FailureMode, QuasiLinearRiseWithFewBreaksIsMinimal)
{
  const auto h = history([](double d) { return 2e6 * d; }, [](double d) { return 100 * d; });
  EXPECT_EQ(classifyFailure(h, 1000), FailureMode::Minimal);
}

TEST(FailureMode, SteadyBreakageNearTheBuoyancyLevelIsContinuous)
{
  // A noisy plateau near 100 kN while bonds break steadily: 80 % by the end.
  const auto h = history([](double d) { return 1e5 * (1.0 - std::exp(-d / 0.02)) + 5e3 * std::sin(300 * d); },
                         [](double d) { return 1600 * d; });
  EXPECT_EQ(classifyFailure(h, 1000), FailureMode::Continuous);
}

TEST(FailureMode, ADropWithoutABurstIsNotCritical)
{
  const auto h = history([](double d) { return d < 0.2 ? 4e6 * d : 3e5; }, [](double d) { return 1600 * d; });
  EXPECT_EQ(classifyFailure(h, 1000), FailureMode::Continuous);
}

TEST(FailureMode, CohesionlessRunIsContinuous)
{
  const auto h = history([](double d) { return 1e5 * d; }, [](double) { return 0; });
  EXPECT_EQ(classifyFailure(h, 0), FailureMode::Continuous);
}

TEST(PunchGeometry, LayerFloatsAtItsFreeboardAndTheBlockCountFillsTheKeel)
{
  PunchSpec spec;
  EXPECT_NEAR(layerFreeboardM(spec), 0.85 * (1.0 - 920.0 / 1028.0), 1e-12);
  EXPECT_NEAR(layerFreeboardM(spec), 0.089, 5e-4);
  EXPECT_NEAR(layerUndersideZM(spec), 0.089 - 0.85, 5e-4);
  // Mean volume of a sphere with radius uniform in [a, b] is pi (b^4 - a^4) / (3 (b - a)).
  const double a = 0.2275, b = 0.4725;
  const double mean_volume = kPi * (std::pow(b, 4) - std::pow(a, 4)) / (3.0 * (b - a));
  EXPECT_EQ(keelBlockCount(spec), std::lround(0.6 * kPi * 100.0 * 4.6 / mean_volume));
}

TEST(PunchGeometry, TheWorldHoldsTheKeelsBlocksInOrderOfX)
{
  // The step's chunks are ranges of particle index: in x order they are slabs of the keel.
  PunchSpec spec;
  spec.form_bonds = false;
  Keel keel;
  const double z = layerUndersideZM(spec) - 0.5;
  for (const auto& [id, x] : std::vector<std::pair<int, double>>{ { 4, 3.0 }, { 1, -2.0 }, { 7, 0.5 }, { 2, -6.0 } })
  {
    ParticleSpec block;
    block.id = id;
    block.radius_m = 0.3;
    block.position_m = Vec3(x, 1.0, z);
    keel.blocks.push_back(block);
  }
  const DrivenRun run = makePunchRun(spec, keel);
  const ParticleStore& p = run.world().particles();
  EXPECT_EQ(p.id, (std::vector<int>{ 2, 1, 7, 4 }));
  EXPECT_EQ(p.x_m[0], Vec3(-6.0, 1.0, z));
  EXPECT_EQ(keel.blocks[0].id, 4);  // the keel itself (what keel.csv saves) keeps its order
}
}  // namespace
}  // namespace ice_ridge_dem

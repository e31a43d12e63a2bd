// The keel against a structure (issue 15) in process: the box domain of the keel's generator, the
// scenario's geometry and kinematics on a tiny keel, the sign and direction of the load, and
// determinism over thread counts (`ridge_dem structure` end to end with its config checks:
// test/cli/test_structure_cli.cpp).
#include <cmath>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "ice_ridge_dem/engine/structure.h"

namespace ice_ridge_dem
{
namespace
{
/// A tiny structure scenario: a 4 m x 3 m domain, a 0.8 m keel, a 0.8 m structure.
StructureSpec tinySpec()
{
  StructureSpec spec;
  PunchSpec& k = spec.keel;
  k.geometry.domain_box = PlanBox{ 4.0, 3.0 };
  k.geometry.keel_thickness_m = 0.8;
  k.porosity_guess = 0.45;
  k.packing_max_time_s = 20.0;
  k.bond.strength_pa = 1e5;
  k.threads = 1;
  k.output_interval_s = 0.02;
  spec.diameter_m = 0.8;
  spec.velocity_mps = 0.03;
  spec.start_x_m = -0.8;
  spec.travel_m = 0.06;
  spec.steady_from_m = 0.03;
  return spec;
}

ParticleSpec block(int id, double x, double y, double z, double r = 0.3)
{
  ParticleSpec p;
  p.id = id;
  p.radius_m = r;
  p.position_m = Vec3(x, y, z);
  return p;
}

const Keel& tinyKeel()
{
  static const Keel keel = packKeel(tinySpec().keel);
  return keel;
}

TEST(StructureKeel, TheGeneratorPacksInABox)
{
  const StructureSpec spec = tinySpec();
  const Keel& keel = tinyKeel();
  ASSERT_GT(keel.blocks.size(), 10u);
  EXPECT_EQ(checkKeelBlocks(spec.keel, keel.blocks), "");
  for (const ParticleSpec& p : keel.blocks)
  {
    EXPECT_LE(std::abs(p.position_m.x()) + p.radius_m, 2.0 + 0.01) << p.id;
    EXPECT_LE(std::abs(p.position_m.y()) + p.radius_m, 1.5 + 0.01) << p.id;
  }
  EXPECT_NEAR(keelDomainAreaM2(spec.keel.geometry), 12.0, 1e-12);
  EXPECT_GT(keel.porosity, 0.2);
  EXPECT_LT(keel.porosity, 0.8);
  const std::vector<WallSpec> sides = domainSideWalls(10.0, PlanBox{ 4.0, 3.0 }, Material());
  ASSERT_EQ(sides.size(), 4u);
  for (const WallSpec& side : sides)
  {
    // Each plane faces in and passes through its side of the box.
    EXPECT_EQ(side.type, WallType::Plane);
    EXPECT_NEAR(side.point_m.dot(side.axis), -(std::abs(side.axis.x()) > 0.5 ? 2.0 : 1.5), 1e-12) << side.name;
  }
}

TEST(StructureGeometry, TheStructureStandsThroughTheKeelAndItsFootprintIsCleared)
{
  StructureSpec spec = tinySpec();
  spec.keel.form_bonds = false;
  const double z = layerUndersideZM(spec.keel) - 0.4;
  Keel keel;
  keel.blocks = { block(0, -0.8, 0.0, z), block(1, -0.8 + 0.69, 0.0, z), block(2, -0.8 + 0.71, 0.0, z),
                  block(3, 1.0, 1.0, z), block(4, -0.8, -0.65, z, 0.3) };
  // Block 1 overlaps the structure by 1 cm, block 4 by 5 cm; block 2 clears it by 1 cm.
  const std::vector<ParticleSpec> clear = blocksClearOfStructure(spec, keel.blocks);
  ASSERT_EQ(clear.size(), 2u);
  EXPECT_EQ(clear[0].id, 2);
  EXPECT_EQ(clear[1].id, 3);

  const DrivenRun run = makeStructureRun(spec, keel);
  EXPECT_EQ(run.blocksRemoved(), 3u);
  EXPECT_EQ(run.world().particles().size(), 2u);
  const WallSpec& pile = run.world().walls()[run.bodyWall()];
  EXPECT_EQ(pile.name, "structure");
  EXPECT_EQ(pile.type, WallType::Ring);
  EXPECT_EQ(pile.inner_radius_m, 0.0);
  EXPECT_EQ(pile.radius_m, 0.4);
  EXPECT_EQ(pile.point_m, Vec3(-0.8, 0.0, 0.0));
  // From below any block of the keel (twice its thickness under the layer) to the layer's top.
  EXPECT_LT(pile.bottom_m, layerUndersideZM(spec.keel) - 2.0 * 0.8);
  EXPECT_EQ(pile.top_m, layerFreeboardM(spec.keel));
  int planes = 0;
  for (const WallSpec& w : run.world().walls())
    planes += w.type == WallType::Plane ? 1 : 0;
  EXPECT_EQ(planes, 5);  // four sides and the layer's underside
}

TEST(StructureKinematics, TheStructureMovesAlongXAtItsVelocityAndStopsAtItsTravel)
{
  const StructureSpec spec = tinySpec();
  DrivenRun run = makeStructureRun(spec, tinyKeel());
  const double dt = run.world().timeStepS();
  for (int k = 0; k < 50; ++k)
    run.step();
  const Vec3 offset = run.world().wallOffsetM(run.bodyWall());
  EXPECT_NEAR(offset.x(), 50 * dt * 0.03, 1e-12);
  EXPECT_EQ(offset.y(), 0.0);
  EXPECT_EQ(offset.z(), 0.0);
  EXPECT_EQ(run.displacementM(), offset.x());
  while (!run.finished())
    run.step();
  EXPECT_NEAR(run.displacementM(), spec.travel_m, 0.03 * dt + 1e-12);
  for (const DrivenSample& s : run.history())
    EXPECT_NEAR(s.displacement_m, 0.03 * s.time_s, 1e-12);
  EXPECT_NEAR(run.history().back().displacement_m, run.displacementM(), 1e-15);
  // The steady mean is over the steps past steady_from_m.
  EXPECT_NEAR(static_cast<double>(run.steadySteps()), (spec.travel_m - spec.steady_from_m) / (0.03 * dt), 2.0);
  EXPECT_GE(run.peakForceN(), run.meanForceN());
  for (const DrivenSample& s : run.history())
    EXPECT_LE(s.force_n, run.peakForceN());
}

TEST(StructureLoad, ABlockAheadPushesBackAgainstTheTravelAndOneBehindDoesNot)
{
  StructureSpec spec = tinySpec();
  spec.keel.form_bonds = false;
  spec.travel_m = 0.08;
  const double r = 0.3, z = layerUndersideZM(spec.keel) - r;  // pressed up against the layer
  // On the travel's line, 5 cm ahead of the structure's face; another 5 cm behind its back.
  Keel keel;
  keel.blocks = { block(0, spec.start_x_m + 0.4 + r + 0.05, 0.0, z), block(1, spec.start_x_m - 0.4 - r - 0.05, 0.0, z) };
  DrivenRun run = makeStructureRun(spec, keel);
  double largest = 0.0, most_along_x = 0.0, most_lateral = 0.0;
  while (!run.finished())
  {
    run.step();
    const Vec3& load = run.world().wallForceN(run.bodyWall());
    largest = std::max(largest, run.forceN());
    most_along_x = std::min(most_along_x, load.x());
    most_lateral = std::max(most_lateral, std::abs(load.y()));
  }
  EXPECT_GT(largest, 10.0);  // the block's friction on the layer is about 60 N
  EXPECT_EQ(run.peakForceN(), largest);
  EXPECT_EQ(most_along_x, -largest);       // the load on the structure points against its travel, +x
  EXPECT_LT(most_lateral, 1e-6 * largest);  // a block on the axis pushes straight back
  const ParticleStore& p = run.world().particles();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    if (p.id[i] == 0)
    {
      EXPECT_GT(p.x_m[i].x(), keel.blocks[0].position_m.x() + 0.02);  // pushed ahead
    }
    else
    {
      EXPECT_NEAR(p.x_m[i].x(), keel.blocks[1].position_m.x(), 1e-9);  // left behind, never touched
    }
  }
}

TEST(StructureRuns, TheSameRunOnOneOrTwoThreadsIsTheSameBitForBit)
{
  StructureSpec one = tinySpec();
  one.travel_m = 0.03;
  one.steady_from_m = 0.01;
  StructureSpec two = one;
  two.keel.threads = 2;
  DrivenRun a = makeStructureRun(one, tinyKeel()), b = makeStructureRun(two, tinyKeel());
  while (!a.finished())
    a.step();
  while (!b.finished())
    b.step();
  ASSERT_GT(a.bondsFormed(), 0u);
  ASSERT_EQ(a.history().size(), b.history().size());
  for (std::size_t k = 0; k < a.history().size(); ++k)
  {
    EXPECT_EQ(a.history()[k].force_n, b.history()[k].force_n) << k;
    EXPECT_EQ(a.history()[k].load_n.z(), b.history()[k].load_n.z()) << k;
    EXPECT_EQ(a.history()[k].bonds.broken, b.history()[k].bonds.broken) << k;
  }
  EXPECT_EQ(a.peakForceN(), b.peakForceN());
  EXPECT_EQ(a.meanForceN(), b.meanForceN());
}

TEST(StructureRuns, NeedsABoxDomainAndThePunchNeedsTheCylinder)
{
  StructureSpec spec = tinySpec();
  spec.keel.geometry.domain_box.reset();
  EXPECT_THROW(makeStructureRun(spec, tinyKeel()), std::invalid_argument);
  EXPECT_THROW(makePunchRun(tinySpec().keel, tinyKeel()), std::invalid_argument);
}
}  // namespace
}  // namespace ice_ridge_dem

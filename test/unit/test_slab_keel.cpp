// Slab blocks (issue 27, item 3): the slab's members and extents, the packing of a keel of slabs
// under a lid, and the punch's world built on it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/slab_blocks.h"

using namespace ice_ridge_dem;

TEST(SlabKeel, ASlabsMembersSpanItsLengthWidthAndThicknessAndTouch)
{
  SlabShape shape;
  shape.members_along_length = 4;
  shape.members_along_width = 2;
  const double t = 0.4, length = 1.4, width = 0.7;
  const std::vector<ClumpMemberSpec> members = slabMembers(shape, t, length, width, 10);
  ASSERT_EQ(members.size(), 8u);
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9, z_lo = 1e9, z_hi = -1e9;
  Vec3 centre = Vec3::Zero();
  for (std::size_t k = 0; k < members.size(); ++k)
  {
    const ClumpMemberSpec& m = members[k];
    EXPECT_EQ(m.id, 10 + static_cast<int>(k));
    EXPECT_EQ(m.radius_m, 0.5 * t);
    x_lo = std::min(x_lo, m.offset_m.x() - m.radius_m);
    x_hi = std::max(x_hi, m.offset_m.x() + m.radius_m);
    y_lo = std::min(y_lo, m.offset_m.y() - m.radius_m);
    y_hi = std::max(y_hi, m.offset_m.y() + m.radius_m);
    z_lo = std::min(z_lo, m.offset_m.z() - m.radius_m);
    z_hi = std::max(z_hi, m.offset_m.z() + m.radius_m);
    centre += m.offset_m;
  }
  EXPECT_NEAR(x_hi - x_lo, length, 1e-12);
  EXPECT_NEAR(y_hi - y_lo, width, 1e-12);
  EXPECT_NEAR(z_hi - z_lo, t, 1e-12);
  EXPECT_LT(centre.norm(), 1e-12) << "centred on the origin";
  // Neighbours along the length (1.0 / 3 apart) and the width (0.3 apart) overlap: one body.
  EXPECT_LT(std::abs(members[2].offset_m.x() - members[0].offset_m.x()), t);
  EXPECT_LT(std::abs(members[1].offset_m.y() - members[0].offset_m.y()), t);
}

TEST(SlabKeel, DrawnSlabsStayInTheirRangesAndTheMeanVolumeLiesBetweenTheExtremes)
{
  const SlabShape shape;  // 0.32-0.5 m thick, 2-3 long, 1.25-2 wide, 3 x 2
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k)
  {
    const std::uint64_t a = rng(), b = rng(), c = rng();
    const ClumpSpec slab = drawSlab(shape, a, b, c, k);
    ASSERT_EQ(slab.id, k);
    ASSERT_EQ(slab.members.size(), 6u);
    EXPECT_EQ(slab.members.front().id, 6 * k);
    const double t = 2.0 * slab.members.front().radius_m;
    EXPECT_GE(t, shape.thickness_min_m);
    EXPECT_LE(t, shape.thickness_max_m);
    const double length = slab.members.back().offset_m.x() - slab.members.front().offset_m.x() + t;
    const double width = slab.members.back().offset_m.y() - slab.members.front().offset_m.y() + t;
    EXPECT_GE(length / t, shape.length_ratio_min - 1e-12);
    EXPECT_LE(length / t, shape.length_ratio_max + 1e-12);
    EXPECT_GE(width / t, shape.width_ratio_min - 1e-12);
    EXPECT_LE(width / t, shape.width_ratio_max + 1e-12);
  }
  const double lo = smallestSlabVolumeM3(shape), hi = largestSlabVolumeM3(shape), mean = meanSlabVolumeM3(shape);
  std::printf("slab volumes: smallest %.4g, mean %.4g, largest %.4g m^3\n", lo, mean, hi);
  EXPECT_LT(lo, mean);
  EXPECT_LT(mean, hi);
  // The smallest slab is six spheres of 0.16 m overlapping; its union is less than their sum
  // and more than one sphere's double.
  const double sphere = 4.0 / 3.0 * kPi * std::pow(0.16, 3);
  EXPECT_LT(lo, 6.0 * sphere);
  EXPECT_GT(lo, 2.0 * sphere);
}

namespace
{
BuoyantPackingSpec smallSlabPacking(int threads)
{
  BuoyantPackingSpec spec;
  spec.count = 30;
  spec.domain_radius_m = 2.5;
  spec.seed = 7;
  spec.slabs = SlabShape();
  spec.threads = threads;
  spec.water.drag_coefficient = 0.0;
  return spec;
}
}  // namespace

TEST(SlabKeel, SlabsPackUnderTheLidAtRestAndTheSameOnOneAndTwoThreads)
{
  const BuoyantPacking one = packUnderLid(smallSlabPacking(1));
  const BuoyantPacking two = packUnderLid(smallSlabPacking(2));
  ASSERT_EQ(one.clumps.size(), 30u);
  EXPECT_TRUE(one.particles.empty());
  EXPECT_TRUE(one.settled) << "rms speed " << one.final_rms_speed_mps;
  double highest = -1e9;
  for (std::size_t k = 0; k < one.clumps.size(); ++k)
  {
    const ClumpSpec& c = one.clumps[k];
    ASSERT_TRUE(c.mass.has_value());
    EXPECT_NEAR(c.orientation.norm(), 1.0, 1e-12);
    const std::vector<Vec3> centres = clumpMemberCentresM(c);
    for (std::size_t m = 0; m < centres.size(); ++m)
    {
      highest = std::max(highest, centres[m].z() + c.members[m].radius_m);
      EXPECT_LT(std::hypot(centres[m].x(), centres[m].y()) + c.members[m].radius_m, 2.5 + 0.01) << "inside the cylinder";
    }
    EXPECT_EQ(c.position_m, two.clumps[k].position_m) << "slab " << k;
    EXPECT_EQ(c.orientation.coeffs(), two.clumps[k].orientation.coeffs()) << "slab " << k;
  }
  // Packed up against the lid at z = 0, none through it by more than a contact's overlap.
  EXPECT_LT(highest, 0.01);
  EXPECT_GT(highest, -0.05);
}

TEST(SlabKeel, APunchWorldOnASlabKeelHasOneClumpPerSlabAndTheMembersRayleighStep)
{
  PunchSpec spec;
  spec.geometry.domain_radius_m = 3.0;
  spec.geometry.keel_thickness_m = 0.8;
  spec.geometry.indenter_diameter_m = 1.0;
  spec.slab_blocks = SlabShape();
  spec.threads = 1;
  spec.final_displacement_m = 0.01;
  const Keel keel = packKeel(spec);
  ASSERT_FALSE(keel.slabs.empty());
  EXPECT_TRUE(keel.blocks.empty());
  EXPECT_EQ(keel.sphereCount(), 6 * keel.slabs.size());
  EXPECT_GT(keel.thickness_m, 0.3);
  EXPECT_GT(keel.porosity, 0.0);
  EXPECT_LT(keel.porosity, 1.0);
  const DrivenRun run = makePunchRun(spec, keel);
  const World& world = run.world();
  EXPECT_EQ(world.clumps().size(), keel.slabs.size());
  EXPECT_EQ(world.particles().size(), keel.sphereCount());
  const double smallest = smallestMemberRadiusM(keel.slabs);
  EXPECT_GE(smallest, 0.5 * spec.slab_blocks->thickness_min_m);
  EXPECT_LE(smallest, 0.5 * spec.slab_blocks->thickness_max_m);
  const double members_step = spec.time_step_fraction * rayleighTimeStepS(smallest, spec.material);
  EXPECT_LE(world.timeStepS(), members_step) << "at most the smallest member's Rayleigh step";
  EXPECT_GT(world.timeStepS(), 0.5 * members_step);
  EXPECT_GT(run.bondsFormed(), keel.slabs.size()) << "the slabs freeze together and to the layer";
}

TEST(SlabKeel, ALoadedSlabKeelOfUnequalOrDisconnectedMembersIsRefused)
{
  PunchSpec spec;
  spec.geometry.domain_radius_m = 3.0;
  spec.geometry.keel_thickness_m = 0.8;
  spec.geometry.indenter_diameter_m = 1.0;
  spec.slab_blocks = SlabShape();
  spec.threads = 1;
  const Keel keel = packKeel(spec);
  ASSERT_GT(keel.slabs.size(), 2u);
  // (So small a domain packs its few slabs loosely and thicker than asked: the loaded keel is
  // checked against the thickness it has.)
  spec.geometry.keel_thickness_m = keel.thickness_m;
  EXPECT_EQ(checkLoadedSlabKeel(spec, keel.slabs, "k.csv"), "") << "the packed keel itself passes";
  std::vector<ClumpSpec> unequal = keel.slabs;
  unequal[1].members[2].radius_m *= 0.9;
  EXPECT_NE(checkLoadedSlabKeel(spec, unequal, "k.csv").find("slab 1 has members of different radii"), std::string::npos);
  std::vector<ClumpSpec> apart = keel.slabs;
  apart[2].members[5].offset_m.x() += 1.0;  // a member a metre off its slab
  const std::string why = checkLoadedSlabKeel(spec, apart, "k.csv");
  EXPECT_NE(why.find("slab 2's member " + std::to_string(apart[2].members[5].id) + " touches none"), std::string::npos)
      << why;
  std::vector<ClumpSpec> short_one = keel.slabs;
  short_one[0].members.pop_back();
  EXPECT_NE(checkLoadedSlabKeel(spec, short_one, "k.csv").find("has 5 members, packing.slab's 6"), std::string::npos);
}

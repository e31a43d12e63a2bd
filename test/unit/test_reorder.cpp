// The World's order of its particles mid-run (World::reorderParticles, resort_gap_factor): a
// permutation changes only the order of the sums (every column, contact, bond and history
// follows, pairs whose indices turn seen from their other particle), a degraded order is sorted
// again at a neighbour rebuild, the same on any thread count, and a checkpoint taken after such a
// sort goes on bitwise.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/world.h"
#include "test_support.h"

namespace ice_ridge_dem
{
namespace
{
const BuoyantPackingSpec& bedSpec()
{
  static const BuoyantPackingSpec spec = [] {
    BuoyantPackingSpec s;
    s.count = 150;
    s.domain_radius_m = 2.5;
    s.seed = 5;
    return s;
  }();
  return spec;
}

/// A bed pressed by a descending lid, `bonded` (bonds to each other and to the walls loaded in
/// shear and bending) or not (contacts with tangential histories), with neighbour rebuilds.
std::unique_ptr<World> pressedBed(bool bonded)
{
  static const BuoyantPacking packing = packUnderLid(bedSpec());
  WorldSettings s;
  s.water = Water();
  s.time_step_s = 1.2e-4;
  s.threads = 2;
  s.skin_m = 0.002;  // rebuilds every millimetre: the permuted tables are merged into new candidates
  auto world = std::make_unique<World>(s);
  for (WallSpec wall : packingWalls(bedSpec(), s.particle_material))
  {
    wall.bonded = bonded;
    if (wall.name == "lid")
      wall.motion.initial_mps = Vec3(0.0, 0.0, -0.2);
    world->addWall(wall);
  }
  for (const ParticleSpec& p : packing.particles)
    world->addParticle(p);
  if (bonded)
  {
    EXPECT_GT(world->formBonds(BondParams(), 0.01), 100u);
  }
  return world;
}

/// Positions, velocities and spins by particle id.
struct ById
{
  std::map<int, Vec3> x, v, omega;
};

ById byId(const World& world)
{
  ById out;
  const ParticleStore& p = world.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    out.x[p.id[i]] = p.x_m[i];
    out.v[p.id[i]] = p.v_mps[i];
    out.omega[p.id[i]] = p.omega_radps[i];
  }
  return out;
}

/// A pair bond's loads on the particle of the smaller id (a turned pair's frame is reversed, its
/// vector loads those on the other particle): normal force and twist, shear force and bending.
struct BondLoadsOnFirst
{
  Vec3 scalars = Vec3::Zero();  ///< normal force, twist, 0
  Vec3 shear_n = Vec3::Zero(), bending_nm = Vec3::Zero();
};

std::map<std::pair<int, int>, BondLoadsOnFirst> bondLoadsById(const World& world)
{
  std::map<std::pair<int, int>, BondLoadsOnFirst> out;
  const BondTable& b = world.pairBonds();
  const std::vector<int>& id = world.particles().id;
  for (std::size_t k = 0; k < b.size(); ++k)
  {
    const int a = id[static_cast<std::size_t>(b.i[k])], c = id[static_cast<std::size_t>(b.j[k])];
    const BondTrial t = b.trial(k);
    const double sign = a < c ? 1.0 : -1.0;
    out[{ std::min(a, c), std::max(a, c) }] = { Vec3(t.normal_force_n, t.twist_moment_nm, 0.0),
                                                sign * t.shear_force_n, sign * t.bending_moment_nm };
  }
  return out;
}

/// Each pair bond is linked to the candidate row of its own pair, which is marked bonded, or to
/// none when its pair is not a candidate; no other row is marked: the bond loops read and write
/// the pair's contact state in that row, so a stale link after a rebuild or a sort would mix up
/// pairs. Returns how many linked rows touch.
std::size_t expectBondsLinkedToTheirCandidates(const World& world)
{
  const BondTable& b = world.pairBonds();
  const PairContacts& c = world.contacts().pairs;
  std::size_t linked = 0, touching = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
  {
    const int row = b.contact[k];
    const auto key = std::make_pair(b.i[k], b.j[k]);
    if (row < 0)
    {
      for (std::size_t r = 0; r < c.size(); ++r)
        EXPECT_NE(std::make_pair(c.i[r], c.j[r]), key) << "bond " << k << " has a candidate but no link";
      continue;
    }
    EXPECT_EQ(std::make_pair(c.i[row], c.j[row]), key) << "bond " << k;
    EXPECT_EQ(c.bonded[row], 1) << "bond " << k;
    ++linked;
    touching += c.touching[row] ? 1 : 0;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(c.bonded.begin(), c.bonded.end(), std::uint8_t{ 1 })), linked);
  return touching;
}

TEST(Reorder, APermutationMidRunChangesOnlyTheOrderOfTheSums)
{
  // Two identical runs; one of them has its particles put in reverse order (every pair turns)
  // and, in a second case, in a random order, 300 steps in. 300 steps later both agree to
  // rounding: a history or a bond load carried with the wrong sign, or left with the wrong
  // pair, moves the blocks by millimetres and their velocities by centimetres per second.
  const std::vector<std::pair<bool, std::string>> cases = {
    { true, "reversed" }, { true, "shuffled" }, { false, "reversed" }, { false, "shuffled" }
  };
  for (const auto& [bonded, kind] : cases)
  {
    SCOPED_TRACE(kind + (bonded ? ", bonded" : ", unbonded"));
    std::unique_ptr<World> a = pressedBed(bonded), b = pressedBed(bonded);
    for (int k = 0; k < 300; ++k)
    {
      a->step();
      b->step();
    }
    const std::size_t n = b->particles().size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{ 0 });
    if (kind == "reversed")
      std::reverse(order.begin(), order.end());
    else
      std::shuffle(order.begin(), order.end(), std::mt19937(3));
    EXPECT_GT(b->touchingContactCount(), 100u);  // unbonded: contacts with a history each
    const std::vector<std::size_t> added_before = b->addedOrder();
    const int first_id = b->particles().id[order[0]];
    b->reorderParticles(order);
    EXPECT_EQ(b->particles().id[0], first_id);
    for (std::size_t k = 0; k < n; ++k)  // the user's order, kept
      EXPECT_EQ(b->particles().id[b->addedOrder()[k]], a->particles().id[added_before[k]]) << k;
    const BondTable& bonds = b->pairBonds();
    for (std::size_t k = 0; k < bonds.size(); ++k)
      ASSERT_LT(bonds.i[k], bonds.j[k]);
    const std::size_t bonded_touching = expectBondsLinkedToTheirCandidates(*b);
    if (bonded)
    {
      EXPECT_GT(bonded_touching, 50u) << "bonded pairs in contact, whose history the bond loop keeps";
    }
    const std::vector<std::size_t> cuts = b->chunkCuts();
    ASSERT_EQ(cuts.size(), a->chunkCuts().size());

    double shear_scale_n = 0.0, bending_scale_nm = 0.0, twist_scale_nm = 0.0;
    for (const auto& [pair, loads] : bondLoadsById(*a))
    {
      shear_scale_n = std::max(shear_scale_n, loads.shear_n.norm());
      bending_scale_nm = std::max(bending_scale_nm, loads.bending_nm.norm());
      twist_scale_nm = std::max(twist_scale_nm, std::abs(loads.scalars.y()));
    }
    const std::uint64_t builds = b->neighborSearch().buildCount();
    for (int k = 0; k < 300; ++k)
    {
      a->step();
      b->step();
    }
    EXPECT_GE(b->neighborSearch().buildCount(), builds + 2) << "rebuilds after the permutation";
    expectBondsLinkedToTheirCandidates(*a);
    expectBondsLinkedToTheirCandidates(*b);
    const ById ra = byId(*a), rb = byId(*b);
    double dx = 0.0, dv = 0.0, dw = 0.0, speed_scale_mps = 0.0, spin_scale_radps = 0.0;
    for (const auto& [id, x] : ra.x)
    {
      dx = std::max(dx, (rb.x.at(id) - x).norm());
      dv = std::max(dv, (rb.v.at(id) - ra.v.at(id)).norm());
      dw = std::max(dw, (rb.omega.at(id) - ra.omega.at(id)).norm());
      speed_scale_mps = std::max(speed_scale_mps, ra.v.at(id).norm());
      spin_scale_radps = std::max(spin_scale_radps, ra.omega.at(id).norm());
    }
    if (bonded)
    {
      EXPECT_GT(shear_scale_n, 1.0) << "the bonds must carry shear, or their reversal is not tested";
      EXPECT_GT(bending_scale_nm, 1.0);
      EXPECT_GT(twist_scale_nm, 0.1);
    }
    EXPECT_GT(speed_scale_mps, 1e-3);
    EXPECT_GT(spin_scale_radps, 1e-3);
    EXPECT_LT(dx, 1e-10) << "largest position difference, m";
    EXPECT_LT(dv, 1e-9) << "largest velocity difference, m/s";
    EXPECT_LT(dw, 1e-8) << "largest angular velocity difference, rad/s";
    const auto la = bondLoadsById(*a), lb = bondLoadsById(*b);
    ASSERT_EQ(la.size(), lb.size());
    for (const auto& [pair, loads] : la)
    {
      ASSERT_EQ(lb.count(pair), 1u);
      const BondLoadsOnFirst& other = lb.at(pair);
      EXPECT_LT((other.scalars - loads.scalars).norm(), 1e-6 * (1.0 + loads.scalars.norm()));
      EXPECT_LT((other.shear_n - loads.shear_n).norm(), 1e-6 * (1.0 + loads.shear_n.norm()));
      EXPECT_LT((other.bending_nm - loads.bending_nm).norm(), 1e-6 * (1.0 + loads.bending_nm.norm()));
    }
    EXPECT_NEAR(b->wallForceN(0).z(), a->wallForceN(0).z(), 1e-6 * (1.0 + std::abs(a->wallForceN(0).z())));
    EXPECT_EQ(b->brokenBonds().size(), a->brokenBonds().size());
  }
}

TEST(Reorder, OnlyAPermutationIsAccepted)
{
  std::unique_ptr<World> world = pressedBed(true);
  const std::size_t n = world->particles().size();
  std::vector<std::size_t> twice(n, 0);
  EXPECT_THROW(world->reorderParticles(twice), std::invalid_argument);
  EXPECT_THROW(world->reorderParticles(std::vector<std::size_t>(n - 1)), std::invalid_argument);
  WorldSettings s;
  s.time_step_s = 1e-4;
  for (double bad : { 0.5, 1.0, 1e4, std::nan("") })
  {
    s.resort_gap_factor = bad;
    EXPECT_THROW(World{ s }, std::invalid_argument) << bad;
  }
}

/// A hot granular gas in a closed box without gravity: the blocks wander metres from the
/// neighbours they had in memory, which a settled bed never does.
std::unique_ptr<World> gas(int threads, double resort_gap_factor)
{
  constexpr int kSide = 8;
  constexpr double kSpacingM = 0.42, kRadiusM = 0.15;
  const double box_m = kSide * kSpacingM;
  std::vector<ParticleSpec> blocks;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int a = 0; a < kSide; ++a)
    for (int b = 0; b < kSide; ++b)
      for (int c = 0; c < kSide; ++c)
      {
        ParticleSpec p;
        p.id = static_cast<int>(blocks.size());
        p.radius_m = kRadiusM * (1.0 + 0.1 * u(rng));
        p.position_m = Vec3((a + 0.5) * kSpacingM, (b + 0.5) * kSpacingM, (c + 0.5) * kSpacingM);
        p.velocity_mps = 2.0 * Vec3(u(rng), u(rng), u(rng));
        blocks.push_back(p);
      }
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.particle_material.restitution = 0.98;
  s.time_step_s = recommendedTimeStepS(blocks, s.particle_material, 0.2);
  s.threads = threads;
  s.resort_gap_factor = resort_gap_factor;
  auto world = std::make_unique<World>(s);
  for (int axis = 0; axis < 3; ++axis)
    for (double side : { 0.0, box_m })
    {
      WallSpec wall;
      wall.name = "wall" + std::to_string(world->walls().size());
      wall.point_m = Vec3::Zero();
      wall.point_m[axis] = side;
      wall.axis = Vec3::Zero();
      wall.axis[axis] = side == 0.0 ? 1.0 : -1.0;
      world->addWall(wall);
    }
  for (const ParticleSpec& p : blocks)
    world->addParticle(p);
  return world;
}

constexpr double kGasTimeS = 2.0;

TEST(Reorder, ADegradedOrderIsSortedAgainTheSameOnAnyThreadCount)
{
  // Without the sort the mean index gap of neighbouring blocks grows past twice its value at
  // the build in 2 s; with it the World sorts them again and the gap ends within twice its value
  // after that sort; the runs on one to four threads are the same to the bit.
  std::unique_ptr<World> unsorted = gas(2, 0.0);
  while (unsorted->timeS() < kGasTimeS)
    unsorted->step();
  EXPECT_EQ(unsorted->resortCount(), 0u);
  EXPECT_GT(unsorted->orderGap(), 2.2 * unsorted->orderGapAtSort()) << "the gas must lose its order";  // 2.39x

  std::vector<ById> finals;
  std::vector<std::uint64_t> resorts;
  for (int threads : { 1, 2, 3, 4 })
  {
    std::unique_ptr<World> world = gas(threads, 2.0);
    double worst_ratio = 0.0;
    std::uint64_t builds = world->neighborSearch().buildCount();
    while (world->timeS() < kGasTimeS)
    {
      world->step();
      if (world->neighborSearch().buildCount() != builds)
      {
        builds = world->neighborSearch().buildCount();
        worst_ratio = std::max(worst_ratio, world->orderGap() / world->orderGapAtSort());
      }
    }
    EXPECT_GT(world->orderGapAtSort(), 0.0);
    EXPECT_GE(world->resortCount(), 1u) << threads << " threads";
    // A sort comes at the rebuild after the one that found the gap past twice its value.
    EXPECT_LT(worst_ratio, 3.0) << threads << " threads";
    EXPECT_LT(world->orderGap(), 2.0 * world->orderGapAtSort());
    const ParticleStore& p = world->particles();
    for (std::size_t k = 0; k < p.size(); ++k)
      EXPECT_EQ(p.id[world->addedOrder()[k]], static_cast<int>(k));  // the input's order, kept
    finals.push_back(byId(*world));
    resorts.push_back(world->resortCount());
  }
  for (std::size_t t = 1; t < finals.size(); ++t)
  {
    EXPECT_EQ(resorts[t], resorts[0]) << t + 1 << " threads";
    EXPECT_EQ(finals[t].x, finals[0].x) << t + 1 << " threads";
    EXPECT_EQ(finals[t].v, finals[0].v) << t + 1 << " threads";
    EXPECT_EQ(finals[t].omega, finals[0].omega) << t + 1 << " threads";
  }
}

TEST(Reorder, ASortAtARebuildChangesOnlyTheOrderOfTheSums)
{
  // The gas with and without the sort, side by side: right after the first sort (inside a
  // neighbour rebuild) and 200 steps on, the blocks agree by id to rounding.
  std::unique_ptr<World> sorted = gas(2, 2.0), unsorted = gas(2, 0.0);
  while (sorted->resortCount() == 0 && sorted->timeS() < kGasTimeS)
  {
    sorted->step();
    unsorted->step();
  }
  ASSERT_EQ(sorted->resortCount(), 1u);
  std::size_t contact_steps = sorted->touchingContactCount();
  for (int k = 0; k < 200; ++k)
  {
    sorted->step();
    unsorted->step();
    contact_steps += sorted->touchingContactCount();
  }
  const ById a = byId(*unsorted), b = byId(*sorted);
  double dx = 0.0, dv = 0.0;
  for (const auto& [id, x] : a.x)
  {
    dx = std::max(dx, (b.x.at(id) - x).norm());
    dv = std::max(dv, (b.v.at(id) - a.v.at(id)).norm());
  }
  EXPECT_LT(dx, 1e-10) << "largest position difference, m";
  EXPECT_LT(dv, 1e-8) << "largest velocity difference, m/s";
  EXPECT_GT(contact_steps, 1000u) << "collisions across the sort";
}

TEST(Reorder, AStateSavedAfterASortLoadsAndStepsOnBitwise)
{
  // A World built from the input again has the build's order; the state holds the order the
  // run had reached, which the loaded World takes (its outputs keep the user's order).
  std::unique_ptr<World> a = gas(2, 2.0);
  while (a->resortCount() == 0 && a->timeS() < kGasTimeS)
    a->step();
  ASSERT_EQ(a->resortCount(), 1u);
  for (int k = 0; k < 50; ++k)
    a->step();
  const std::string state = test::savedState(*a);
  std::unique_ptr<World> b = gas(2, 2.0);
  test::loadSavedState(*b, state);
  EXPECT_EQ(b->addedOrder(), a->addedOrder());
  EXPECT_EQ(b->resortCount(), a->resortCount());
  const std::uint64_t resorts = a->resortCount();
  while (a->resortCount() == resorts && a->timeS() < 3.0 * kGasTimeS)
  {
    a->step();
    b->step();
  }
  EXPECT_GT(a->resortCount(), resorts) << "a sort after the load too";
  for (int k = 0; k < 100; ++k)
  {
    a->step();
    b->step();
  }
  EXPECT_EQ(a->particles().x_m, b->particles().x_m);
  EXPECT_EQ(a->particles().v_mps, b->particles().v_mps);
  EXPECT_EQ(test::savedState(*a), test::savedState(*b));
}
}  // namespace
}  // namespace ice_ridge_dem

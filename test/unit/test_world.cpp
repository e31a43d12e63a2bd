// The engine through its C++ API: contact bookkeeping, neighbour search, stability guard.
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/world.h"
#include "../../src/engine/step_loads.h"  // the engine's large-bed threshold

namespace ice_ridge_dem
{
namespace
{
WorldSettings noGravity()
{
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 2e-5;
  return s;
}

ParticleSpec sphere(int id, double r, const Vec3& x, const Vec3& v = Vec3::Zero())
{
  ParticleSpec p;
  p.id = id;
  p.radius_m = r;
  p.position_m = x;
  p.velocity_mps = v;
  return p;
}

/// `count` ice spheres of radius 0.2-0.5 m at random in the box |x|, |y| <= half_width_m,
/// |z| <= half_height_m.
ParticleStore randomSpheres(int count, unsigned seed, double half_width_m, double half_height_m)
{
  std::mt19937_64 rng(seed);
  ParticleStore store;
  for (int k = 0; k < count; ++k)
  {
    const double r = uniformFromBits(rng(), 0.2, 0.5);
    const Vec3 x(uniformFromBits(rng(), -half_width_m, half_width_m), uniformFromBits(rng(), -half_width_m, half_width_m),
                 uniformFromBits(rng(), -half_height_m, half_height_m));
    store.add(sphere(k, r, x), 920.0);
  }
  return store;
}

TEST(ContactHistory, CreatedOnTouchAndErasedOnSeparation)
{
  // Sphere 1 grazes sphere 0: it approaches obliquely, slides past, and leaves.
  World world(noGravity());
  world.addParticle(sphere(0, 0.3, Vec3(0.0, 0.0, 0.0)));
  world.addParticle(sphere(1, 0.3, Vec3(-0.3, 0.5995, 0.0), Vec3(1.0, 0.0, 0.0)));
  bool saw_history = false, separated_after_touch = false;
  for (int s = 0; s < 40000 && !separated_after_touch; ++s)
  {
    world.step();
    const PairContacts& c = world.contacts().pairs;
    if (c.size() == 0)
      continue;
    if (c.touching[0])
    {
      saw_history = saw_history || c.tangential_history_m[0].norm() > 0.0;
      EXPECT_NEAR(c.tangential_history_m[0].dot((world.particles().x_m[1] - world.particles().x_m[0]).normalized()),
                  0.0, 1e-9);
    }
    else if (saw_history)
    {
      separated_after_touch = true;
      EXPECT_EQ(c.tangential_history_m[0], Vec3::Zero());
    }
  }
  EXPECT_TRUE(saw_history);
  EXPECT_TRUE(separated_after_touch);
}

TEST(BondedContact, ABondedPairInCompressionCarriesHertzAndTheBond)
{
  // Two overlapping spheres at rest pushed apart by Hertz, once bonded and once not. Both get the
  // same first kick (the bond carries nothing at its formation), so after one step they sit at
  // the same positions with the same velocities: the bonded pair's force is the same Hertz force
  // (evaluated in the bond loop) plus the bond's first increment S_Bn A v_n dt, with the opening
  // speed v_n = dt F0 / m of the first half kicks.
  const double r = 0.3, overlap = 2e-4;
  Vec3 force[2];
  double f0 = 0.0, mass = 0.0, dt = 0.0;
  std::size_t touching[2] = { 0, 0 };
  for (int bonded = 0; bonded < 2; ++bonded)
  {
    World world(noGravity());
    world.addParticle(sphere(0, r, Vec3(0.0, 0.0, 0.0)));
    world.addParticle(sphere(1, r, Vec3(2.0 * r - overlap, 0.0, 0.0)));
    BondParams bond;
    bond.strength_pa = 1e9;
    if (bonded)
    {
      ASSERT_EQ(world.formBonds(bond, 0.0), 1u);
    }
    const Material& ice = world.settings().particle_material;
    f0 = hertzNormalForceN(effectiveYoungsModulusPa(ice, ice), 0.5 * r, overlap);
    mass = world.particles().mass_kg[1];
    dt = world.timeStepS();
    world.step();
    touching[bonded] = world.touchingContactCount();
    force[bonded] = world.particles().force_n[1];
  }
  EXPECT_EQ(touching[0], 1u);
  EXPECT_EQ(touching[1], 1u);
  // The unbonded twin: Hertz at an overlap barely changed, plus a damping force of 0.1 %.
  EXPECT_NEAR(force[0].x(), f0, 0.01 * f0);
  const double expected_bond = -BondParams().normal_stiffness_npm3 * bondSection(0.5 * r).area_m2 * dt * dt * f0 / mass;
  EXPECT_LT(expected_bond, -1e-3);
  EXPECT_NEAR(force[1].x() - force[0].x(), expected_bond, 1e-6 * std::abs(expected_bond));
  EXPECT_EQ(force[1].y(), 0.0);
  EXPECT_EQ(force[1].z(), 0.0);
}

TEST(BondedContact, ABrokenBondHandsItsContactBack)
{
  // A bond so weak that its first increment breaks it: from the next step on the pair's Hertz
  // contact, so far evaluated by the bond loop, must be evaluated by the contact loop.
  const double r = 0.3, overlap = 2e-4;
  World world(noGravity());
  world.addParticle(sphere(0, r, Vec3(0.0, 0.0, 0.0)));
  world.addParticle(sphere(1, r, Vec3(2.0 * r - overlap, 0.0, 0.0)));
  BondParams bond;
  bond.strength_pa = 1e-3;
  bond.dissipation_distance_m = 1e-12;
  ASSERT_EQ(world.formBonds(bond, 0.0), 1u);
  world.step();
  EXPECT_EQ(world.pairBonds().size(), 0u);
  ASSERT_EQ(world.brokenBonds().size(), 1u);
  world.step();
  const Material& ice = world.settings().particle_material;
  const ParticleStore& p = world.particles();
  const double delta = 2.0 * r - (p.x_m[1] - p.x_m[0]).norm();
  const double hertz = hertzNormalForceN(effectiveYoungsModulusPa(ice, ice), 0.5 * r, delta);
  EXPECT_EQ(world.touchingContactCount(), 1u);
  EXPECT_NEAR(p.force_n[1].x(), hertz, 0.01 * hertz);
}

TEST(BondedContact, WallBondsTakeTheKernelOrTheScalarPath)
{
  // A block bonded to a plane: with its centre above the plane the bond runs in the SIMD kernel,
  // with its centre inside the wall (a wrecked state) in the scalar laws. Both give the Hertz
  // push of the overlap, out of the wall.
  for (const double centre_z : { 0.01, -0.01 })
  {
    const double r = 0.3;
    World world(noGravity());
    WallSpec floor;
    floor.type = WallType::Plane;
    floor.bonded = true;
    floor.material = world.settings().particle_material;
    world.addWall(floor);
    world.addParticle(sphere(0, r, Vec3(0.0, 0.0, centre_z)));
    ASSERT_EQ(world.formBonds(BondParams(), 0.0), 1u);
    world.step();
    const Material& ice = world.settings().particle_material;
    const double overlap = r - world.particles().x_m[0].z();
    const double hertz = hertzNormalForceN(effectiveYoungsModulusPa(ice, ice), r, overlap);
    const Vec3& f = world.particles().force_n[0];
    EXPECT_NEAR(f.z(), hertz, 0.01 * hertz) << "centre at z = " << centre_z;
    EXPECT_NEAR(world.wallForceN(0).z(), -f.z(), 1e-9 * hertz);
  }
}

TEST(ContactHistory, SurvivesANeighbourRebuild)
{
  World world(noGravity());
  world.addParticle(sphere(0, 0.3, Vec3(0.0, 0.0, 0.0)));
  world.addParticle(sphere(1, 0.3, Vec3(0.0, 0.5999, 0.0), Vec3(0.05, 0.0, 0.0)));
  world.addParticle(sphere(2, 0.3, Vec3(5.0, 0.0, 0.0), Vec3(-40.0, 0.0, 0.0)));  // forces rebuilds
  world.step();
  const auto builds = world.neighborSearch().buildCount();
  Vec3 before = Vec3::Zero();
  for (int s = 0; s < 200; ++s)
  {
    before = world.contacts().pairs.tangential_history_m[0];
    world.step();
  }
  EXPECT_GT(world.neighborSearch().buildCount(), builds);
  const PairContacts& c = world.contacts().pairs;
  ASSERT_GE(c.size(), 1u);
  EXPECT_EQ(c.i[0], 0);
  EXPECT_EQ(c.j[0], 1);
  EXPECT_TRUE(c.touching[0]);
  // Continuous: the last step added about v_t dt to the history, it did not restart from zero.
  EXPECT_GT(c.tangential_history_m[0].norm(), before.norm());
  EXPECT_LT(c.tangential_history_m[0].norm() - before.norm(), 2.0 * 0.05 * 2e-5);
}

TEST(NeighborSearch, ProposesEveryPairWithinTheSkin)
{
  ParticleStore store = randomSpheres(600, 3, 4.0, 2.0);
  const double skin = 0.07;
  NeighborSearch search(skin);
  std::vector<ParticlePair> pairs;
  search.proposePairs(store, pairs);
  std::set<ParticlePair> expected;
  for (int i = 0; i < 600; ++i)
    for (int j = i + 1; j < 600; ++j)
      if ((store.x_m[i] - store.x_m[j]).norm() < store.radius_m[i] + store.radius_m[j] + skin)
        expected.insert({ i, j });
  EXPECT_EQ(std::set<ParticlePair>(pairs.begin(), pairs.end()), expected);
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  EXPECT_FALSE(search.needsRebuild(store, 0.0));
  store.x_m[5].x() += 0.3 * skin;
  EXPECT_FALSE(search.needsRebuild(store, 0.0));
  store.x_m[5].x() += 0.3 * skin;
  EXPECT_TRUE(search.needsRebuild(store, 0.0));
}

TEST(NeighborSearch, ANonFinitePositionIsRefusedNamingTheParticleAndChangingNothing)
{
  for (const double bad : { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    ParticleStore store = randomSpheres(50, 5, 2.0, 1.0);
    NeighborSearch search(0.07);
    std::vector<ParticlePair> pairs;
    search.proposePairs(store, pairs);
    const std::vector<ParticlePair> before = pairs;
    store.x_m[17].y() = bad;
    EXPECT_EQ(NeighborSearch::firstNonFinitePosition(store), 17u);
    try
    {
      search.proposePairs(store, pairs);
      FAIL() << "a non-finite position must be refused";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("particle " + std::to_string(store.id[17]) + " has a non-finite position"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(pairs, before);
    EXPECT_EQ(search.buildCount(), 1u);
  }
}

TEST(NeighborSearch, TheListIsTheSameOnAnyThreadCount)
{
  // Enough particles for four query threads (at least 512 each); each thread's range joined in
  // order must give the one sorted list a single thread finds.
  const ParticleStore store = randomSpheres(3000, 11, 7.0, 3.0);
  std::vector<ParticlePair> one;
  NeighborSearch(0.07).proposePairs(store, one, false, 1);
  ASSERT_GT(one.size(), 3000u);
  EXPECT_TRUE(std::is_sorted(one.begin(), one.end()));
  NeighborSearch search(0.07);
  for (int threads : { 2, 3, 4, 2 })  // the last again on a search that has run with more
  {
    std::vector<ParticlePair> pairs;
    search.proposePairs(store, pairs, false, threads);
    EXPECT_EQ(pairs, one) << threads << " threads";
  }
}

TEST(Drag, EachSphereSpinsDownByItsOwnRadiusAfterTheWorldReordersIt)
{
  // Two spheres wholly under water, spinning about z, apart and without gravity: only the
  // rotational drag acts. I d(omega)/dt = -k omega^2 with k = 1/2 rho_w C_d R^5 and
  // I = 2/5 m R^2 gives omega(t) = omega_0 / (1 + k omega_0 t / I), the same for both radii
  // (k / I does not depend on R). The step keeps R^5 per particle: the World sorts the two at its
  // first step and again, swapped, half way, and a sphere given the other's R^5 would spin down
  // 32 times faster or slower.
  WorldSettings s = noGravity();
  s.water = Water{ 100.0, 1028.0, 1.0 };
  World world(s);
  const double omega0 = 2.0;
  ParticleSpec big = sphere(0, 0.5, Vec3(3.0, 0.0, 0.0)), small = sphere(1, 0.25, Vec3(-3.0, 0.0, 0.0));
  big.angular_velocity_radps = small.angular_velocity_radps = Vec3(0.0, 0.0, omega0);
  world.addParticle(big);  // first, though the World's order puts it last (larger x)
  world.addParticle(small);
  const int steps = 50000;  // 1 s
  for (int k = 0; k < steps; ++k)
  {
    if (k == steps / 2)
      world.reorderParticles({ 1, 0 });
    world.step();
  }
  const double rho_i = s.particle_material.density_kgpm3;
  const double k_over_i = (0.5 * 1028.0 * 1.0) / (0.4 * rho_i * 4.0 / 3.0 * kPi);  // R^5 cancels
  const double expected = omega0 / (1.0 + k_over_i * omega0 * world.timeS());
  ASSERT_LT(expected, 0.7 * omega0) << "the drag must matter over the run";
  const ParticleStore& p = world.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    EXPECT_NEAR(p.omega_radps[i].z() / expected, 1.0, 1e-4) << "sphere " << p.id[i] << " of radius " << p.radius_m[i];
    EXPECT_NEAR(p.omega_radps[i].head<2>().norm(), 0.0, 1e-12);
  }
}

TEST(BodyLoads, TheLanesGiveEachParticleTheScalarLawsBitForBit)
{
  // 150 spheres apart (no contacts: only body loads act), above the water, cut by its surface and
  // wholly under it, moving and spinning (some not), with an external force on some and three
  // kinematic; and six more resting on a floor under water, spinning about its normal, so that
  // their rolling friction acts (their contact itself gives no torque: no tangential velocity).
  // All in one chunk, over three of the pass's blocks. The pass runs the laws on SIMD lanes; each
  // particle's body loads at t = 0, and its position, velocity and spin after one step, must be
  // those the scalar laws, half kicks and drift give it (Eigen, one particle at a time), to the
  // bit; a kinematic one's those of its schedule.
  WorldSettings s;
  s.time_step_s = 1e-3;
  s.water = Water{ 0.0, 1028.0, 1.0 };
  s.work_chunks = 1;
  World world(s);
  WallSpec floor;
  floor.type = WallType::Plane;
  floor.point_m = Vec3(0.0, 0.0, -3.0);
  floor.material = s.particle_material;
  world.addWall(floor);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 150; ++k)
  {
    ParticleSpec spec = sphere(k, uniformFromBits(rng(), 0.2, 0.5),
                               Vec3(1.2 * (k % 10), 1.2 * (k / 10), uniformFromBits(rng(), -1.2, 1.2)),
                               Vec3(uniformFromBits(rng(), -1, 1), uniformFromBits(rng(), -1, 1), uniformFromBits(rng(), -1, 1)));
    if (k % 4 != 0)
      spec.angular_velocity_radps = Vec3(uniformFromBits(rng(), -2, 2), uniformFromBits(rng(), -2, 2), uniformFromBits(rng(), -2, 2));
    if (k % 5 == 0)
      spec.external_force_n = Vec3(uniformFromBits(rng(), -500, 500), 0.0, uniformFromBits(rng(), -500, 500));
    spec.kinematic = k % 50 == 7;
    if (k == 7)
      spec.angular_velocity_radps.y() = -0.0;  // a kick by zero loads would make it +0
    world.addParticle(spec);
  }
  for (int k = 0; k < 6; ++k)
  {
    ParticleSpec resting = sphere(200 + k, 0.3, Vec3(20.0 + 1.2 * k, 0.0, -3.0 + 0.3 - 1e-4));
    resting.angular_velocity_radps = Vec3(0.0, 0.0, 0.5 + k);
    world.addParticle(resting);
  }
  const Water& water = *s.water;
  const double gravity = -s.gravity_mps2.z();
  const auto bodyLoads = [&](const ParticleStore& p, std::size_t i) {
    Vec3 force = p.mass_kg[i] * s.gravity_mps2 + p.external_force_n[i];
    force.z() += buoyancyForceN(water, gravity, p.x_m[i].z(), p.radius_m[i]);
    const SphereDrag drag =
        sphereDrag(water, p.x_m[i].z(), p.radius_m[i], std::pow(p.radius_m[i], 5), p.v_mps[i], p.omega_radps[i]);
    return std::make_pair(Vec3(force + drag.force_n), drag.torque_nm);
  };
  world.evaluateForces();
  const ParticleStore before = world.particles();
  int submerged = 0, cut = 0;
  for (std::size_t i = 0; i < before.size(); ++i)
  {
    const auto [force, torque] = bodyLoads(before, i);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_EQ(before.body_force_n[i][c], force[c]) << "particle " << before.id[i] << ", component " << c;
      EXPECT_EQ(before.body_torque_nm[i][c], torque[c]) << "particle " << before.id[i] << ", component " << c;
    }
    const double depth = submergedDepthM(water.level_m, before.x_m[i].z(), before.radius_m[i]);
    submerged += depth == 2.0 * before.radius_m[i] ? 1 : 0;
    cut += depth > 0.0 && depth < 2.0 * before.radius_m[i] ? 1 : 0;
    EXPECT_EQ(before.rolling_resistance_nm[i] > 0.0, before.id[i] >= 200) << "particle " << before.id[i];
  }
  ASSERT_GT(submerged, 10);
  ASSERT_GT(cut, 10);

  world.step();
  const ParticleStore& after = world.particles();
  ASSERT_EQ(after.id, before.id);
  const double h = 0.5 * s.time_step_s;
  int rolling = 0, kinematic = 0;
  for (std::size_t i = 0; i < after.size(); ++i)
  {
    if (before.kinematic[i])
    {
      // A kinematic body moves with its schedule's velocity and keeps its spin (to the sign of a
      // zero); neither half kick changes them.
      const Vec3 v = before.schedules[before.schedule_index[i]].velocityAt(h);
      const Vec3 x = before.x_m[i] + s.time_step_s * v;
      ASSERT_NE(before.omega_radps[i], Vec3::Zero()) << "particle " << before.id[i];
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_EQ(after.v_mps[i][c], v[c]) << "particle " << after.id[i] << ", component " << c;
        EXPECT_EQ(after.omega_radps[i][c], before.omega_radps[i][c]) << "particle " << after.id[i];
        EXPECT_EQ(std::signbit(after.omega_radps[i][c]), std::signbit(before.omega_radps[i][c]))
            << "particle " << after.id[i] << ", component " << c;
        EXPECT_EQ(after.x_m[i][c], x[c]) << "particle " << after.id[i] << ", component " << c;
      }
      ++kinematic;
      continue;
    }
    // The first half kick and the drift with the loads at t = 0, then the closing half kick with
    // the contact loads (and rolling friction's torque) and the body loads at the new state.
    ParticleStore mid = before;
    mid.v_mps[i] += (h * before.inv_mass_per_kg[i]) * (before.force_n[i] + before.body_force_n[i]);
    mid.omega_radps[i] += (h * before.inv_inertia_per_kgm2[i]) * (before.torque_nm[i] + before.body_torque_nm[i]);
    mid.x_m[i] += s.time_step_s * mid.v_mps[i];
    if (after.rolling_resistance_nm[i] > 0.0)
    {
      // The pass adds the rolling friction's torque to the contact torque, which is zero here.
      const Vec3 tau = rollingFrictionTorqueNm(after.rolling_resistance_nm[i], mid.omega_radps[i],
                                               before.inertia_kgm2[i] / s.time_step_s);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(after.torque_nm[i][c], tau[c]) << "particle " << after.id[i] << ", component " << c;
      ++rolling;
    }
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(after.x_m[i][c], mid.x_m[i][c]) << "particle " << after.id[i] << ", component " << c;
    const auto [force, torque] = bodyLoads(mid, i);
    const Vec3 v = mid.v_mps[i] + (h * before.inv_mass_per_kg[i]) * (after.force_n[i] + force);
    const Vec3 omega = mid.omega_radps[i] + (h * before.inv_inertia_per_kgm2[i]) * (after.torque_nm[i] + torque);
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_EQ(after.v_mps[i][c], v[c]) << "particle " << after.id[i] << ", component " << c;
      EXPECT_EQ(after.omega_radps[i][c], omega[c]) << "particle " << after.id[i] << ", component " << c;
    }
  }
  EXPECT_EQ(rolling, 6);
  EXPECT_EQ(kinematic, 3);
}

TEST(Stability, ATooLargeStepIsDetectedAndNamed)
{
  WorldSettings s = noGravity();
  s.time_step_s = 5e-3;  // about 7 Rayleigh steps
  World world(s);
  world.addParticle(sphere(0, 0.3, Vec3(0.0, 0.0, 0.0), Vec3(2.0, 0.0, 0.0)));
  world.addParticle(sphere(1, 0.3, Vec3(0.61, 0.0, 0.0), Vec3(-2.0, 0.0, 0.0)));
  try
  {
    for (int k = 0; k < 1000; ++k)
      world.step();
    FAIL() << "the run should have been stopped";
  }
  catch (const InstabilityError& e)
  {
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("time step"), std::string::npos);
  }
}

TEST(Stability, ANonFiniteStateStopsTheRunWithinAStepNamingTheParticle)
{
  // A NaN or an infinite load on one sphere of three, with the speed bound and the energy guard
  // off: only the step's finiteness test can stop the run, and it must do so in the first step,
  // with the particle's id. (The infinite position also makes the neighbour list due for a
  // rebuild, which must wait rather than put the sphere in a cell.)
  for (const double load : { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
    for (int bad = 0; bad < 3; ++bad)
    {
      WorldSettings s = noGravity();
      s.time_step_s = 1e-4;
      s.max_speed_mps = std::numeric_limits<double>::infinity();
      s.energy_check_interval = 0;
      World world(s);
      for (int k = 0; k < 3; ++k)
      {
        ParticleSpec p = sphere(10 + k, 0.3, Vec3(2.0 * k, 0.0, 0.0));
        if (k == bad)
          p.external_force_n = Vec3(0.0, 0.0, load);
        world.addParticle(p);
      }
      try
      {
        for (int step = 0; step < 3; ++step)
          world.step();
        FAIL() << "the run should have been stopped, load " << load << " on sphere " << bad;
      }
      catch (const InstabilityError& e)
      {
        const std::string expected = "(step 0): particle " + std::to_string(10 + bad) + " has a non-finite position";
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      }
    }
}

TEST(Packing, BuoyantBlocksPackAgainstTheLidDeterministically)
{
  BuoyantPackingSpec spec;
  spec.count = 120;
  spec.domain_radius_m = 2.5;
  spec.seed = 11;
  const BuoyantPacking a = packUnderLid(spec);
  const BuoyantPacking b = packUnderLid(spec);
  ASSERT_EQ(a.particles.size(), 120u);
  EXPECT_TRUE(a.settled);
  double top = -1e9;
  for (std::size_t k = 0; k < a.particles.size(); ++k)
  {
    const ParticleSpec& p = a.particles[k];
    EXPECT_EQ(p.position_m, b.particles[k].position_m);  // deterministic for a seed
    EXPECT_GE(p.radius_m, spec.radius_min_m);
    EXPECT_LE(p.radius_m, spec.radius_max_m);
    EXPECT_LT(p.position_m.z() + p.radius_m, spec.lid_z_m + 0.01 * p.radius_m);  // below the lid
    EXPECT_LT(std::hypot(p.position_m.x(), p.position_m.y()) + p.radius_m, spec.domain_radius_m + 0.01);
    top = std::max(top, p.position_m.z() + p.radius_m);
  }
  EXPECT_GT(top, spec.lid_z_m - 0.01);  // the top layer touches the lid
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
/// Every bond links to the candidate of its own pair or to none (and then no candidate is its
/// pair), and exactly the linked candidates are flagged bonded: for pair and geometry bonds.
void expectBondLinksConsistent(const World& world)
{
  const auto check = [](const BondTable& bonds, const std::vector<int>& first, const std::vector<int>& second,
                        const std::vector<std::uint8_t>& bonded) {
    std::set<std::pair<int, int>> candidates;
    for (std::size_t c = 0; c < first.size(); ++c)
      candidates.emplace(first[c], second[c]);
    std::size_t linked = 0;
    for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      const int c = bonds.contact[k];
      if (c < 0)
      {
        EXPECT_EQ(candidates.count({ bonds.i[k], bonds.j[k] }), 0u) << "bond " << k << " is not linked";
        continue;
      }
      ++linked;
      EXPECT_EQ(first[c], bonds.i[k]) << "bond " << k;
      EXPECT_EQ(second[c], bonds.j[k]) << "bond " << k;
      EXPECT_EQ(bonded[c], 1) << "bond " << k;
    }
    EXPECT_EQ(static_cast<std::size_t>(std::count(bonded.begin(), bonded.end(), 1)), linked);
  };
  const ContactTable& contacts = world.contacts();
  check(world.pairBonds(), contacts.pairs.i, contacts.pairs.j, contacts.pairs.bonded);
  check(world.wallBonds(), contacts.walls.particle, contacts.walls.wall, contacts.walls.bonded);
}

TEST(BondedContact, LinksStayRightThroughRebuildsBreaksAndLateFormation)
{
  // A packing that shifts under weak bonds: rebuilds and failures, then bonds formed again
  // mid-run (after the neighbour lists exist), which must link at once.
  BuoyantPackingSpec spec;
  spec.count = 150;
  spec.domain_radius_m = 2.5;
  spec.seed = 5;
  const BuoyantPacking packing = packUnderLid(spec);
  WorldSettings s;
  s.water = Water();
  s.time_step_s = 1.2e-4;
  World world(s);
  for (WallSpec wall : packingWalls(spec, s.particle_material))
  {
    wall.bonded = true;
    world.addWall(wall);
  }
  for (const ParticleSpec& p : packing.particles)
    world.addParticle(p);
  BondParams bonds;
  bonds.strength_pa = 1e3;  // the paper's weakest: the packing's residual motion breaks some
  ASSERT_GT(world.formBonds(bonds, 0.01), 100u);
  ASSERT_GT(world.wallBonds().size(), 0u);
  for (int k = 0; k < 1500; ++k)
  {
    world.step();
    if (k % 50 == 0)
      expectBondLinksConsistent(world);
  }
  EXPECT_GT(world.brokenBonds().size(), 0u);
  ASSERT_GT(world.formBonds(bonds, 0.01), 100u);
  expectBondLinksConsistent(world);
  for (int k = 0; k < 200; ++k)
    world.step();
  expectBondLinksConsistent(world);
}

TEST(RollingFriction, TheSpinGuardFollowsTheTimeStepAndNewParticles)
{
  // A block resting on a floor spins about the contact normal (no sliding, only rolling
  // friction), with so much rolling friction that the guard binds: each kick removes h/dt of the
  // spin the torque was formed with, tau = -(I/dt) omega. The step keeps I/dt per particle; it must
  // follow a change of dt and a particle added later.
  WorldSettings settings;
  settings.time_step_s = 1e-5;
  settings.particle_material.rolling_friction = 1.0;
  World world(settings);
  WallSpec floor;
  floor.type = WallType::Plane;
  floor.material = settings.particle_material;
  world.addWall(floor);
  const double r = 0.3, omega0 = 1e-5;
  ParticleSpec spinning = sphere(0, r, Vec3(0.0, 0.0, r - 1e-4));
  spinning.angular_velocity_radps = Vec3(0.0, 0.0, omega0);
  world.addParticle(spinning);
  const auto spin = [&](std::size_t i) { return world.particles().omega_radps[i].z(); };
  // dt: omega0 - (h/dt) omega0 = omega0/2 after the first kick, half of that after the second.
  world.step();
  EXPECT_NEAR(spin(0), omega0 / 4.0, 1e-9 * omega0);
  // dt/3: the first kick still uses the torque formed at dt, -(I/dt) omega0/2, so
  // omega0/4 - (1/6) omega0/2 = omega0/6; the second the new I/(dt/3): omega0/12 (a guard left
  // at I/dt would give 5 omega0/36).
  world.setTimeStepS(settings.time_step_s / 3.0);
  world.step();
  EXPECT_NEAR(spin(0), omega0 / 12.0, 1e-9 * omega0);
  // A block added now, larger, far away: its own I/(dt/3) from its first step on.
  ParticleSpec late = sphere(1, 0.45, Vec3(3.0, 0.0, 0.45 - 1e-4));
  late.angular_velocity_radps = Vec3(0.0, 0.0, omega0);
  world.addParticle(late);
  world.step();
  EXPECT_NEAR(spin(1), omega0 / 4.0, 1e-9 * omega0);
  EXPECT_GT(world.particles().force_n[1].z(), 0.0);  // it rests on the floor: the guard had a load
}

TEST(Particles, OrderedInSlabsWalksSlabsAlongXAndEachAlongAZCurveInYZ)
{
  // Cells of the largest radius, 0.5 m, from the lowest corner (0.05, 0, 0): ids 0-5 lie in the
  // first slab, id 6 in the second; within the slab the Z-order curve of the (y, z) cells runs
  // (0,0) (1,0) (0,1) (1,1) (2,0): id 5 comes after id 4 although its x is the smallest. Ids 0
  // and 1 share a cell and an x: the lower id first.
  std::vector<ParticleSpec> specs;
  specs.push_back(sphere(6, 0.5, Vec3(0.6, 0.0, 0.0)));
  specs.push_back(sphere(5, 0.5, Vec3(0.05, 1.1, 0.0)));
  specs.push_back(sphere(4, 0.5, Vec3(0.4, 0.6, 0.6)));
  specs.push_back(sphere(3, 0.5, Vec3(0.3, 0.0, 0.6)));
  specs.push_back(sphere(2, 0.5, Vec3(0.2, 0.6, 0.0)));
  specs.push_back(sphere(1, 0.5, Vec3(0.1, 0.0, 0.0)));
  specs.push_back(sphere(0, 0.4, Vec3(0.1, 0.0, 0.1)));
  const std::vector<ParticleSpec> ordered = orderedInSlabs(specs);
  ASSERT_EQ(ordered.size(), specs.size());
  std::vector<int> ids;
  for (const ParticleSpec& p : ordered)
    ids.push_back(p.id);
  EXPECT_EQ(ids, (std::vector<int>{ 0, 1, 2, 3, 4, 5, 6 }));
  EXPECT_EQ(ordered[0].position_m, Vec3(0.1, 0.0, 0.1));  // the whole spec moves with its id
  EXPECT_EQ(ordered[0].radius_m, 0.4);
  const std::vector<std::size_t> order = orderInSlabs(specs);
  EXPECT_EQ(order, (std::vector<std::size_t>{ 6, 5, 4, 3, 2, 1, 0 }));
}

/// Every column of a bond table as bytes, in forEachColumn's order.
struct ColumnBytes : BondTable::ColumnVisitor
{
  std::vector<std::vector<unsigned char>> out;
  template <typename T>
  void add(const std::vector<T>& c)
  {
    const auto* b = reinterpret_cast<const unsigned char*>(c.data());
    out.emplace_back(b, b + c.size() * sizeof(T));
  }
  void column(std::vector<int>& c) override { add(c); }
    void column(std::vector<std::uint8_t>& c) override { add(c); }
    void column(std::vector<float>& c) override { add(c); }
    void column(std::vector<double>& c) override { add(c); }
    void column(std::vector<BondStatus>& c) override { add(c); }
};

std::vector<std::vector<unsigned char>> columnBytes(BondTable& table)
{
  ColumnBytes bytes;
  table.visitColumns(bytes);
  return bytes.out;
}

TEST(BondTable, RemovingBrokenBondsOnSeveralThreadsKeepsEveryColumnAsOneThreadDoes)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BondTable one;
  for (int k = 0; k < 500; ++k)
  {
    one.add(k, k + 1 + static_cast<int>(10 * u(rng)), bondSection(0.1 + 0.1 * u(rng)), 1e5 * (1.0 + u(rng)),
            Vec3(u(rng), u(rng), 1.0).normalized());
    one.normal_force_n[k] = u(rng), one.shear_force_y_n[k] = u(rng), one.damage[k] = u(rng);
    one.contact[k] = u(rng) < 0.5 ? -1 : k;
    if (u(rng) < 0.2)
      one.state[k] = BondStatus::Broken;
  }
  const std::size_t broken = static_cast<std::size_t>(std::count(one.state.begin(), one.state.end(), BondStatus::Broken));
  ASSERT_GT(broken, 50u);
  for (int threads : { 2, 3, 4 })
  {
    BondTable several = one;
    BondTable reference = one;
    EXPECT_EQ(reference.removeBroken(1), broken);
    EXPECT_EQ(several.removeBroken(threads), broken);
    EXPECT_EQ(columnBytes(several), columnBytes(reference)) << threads << " threads";
    std::vector<int> kept_i, kept_contact;  // the survivors in order, filtered here independently
    for (std::size_t k = 0; k < one.size(); ++k)
      if (one.state[k] != BondStatus::Broken)
        kept_i.push_back(one.i[k]), kept_contact.push_back(one.contact[k]);
    EXPECT_EQ(several.i, kept_i);
    EXPECT_EQ(several.contact, kept_contact);
    EXPECT_EQ(several.size(), 500u - broken);
    EXPECT_EQ(std::count(several.state.begin(), several.state.end(), BondStatus::Broken), 0);
  }
}

// The memory aim of issue 28 is at most 1 KiB per block of a stepping bonded world. A block holds
// about 250 bytes of its own columns and about 4 contact candidates, and a bonded bed about 3.3
// bonds per block. Budgets that keep a bonded block under the aim with a margin: a candidate row
// at most 40 bytes, a bond at most 140 (250 + 4 x 40 + 3.3 x 140 = 872, plus the tables' slack).
// The columns are 34 and 133 bytes now; an 8-byte column added to either goes over.
TEST(BondTable, ABondsColumnsFitTheMemoryBudgetOfABondedBlock)
{
  BondTable table;
  table.add(0, 1, bondSection(0.1), 1e5, Vec3(0.0, 0.0, 1.0));
  std::size_t bytes = 0;
  for (const std::vector<unsigned char>& column : columnBytes(table))
    bytes += column.size();
  EXPECT_LE(bytes, 140u);
}

TEST(ContactTable, ACandidatesColumnsFitTheMemoryBudgetOfABlock)
{
  ContactTable table;
  table.replacePairs({ ParticlePair(0, 1) });
  ASSERT_EQ(table.pairs.size(), 1u);
  std::size_t bytes = 0;
  forEachPairContactColumn(table.pairs, [&](const auto& column) { bytes += column.size() * sizeof(column[0]); });
  EXPECT_LE(bytes, 40u);
}

TEST(Determinism, OneToFourThreadsAndAnyInputOrderGiveBitwiseIdenticalStates)
{
  // Bonds to the lid and the wall too, weak enough that some fail while the packing shifts:
  // rebuilds, failures and the geometry bonds all run on every thread count. The blocks come in
  // the slab order, and shuffled twice: the World sorts them into its own order, the same for any
  // permutation, so every run is the same to the bit, and addedOrder maps back to the input's.
  BuoyantPackingSpec spec;
  spec.count = 150;
  spec.domain_radius_m = 2.5;
  spec.seed = 5;
  const BuoyantPacking packing = packUnderLid(spec);
  struct Final
  {
    std::vector<Vec3> x, v, omega;  // by block id
    std::size_t broken = 0;
    Vec3 lid_force = Vec3::Zero();
    double balance_j = 0.0;
  };
  const auto run = [&](int threads, std::optional<unsigned> shuffle) {
    WorldSettings s;
    s.water = Water();
    s.time_step_s = 1.2e-4;
    s.threads = threads;
    World world(s);
    for (WallSpec wall : packingWalls(spec, s.particle_material))
    {
      wall.bonded = true;
      world.addWall(wall);
    }
    std::vector<ParticleSpec> blocks = orderedInSlabs(packing.particles);
    if (shuffle)
      std::shuffle(blocks.begin(), blocks.end(), std::mt19937(*shuffle));
    for (const ParticleSpec& p : blocks)
      world.addParticle(p);
    BondParams bonds;
    bonds.strength_pa = 1e3;  // the paper's weakest: some break while the packing shifts
    EXPECT_GT(world.formBonds(bonds, 0.01), 100u);
    for (int k = 0; k < 800; ++k)
      world.step();
    // The split is real: more than two chunks hold work, so several run at once.
    const std::vector<std::size_t>& cuts = world.chunkCuts();
    int busy = 0;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c)
      busy += cuts[c + 1] > cuts[c] ? 1 : 0;
    EXPECT_GT(busy, 4);
    const ParticleStore& p = world.particles();
    for (std::size_t k = 0; k < blocks.size(); ++k)
      EXPECT_EQ(p.id[world.addedOrder()[k]], blocks[k].id) << k;  // the input's order, kept
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_EQ(world.addedOrder()[world.addedPosition()[i]], i);
    Final f{ std::vector<Vec3>(p.size()), std::vector<Vec3>(p.size()), std::vector<Vec3>(p.size()),
             world.brokenBonds().size(), world.wallForceN(0), world.energy().balanceJ() };
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      f.x[p.id[i]] = p.x_m[i];
      f.v[p.id[i]] = p.v_mps[i];
      f.omega[p.id[i]] = p.omega_radps[i];
    }
    return f;
  };
  std::vector<std::pair<std::string, Final>> finals;
  for (int threads : { 1, 2, 3, 4 })
    finals.emplace_back(std::to_string(threads) + " threads", run(threads, std::nullopt));
  finals.emplace_back("shuffled, 1 thread", run(1, 11u));
  finals.emplace_back("shuffled otherwise, 3 threads", run(3, 12u));
  EXPECT_GT(finals[0].second.broken, 0u);
  for (std::size_t t = 1; t < finals.size(); ++t)
  {
    SCOPED_TRACE(finals[t].first);
    const Final &a = finals[0].second, &b = finals[t].second;
    EXPECT_EQ(b.broken, a.broken);
    EXPECT_EQ(b.lid_force, a.lid_force);
    EXPECT_EQ(b.balance_j, a.balance_j);
    for (std::size_t i = 0; i < a.x.size(); ++i)
    {
      EXPECT_EQ(b.x[i], a.x[i]) << "block " << i;
      EXPECT_EQ(b.v[i], a.v[i]) << "block " << i;
      EXPECT_EQ(b.omega[i], a.omega[i]) << "block " << i;
    }
  }
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
TEST(Determinism, ABedBeyondTheCachesStepsTheSameOnAnyThreadCount)
{
  // A bed of the size from which the contact and bond loops prefetch their partners, so that
  // their large-bed path runs here. A lattice of slightly overlapping spheres whose half at y < 0
  // is bonded before the other half is added; sorted again after that, so that every chunk (a
  // slab along x) holds bonds and touching unbonded pairs, on every thread count.
  constexpr int kNx = 50, kNy = 40, kNz = 25;
  static_assert(static_cast<std::size_t>(kNx) * kNy * kNz >= step::kPrefetchPartnersFromParticles);
  constexpr double kSpacingM = 0.497;
  const auto run = [&](int threads) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    WorldSettings s;
    s.time_step_s = 1e-4;
    s.threads = threads;
    World world(s);
    std::mt19937_64 rng(7);
    std::vector<ParticleSpec> later;
    int id = 0;
    for (int ix = 0; ix < kNx; ++ix)
      for (int iy = 0; iy < kNy; ++iy)
        for (int iz = 0; iz < kNz; ++iz)
        {
          const double r = uniformFromBits(rng(), 0.2495, 0.2505);
          const double vx = uniformFromBits(rng(), -0.05, 0.05), vy = uniformFromBits(rng(), -0.05, 0.05),
                       vz = uniformFromBits(rng(), -0.05, 0.05);
          const ParticleSpec p = sphere(id++, r, Vec3(ix * kSpacingM, (iy - kNy / 2) * kSpacingM, iz * kSpacingM),
                                        Vec3(vx, vy, vz));
          if (iy < kNy / 2)
            world.addParticle(p);
          else
            later.push_back(p);
        }
    EXPECT_GT(world.formBonds(BondParams(), 0.0), 50000u);
    for (const ParticleSpec& p : later)
      world.addParticle(p);
    const ParticleStore& p = world.particles();
    world.reorderParticles(orderInSlabs(p.x_m, p.radius_m, p.id));
    for (int k = 0; k < 10; ++k)
      world.step();
    // Every chunk evaluated bonds and touching unbonded pairs in the last step.
    const std::vector<std::size_t>& cuts = world.chunkCuts();
    const PairContacts& pairs = world.contacts().pairs;
    std::vector<std::size_t> bonds_in(cuts.size() - 1, 0), touching_in(cuts.size() - 1, 0);
    const auto chunkOf = [&](int i) {
      return static_cast<std::size_t>(std::upper_bound(cuts.begin(), cuts.end(), static_cast<std::size_t>(i)) -
                                      cuts.begin() - 1);
    };
    for (int i : world.pairBonds().i)
      ++bonds_in[chunkOf(i)];
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (pairs.touching[k] && !pairs.bonded[k])
        ++touching_in[chunkOf(pairs.i[k])];
    for (std::size_t c = 0; c < bonds_in.size(); ++c)
    {
      EXPECT_GT(bonds_in[c], 1000u) << "chunk " << c;
      EXPECT_GT(touching_in[c], 1000u) << "chunk " << c;
    }
    std::vector<Vec3> state(3 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      state[3 * p.id[i]] = p.x_m[i];
      state[3 * p.id[i] + 1] = p.v_mps[i];
      state[3 * p.id[i] + 2] = p.omega_radps[i];
    }
    return state;
  };
  const std::vector<Vec3> one = run(1);
  for (int threads : { 2, 3 })
  {
    const std::vector<Vec3> several = run(threads);
    std::size_t differing = 0;
    for (std::size_t k = 0; k < one.size(); ++k)
      differing += several[k] == one[k] ? 0 : 1;
    EXPECT_EQ(differing, 0u) << threads << " threads";
  }
}

TEST(Walls, RingProximityIsTheDistanceToTheAnnularSolid)
{
  WallSpec slab;
  slab.type = WallType::Ring;
  slab.point_m = Vec3(0.0, 0.0, 0.0);
  slab.axis = Vec3::UnitZ();
  slab.inner_radius_m = 1.5;
  slab.radius_m = 10.0;
  slab.bottom_m = -0.761;
  slab.top_m = 0.089;
  const Vec3 none = Vec3::Zero();
  // Below the underside.
  WallProximity p = wallProximity(slab, none, Vec3(3.0, 4.0, -1.0));
  EXPECT_NEAR(p.distance_m, 0.239, 1e-12);
  EXPECT_NEAR((p.normal - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  // In the hole, level with the slab: the hole's face is 0.5 m away, facing the axis.
  p = wallProximity(slab, none, Vec3(0.0, 1.0, -0.3));
  EXPECT_NEAR(p.distance_m, 0.5, 1e-12);
  EXPECT_NEAR((p.normal - Vec3(0, -1, 0)).norm(), 0.0, 1e-12);
  // Below the hole's lower edge: the distance to the edge circle.
  p = wallProximity(slab, none, Vec3(1.2, 0.0, -1.161));
  EXPECT_NEAR(p.distance_m, 0.5, 1e-12);
  EXPECT_NEAR((p.normal - Vec3(-0.6, 0.0, -0.8)).norm(), 0.0, 1e-12);
  // Just inside the solid under the underside: negative distance, out through the bottom face.
  p = wallProximity(slab, none, Vec3(5.0, 0.0, -0.75));
  EXPECT_NEAR(p.distance_m, -0.011, 1e-12);
  EXPECT_NEAR((p.normal - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  // A disk (the indenter) moved down by 0.2 m.
  WallSpec plug = slab;
  plug.inner_radius_m = 0.0;
  plug.radius_m = 1.5;
  p = wallProximity(plug, Vec3(0.0, 0.0, -0.2), Vec3(0.3, 0.0, -1.5));
  EXPECT_NEAR(p.distance_m, 1.5 - 0.961, 1e-12);
  EXPECT_NEAR((p.normal - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
TEST(ContactHistory, TheFirstStepAddsOneIncrementNotTwo)
{
  // The t = 0 force evaluation must not advance the Mindlin spring: no time has passed yet.
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 1e-5;
  World world(s);
  ParticleSpec a, b;
  a.id = 0;
  a.radius_m = b.radius_m = 0.3;
  b.id = 1;
  b.position_m = Vec3(0.5999, 0.0, 0.0);  // 0.1 mm overlap
  b.velocity_mps = Vec3(0.0, 0.02, 0.0);  // sliding tangentially
  b.kinematic = true;
  world.addParticle(a);
  world.addParticle(b);
  world.step();
  const PairContacts& c = world.contacts().pairs;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c.tangential_history_m[0].norm(), 0.02 * 1e-5, 0.02 * 0.02 * 1e-5);
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
/// No gravity, a step of 1e-5 s: the settings of the sliding pair below.
WorldSettings slidingPairSettings()
{
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 1e-5;
  return s;
}

/// A pair in contact sliding tangentially at 0.02 m/s: a kinematic block of 0.3 m drags a free
/// block of 3 m, a thousand times heavier, which barely moves; 0.1 mm of overlap.
World slidingPair(const WorldSettings& s)
{
  World world(s);
  ParticleSpec a, b;
  a.id = 0;
  a.radius_m = 3.0;
  b.id = 1;
  b.radius_m = 0.3;
  b.position_m = Vec3(3.2999, 0.0, 0.0);
  b.velocity_mps = Vec3(0.0, 0.02, 0.0);
  b.kinematic = true;
  world.addParticle(a);
  world.addParticle(b);
  return world;
}

TEST(BondedContact, TheBondLoopCarriesItsPairsContactOnAndHandsItBack)
{
  // A pair in contact slides tangentially at a steady rate (a kinematic block drags a free block a
  // thousand times heavier, which barely moves): its Mindlin history grows by v_t dt a step. A
  // bond formed mid-run evaluates that contact from then on, carries its history on while it
  // holds (through rebuilds), and on failure hands it back to the contact loop: after N steps the
  // history is N v_t dt whichever loop evaluated it (to a tenth of a step: the bond tugs the heavy
  // block a little).
  // A restart at the formation or at the failure would lose ten steps or more.
  const WorldSettings s = slidingPairSettings();
  World world = slidingPair(s);
  ParticleSpec fast;  // far away and fast: neighbour rebuilds while the bond loop has the contact
  fast.id = 2;
  fast.radius_m = 0.3;
  fast.position_m = Vec3(-20.0, 0.0, 0.0);
  fast.velocity_mps = Vec3(0.0, 0.0, -1000.0);  // a skin's half every few steps
  fast.kinematic = true;
  world.addParticle(fast);
  const double per_step = 0.02 * s.time_step_s;
  int steps = 0;
  for (; steps < 10; ++steps)
    world.step();
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), steps * per_step, 0.1 * per_step);
  const auto builds_before_bond = world.neighborSearch().buildCount();

  BondParams bond;
  bond.strength_pa = 200.0;                // S_t A v_t dt = 20 Pa of shear a step: fails in about ten steps
  bond.dissipation_distance_m = 1e-12;     // brittle: broken at the onset
  ASSERT_EQ(world.formBonds(bond, 0.0), 1u);
  ASSERT_EQ(world.pairBonds().contact[0], 0);  // the bond is linked to the pair's candidate
  EXPECT_EQ(world.contacts().pairs.bonded[0], 1);  // which the contact loop now leaves to it
  world.step();
  ++steps;
  EXPECT_EQ(world.touchingContactCount(), 1u);
  EXPECT_EQ(world.contacts().pairs.touching[0], 1);
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), steps * per_step, 0.1 * per_step);

  for (; world.brokenBonds().empty() && steps < 200; ++steps)
    world.step();
  ASSERT_EQ(world.brokenBonds().size(), 1u);
  EXPECT_GT(steps, 13);  // it held for a few steps
  EXPECT_GT(world.neighborSearch().buildCount(), builds_before_bond + 2);  // and through rebuilds
  EXPECT_EQ(world.contacts().pairs.bonded[0], 0);  // back to the contact loop
  EXPECT_EQ(world.touchingContactCount(), 1u);
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), steps * per_step, 0.1 * per_step);
  world.step();
  ++steps;
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), steps * per_step, 0.1 * per_step);
}
}  // namespace
}  // namespace ice_ridge_dem

namespace ice_ridge_dem
{
namespace
{
TEST(BondedContact, FormingBondsAgainHandsTheLiveContactBack)
{
  // A pair sliding in contact is bonded, then bonds are formed again with a gap that bonds
  // nothing: the pair's contact goes back to the contact loop with the history the bond carried
  // on, not the one frozen at the first formation.
  const WorldSettings s = slidingPairSettings();
  World world = slidingPair(s);
  const double per_step = 0.02 * s.time_step_s;
  for (int k = 0; k < 10; ++k)
    world.step();
  BondParams strong;
  strong.strength_pa = 1e9;
  ASSERT_EQ(world.formBonds(strong, 0.0), 1u);
  for (int k = 0; k < 10; ++k)
    world.step();
  ASSERT_EQ(world.formBonds(strong, -1.0), 0u);
  EXPECT_EQ(world.contacts().pairs.bonded[0], 0);
  EXPECT_EQ(world.touchingContactCount(), 1u);
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), 20 * per_step, 0.1 * per_step);
  world.step();
  EXPECT_NEAR(world.contacts().pairs.tangential_history_m[0].norm(), 21 * per_step, 0.1 * per_step);
}

TEST(BondedContact, KinematicBodiesBondedTogetherHaveNoContact)
{
  // Two kinematic blocks overlapping at rest and both overlapping a floor, all bonded: the contact loops never pair kinematic bodies with each other or with walls, and the
  // bond loops must not either. At rest the bonds carry nothing, so no load at all.
  WorldSettings s;
  s.gravity_mps2 = Vec3::Zero();
  s.time_step_s = 1e-5;
  World world(s);
  WallSpec floor;
  floor.type = WallType::Plane;
  floor.point_m = Vec3(0.0, 0.0, -0.2999);  // 0.1 mm into both blocks
  floor.bonded = true;
  floor.material = s.particle_material;
  world.addWall(floor);
  ParticleSpec a, b;
  a.id = 0;
  a.radius_m = b.radius_m = 0.3;
  a.kinematic = b.kinematic = true;
  b.id = 1;
  b.position_m = Vec3(0.5999, 0.0, 0.0);  // 0.1 mm overlap with block 0
  world.addParticle(a);
  world.addParticle(b);
  ASSERT_EQ(world.formBonds(BondParams(), 0.0), 3u);  // the pair, and each block to the floor
  ASSERT_EQ(world.pairBonds().size(), 1u);
  world.step();
  EXPECT_EQ(world.touchingContactCount(), 0u);
  EXPECT_EQ(world.particles().force_n[0], Vec3::Zero());
  EXPECT_EQ(world.particles().force_n[1], Vec3::Zero());
  EXPECT_EQ(world.wallForceN(0), Vec3::Zero());
}
}  // namespace
}  // namespace ice_ridge_dem

// Rigid clumps of spheres in the World (issue 27, step 2): closed-form checks of the clump's
// motion through World::step, its contacts, its buoyancy, the energy ledger, the thread count
// and checkpoints.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/clump_mass.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "ice_ridge_dem/engine/world.h"
#include "test_support.h"

using namespace ice_ridge_dem;

namespace
{
/// A flat slab of nx x ny overlapping spheres of radius r, `pitch` apart, ids from first_id.
ClumpSpec slab(int id, const Vec3& position_m, int first_id, int nx = 3, int ny = 2, double r = 0.3,
               double pitch = 0.4)
{
  ClumpSpec c;
  c.id = id;
  c.position_m = position_m;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b)
      c.members.push_back(ClumpMemberSpec{ first_id++, Vec3((a - 0.5 * (nx - 1)) * pitch, (b - 0.5 * (ny - 1)) * pitch, 0.0), r });
  return c;
}

/// An asymmetric L of three spheres of different radii.
ClumpSpec lShape(int id, const Vec3& position_m, int first_id)
{
  ClumpSpec c;
  c.id = id;
  c.position_m = position_m;
  c.members = { { first_id, Vec3(0.0, 0.0, 0.0), 0.3 },
                { first_id + 1, Vec3(0.45, 0.0, 0.0), 0.25 },
                { first_id + 2, Vec3(0.0, 0.35, 0.1), 0.2 } };
  return c;
}

WorldSettings settings(double dt = 1e-4)
{
  WorldSettings s;
  s.time_step_s = dt;
  s.threads = 1;
  return s;
}

WallSpec floorWall(const Vec3& normal = Vec3::UnitZ())
{
  WallSpec w;
  w.name = "floor";
  w.axis = normal;
  return w;
}

double draftOf(const World& world, const Clump& clump, double level_m)
{
  double lowest = 1e300;
  for (std::size_t k = 0; k < clump.member_index.size(); ++k)
    lowest = std::min(lowest, world.particles().x_m[clump.member_index[k]].z() - clump.member_radius_m[k]);
  return level_m - lowest;
}
}  // namespace

TEST(ClumpWorld, AFreeClumpFallsAtGAndKeepsItsSpin)
{
  WorldSettings s = settings(1e-4);
  World world(s);
  ClumpSpec spec = lShape(1, Vec3(0.0, 0.0, 10.0), 10);
  spec.velocity_mps = Vec3(0.5, -0.2, 1.0);
  spec.angular_velocity_radps = Vec3(1.3, -0.7, 2.1);  // tumbling about no principal axis
  world.addClump(spec);
  world.evaluateForces();
  const Clump& c0 = world.clumps().clumps[0];
  const Vec3 momentum0 = worldAngularMomentum(c0.rotation);
  const double rotational0 = rotationalKineticEnergyJ(c0.rotation, c0.principal_moments_kgm2);
  const int steps = 100000;
  for (int k = 0; k < steps; ++k)
    world.step();
  const Clump& c = world.clumps().clumps[0];
  const double t = world.timeS();
  const Vec3 expected = spec.position_m + t * spec.velocity_mps + 0.5 * t * t * s.gravity_mps2;
  const double position_error = (c.x_m - expected).norm();
  const double momentum_error = (worldAngularMomentum(c.rotation) - momentum0).norm() / momentum0.norm();
  const double energy_error =
      std::abs(rotationalKineticEnergyJ(c.rotation, c.principal_moments_kgm2) - rotational0) / rotational0;
  RecordProperty("position_error_m", std::to_string(position_error));
  RecordProperty("angular_momentum_error", std::to_string(momentum_error));
  std::printf("free clump after %d steps (t = %g s): position error %.3g m, |dL|/|L| %.3g, |dT|/T %.3g\n", steps, t,
              position_error, momentum_error, energy_error);
  EXPECT_LT(position_error, 1e-9 * expected.norm() + 1e-9);
  EXPECT_LT((c.v_mps - (spec.velocity_mps + t * s.gravity_mps2)).norm(), 1e-9);
  EXPECT_LT(momentum_error, 1e-9);
  EXPECT_LT(energy_error, 1e-4);
  // The members ride on the body: their distances to the centre are kept.
  const ParticleStore& p = world.particles();
  for (std::size_t k = 0; k < c.member_index.size(); ++k)
    EXPECT_NEAR((p.x_m[c.member_index[k]] - c.x_m).norm(), c.body_offset_m[k].norm(), 1e-12);
  EXPECT_EQ(p.v_mps[c.member_index[1]],
            c.v_mps + c.omega_radps.cross(p.x_m[c.member_index[1]] - c.x_m));
}

TEST(ClumpWorld, ASlabRestingOnAPlaneCarriesItsWeightAndStops)
{
  WorldSettings s = settings(1e-4);
  s.particle_material.restitution = 0.2;
  World world(s);
  world.addWall(floorWall());
  world.addClump(slab(1, Vec3(0.0, 0.0, 0.32), 1));
  for (int k = 0; k < 20000; ++k)  // 2 s
    world.step();
  const Clump& c = world.clumps().clumps[0];
  const double weight = c.mass_kg * 9.81;
  std::printf("slab on a plane: |V| %.3g m/s, |omega| %.3g rad/s, wall load %.9g N against the weight %.9g N\n",
              c.v_mps.norm(), c.omega_radps.norm(), -world.wallForceN(0).z(), weight);
  EXPECT_LT(c.v_mps.norm(), 1e-9);
  EXPECT_LT(c.omega_radps.norm(), 1e-9);
  EXPECT_NEAR(-world.wallForceN(0).z(), weight, 1e-9 * weight);
  EXPECT_NEAR(world.wallForceN(0).x(), 0.0, 1e-9 * weight);
  // No contact between members of one clump.
  EXPECT_EQ(world.contacts().pairs.size(), 0u);
}

namespace
{
/// Travel of a slab along an incline of angle theta (the plane's normal tilted about y) in
/// `seconds`, from rest, with friction mu; and its largest |omega|.
struct InclineRun
{
  double travel_m = 0.0, max_omega_radps = 0.0, acceleration_mps2 = 0.0;
};

InclineRun slideOnIncline(double theta, double mu, double seconds)
{
  WorldSettings s = settings(1e-4);
  s.particle_material.restitution = 0.2;
  s.particle_material.friction = mu;
  World world(s);
  const Vec3 normal(std::sin(theta), 0.0, std::cos(theta));
  WallSpec w = floorWall(normal);
  w.material = s.particle_material;
  world.addWall(w);
  ClumpSpec spec = slab(1, 0.299 * normal, 1);
  spec.orientation = Quat(Eigen::AngleAxisd(theta, Vec3::UnitY()));
  world.addClump(spec);
  const Vec3 down_slope = Vec3(std::cos(theta), 0.0, -std::sin(theta));
  // Settle on the plane for 0.2 s, then measure.
  for (int k = 0; k < 2000; ++k)
    world.step();
  const Vec3 x0 = world.clumps().clumps[0].x_m;
  const double v0 = world.clumps().clumps[0].v_mps.dot(down_slope);
  InclineRun run;
  const int steps = static_cast<int>(seconds / s.time_step_s);
  for (int k = 0; k < steps; ++k)
  {
    world.step();
    run.max_omega_radps = std::max(run.max_omega_radps, world.clumps().clumps[0].omega_radps.norm());
  }
  const Clump& c = world.clumps().clumps[0];
  run.travel_m = (c.x_m - x0).dot(down_slope);
  run.acceleration_mps2 = (c.v_mps.dot(down_slope) - v0) / (steps * s.time_step_s);
  return run;
}
}  // namespace

TEST(ClumpWorld, ASlabSlidesDownAnInclineSteeperThanItsFrictionAndStaysBelow)
{
  const double mu = 0.3;
  const double steep = std::atan(mu) + 0.15, shallow = std::atan(mu) - 0.1;
  const InclineRun slides = slideOnIncline(steep, mu, 0.5);
  const InclineRun stays = slideOnIncline(shallow, mu, 0.5);
  const double expected = 9.81 * (std::sin(steep) - mu * std::cos(steep));
  std::printf("incline tan %.3f > mu %.2f: travel %.4g m, acceleration %.5g m/s^2 (g (sin - mu cos) = %.5g), max "
              "|omega| %.3g rad/s\n",
              std::tan(steep), mu, slides.travel_m, slides.acceleration_mps2, expected, slides.max_omega_radps);
  std::printf("incline tan %.3f < mu %.2f: travel %.3g m, max |omega| %.3g rad/s\n", std::tan(shallow), mu,
              stays.travel_m, stays.max_omega_radps);
  EXPECT_NEAR(slides.acceleration_mps2, expected, 0.02 * expected);
  EXPECT_GT(slides.travel_m, 0.1);
  EXPECT_LT(slides.max_omega_radps, 1e-2) << "a flat slab slides, it does not roll";
  EXPECT_LT(std::abs(stays.travel_m), 1e-4);
}

TEST(ClumpWorld, TwoClumpsCollidingHeadOnKeepTheirMomentumAndAConservativeLedger)
{
  const double dt = 1e-4;
  WorldSettings s = settings(dt);
  s.gravity_mps2 = Vec3::Zero();
  // No friction either: the total-form Mindlin spring's ledger is not exactly conservative, for
  // spheres as for clumps (two spheres in the same oblique collision with mu = 0.5: 0.9 % of the
  // kinetic energy); without it the drift is velocity Verlet's, O(dt^2).
  s.particle_material.friction = 0.0;
  s.particle_material.restitution = 1.0;  // no damping: the ledger is conservative
  s.particle_material.rolling_friction = 0.0;
  World world(s);
  ClumpSpec a = lShape(1, Vec3(-0.8, 0.0, 0.0), 1);
  a.velocity_mps = Vec3(1.0, 0.0, 0.0);
  ClumpSpec b = slab(2, Vec3(0.8, 0.05, 0.1), 10);
  b.velocity_mps = Vec3(-1.5, 0.0, 0.0);
  b.angular_velocity_radps = Vec3(0.0, 0.0, 0.5);
  world.addClump(a);
  world.addClump(b);
  world.evaluateForces();
  const auto momentum = [&] {
    Vec3 m = Vec3::Zero();
    for (const Clump& c : world.clumps().clumps)
      m += c.mass_kg * c.v_mps;
    return m;
  };
  const Vec3 p0 = momentum();
  const double balance0 = world.energy().balanceJ(), kinetic0 = world.energy().kinetic_j;
  double balance_drift = 0.0, min_distance = 1e300;
  for (int k = 0; k < static_cast<int>(1.0 / dt); ++k)
  {
    world.step();
    balance_drift = std::max(balance_drift, std::abs(world.energy().balanceJ() - balance0));
    min_distance = std::min(min_distance, (world.clumps().clumps[0].x_m - world.clumps().clumps[1].x_m).norm());
  }
  const Vec3 p1 = momentum();
  std::printf("head-on clumps: |dp| %.3g kg m/s of |p| scale %.3g; balance drift %.3g J of kinetic %.4g J; "
              "velocities after %.4g, %.4g m/s\n",
              (p1 - p0).norm(), world.clumps().clumps[0].mass_kg * 1.0, balance_drift, kinetic0,
              world.clumps().clumps[0].v_mps.x(), world.clumps().clumps[1].v_mps.x());
  EXPECT_LT(min_distance, 1.3) << "they must meet";
  EXPECT_LT(world.clumps().clumps[0].v_mps.x(), 0.0) << "the first must bounce back";
  EXPECT_LT((p1 - p0).norm(), 1e-10 * world.clumps().clumps[0].mass_kg);
  EXPECT_LT(balance_drift, 1e-3 * kinetic0);
}

TEST(ClumpWorld, AFloatingSlabRidesFlatAtTheArchimedesDraftOfItsUnion)
{
  WorldSettings s = settings(2e-4);
  s.particle_material.density_kgpm3 = 920.0;
  s.water = Water{ 0.0, 1028.0, 0.0 };
  World world(s);
  const ClumpSpec spec = slab(1, Vec3::Zero(), 1);
  // The Archimedes draft of the union, by bisection on a fine grid: V_s(z) = (920/1028) V.
  std::vector<ClumpMember> members;
  for (const ClumpMemberSpec& m : spec.members)
    members.push_back(ClumpMember{ m.offset_m, m.radius_m });
  const UnionMassProperties mass = unionMassProperties(members, 920.0);
  const double target = 920.0 / 1028.0 * mass.volume_m3;
  double lo = -0.3, hi = 0.3;  // the slab's centre height
  for (int k = 0; k < 60; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    std::vector<ClumpMember> at = members;
    for (ClumpMember& m : at)
      m.offset_m += Vec3(0.0, 0.0, mid) - mass.centre_of_mass_m;
    (submergedUnion(at, 0.0, 400).volume_m3 > target ? lo : hi) = mid;
  }
  const double z_eq = 0.5 * (lo + hi), draft_eq = 0.3 - z_eq;
  ClumpSpec start = spec;
  start.position_m = Vec3(0.0, 0.0, z_eq + 0.01);  // released 1 cm above its draft
  world.addClump(start);
  world.evaluateForces();
  const double balance0 = world.energy().balanceJ();
  double z_min = 1e300, z_max = -1e300, tilt = 0.0, balance_drift = 0.0;
  for (int k = 0; k < 20000; ++k)  // 4 s, a few heave periods
  {
    world.step();
    const Clump& c = world.clumps().clumps[0];
    z_min = std::min(z_min, c.x_m.z());
    z_max = std::max(z_max, c.x_m.z());
    tilt = std::max(tilt, c.omega_radps.norm());
    if (k % 64 == 0)
      balance_drift = std::max(balance_drift, std::abs(world.energy().balanceJ() - balance0));
  }
  const double draft_mid = 0.3 - 0.5 * (z_min + z_max);
  std::printf("floating slab: draft of the heave's middle %.5g m, Archimedes %.5g m (%.3g %%), heave %.4g..%.4g m, "
              "max |omega| %.3g rad/s, balance drift %.3g J\n",
              draft_mid, draft_eq, 100.0 * (draft_mid - draft_eq) / draft_eq, z_min, z_max, tilt, balance_drift);
  (void)draftOf;
  EXPECT_NEAR(draft_mid, draft_eq, 0.01 * draft_eq);
  EXPECT_LT(tilt, 1e-9) << "a symmetric slab stays flat";
  EXPECT_GT(z_max - z_min, 0.015) << "it heaves";
  EXPECT_LT(balance_drift, 0.05 * mass.mass_kg * 9.81 * 0.01) << "the heave's energy, within 5 %";
}

namespace
{
/// Clumps and free spheres falling into a box, for the thread count and checkpoint tests.
std::unique_ptr<World> mixedWorld(int threads)
{
  WorldSettings s = settings(1e-4);
  s.threads = threads;
  s.particle_material.restitution = 0.3;
  s.water = Water{ 0.25, 1028.0, 0.0 };  // the lowest clumps partly under water
  auto world = std::make_unique<World>(s);
  world->addWall(floorWall());
  WallSpec cylinder;
  cylinder.name = "tank";
  cylinder.type = WallType::Cylinder;
  cylinder.radius_m = 3.0;
  world->addWall(cylinder);
  int id = 1000;
  for (int k = 0; k < 6; ++k)
  {
    const Vec3 at(-1.5 + 1.5 * (k % 3), -0.2 + 0.4 * (k / 3), 0.32 + 0.8 * (k / 3) + 0.02 * k);
    ClumpSpec c = (k % 2 == 0) ? slab(k, at, id) : lShape(k, at, id);
    c.angular_velocity_radps = Vec3(0.3 * k, -0.2, 0.1);
    id += 10;
    world->addClump(c);
  }
  for (int k = 0; k < 20; ++k)
  {
    ParticleSpec p;
    p.id = k;
    p.radius_m = 0.2;
    p.position_m = Vec3(-1.0 + 0.5 * (k % 5), -1.0 + 0.5 * (k / 5), 2.0);
    world->addParticle(p);
  }
  return world;
}

using test::savedState;
}  // namespace

TEST(ClumpWorld, ResultsAreBitwiseTheSameOnOneTwoAndFourThreads)
{
  std::vector<std::unique_ptr<World>> worlds;
  for (int threads : { 1, 2, 4 })
    worlds.push_back(mixedWorld(threads));
  std::size_t touching = 0;  // the most contacts touching at once
  for (int k = 0; k < 4000; ++k)
  {
    for (auto& w : worlds)
      w->step();
    touching = std::max(touching, worlds[0]->touchingContactCount());
  }
  std::printf("mixed clumps and spheres after 4000 steps: at most %zu contacts touching, %llu neighbour builds\n", touching,
              static_cast<unsigned long long>(worlds[0]->neighborSearch().buildCount()));
  EXPECT_GT(touching, 4u);
  for (std::size_t t = 1; t < worlds.size(); ++t)
  {
    EXPECT_EQ(worlds[t]->particles().x_m, worlds[0]->particles().x_m);
    EXPECT_EQ(worlds[t]->particles().v_mps, worlds[0]->particles().v_mps);
    EXPECT_EQ(savedState(*worlds[t]), savedState(*worlds[0]));
    EXPECT_EQ(worlds[t]->energy().balanceJ(), worlds[0]->energy().balanceJ());
  }
}

TEST(ClumpWorld, AWorldWithClumpsLoadedMidRunStepsOnBitwise)
{
  std::unique_ptr<World> a = mixedWorld(2);
  for (int k = 0; k < 2000; ++k)
    a->step();
  const std::string state = savedState(*a);
  std::unique_ptr<World> b = mixedWorld(2);
  b->step();
  test::loadSavedState(*b, state);
  EXPECT_EQ(savedState(*b), state);
  std::size_t touching = 0;
  for (int k = 0; k < 2000; ++k)
  {
    a->step();
    b->step();
    touching = std::max(touching, a->touchingContactCount());
  }
  EXPECT_GT(touching, 4u);
  EXPECT_EQ(a->particles().x_m, b->particles().x_m);
  EXPECT_EQ(savedState(*a), savedState(*b));
  // A world with other clumps refuses the state.
  WorldSettings s = settings(1e-4);
  s.threads = 2;
  World other(s);
  ParticleSpec p;
  other.addParticle(p);
  StateReader in2(state.data(), state.size());
  EXPECT_THROW(other.loadState(in2), StateError);
}

TEST(ClumpWorld, MembersKeepTheirClumpThroughTheWorldsReorder)
{
  // Added in an order the World's slab order changes: the members' indices follow their particles.
  World world(settings());
  ClumpSpec c = slab(3, Vec3(5.0, 0.0, 2.0), 50);
  std::swap(c.members[0], c.members[5]);
  ParticleSpec p;
  p.id = 1;
  p.position_m = Vec3(-5.0, 0.0, 0.0);
  world.addClump(c);
  world.addParticle(p);
  world.evaluateForces();
  const ParticleStore& ps = world.particles();
  const Clump& clump = world.clumps().clumps[0];
  for (std::size_t k = 0; k < clump.member_index.size(); ++k)
  {
    EXPECT_EQ(ps.id[clump.member_index[k]], c.members[k].id);
    EXPECT_EQ(ps.clump_index[clump.member_index[k]], 0);
  }
  EXPECT_EQ(ps.clump_index[world.addedOrder()[6]], -1);
  EXPECT_EQ(ps.id[world.addedOrder()[6]], 1);
}

TEST(ClumpWorld, AddClumpRefusesAnEmptyClump)
{
  World world(settings());
  EXPECT_THROW(world.addClump(ClumpSpec()), std::invalid_argument);
}

// ---- Water drag on clumps ----

namespace
{
/// The radius of the sphere of a clump's union volume, m.
double equivalentRadiusM(const Clump& c) { return std::cbrt(3.0 * c.volume_m3 / (4.0 * kPi)); }
}  // namespace

TEST(ClumpWorld, ASubmergedSlabRisesAtTheTerminalSpeedOfItsDragAndTheLedgerBalances)
{
  // Wholly under water (the surface 100 m up), the slab's net buoyancy (rho_w - rho) g V meets the
  // drag 1/2 rho_w C_d pi R_eq^2 v^2 of the sphere of its union's volume at
  // v_t = sqrt(2 (rho_w - rho) g V / (rho_w C_d pi R_eq^2)).
  WorldSettings s = settings(2e-4);
  s.particle_material.density_kgpm3 = 920.0;
  s.water = Water{ 100.0, 1028.0, 1.0 };
  World world(s);
  world.addClump(slab(1, Vec3::Zero(), 1));
  world.evaluateForces();
  const Clump& c = world.clumps().clumps[0];
  const double r_eq = equivalentRadiusM(c), g = 9.81;
  const double v_t = std::sqrt(2.0 * (1028.0 - 920.0) * g * c.volume_m3 / (1028.0 * 1.0 * kPi * r_eq * r_eq));
  const double balance0 = world.energy().balanceJ();
  for (int k = 0; k < 100000; ++k)  // 20 s, some twenty times v_t / (net acceleration)
    world.step();
  const EnergyReport e = world.energy();
  std::printf("rising slab: %.9g m/s against v_t %.9g m/s; drag dissipated %.6g J, balance drift %.3g J\n",
              c.v_mps.z(), v_t, e.drag_dissipated_j, e.balanceJ() - balance0);
  EXPECT_NEAR(c.v_mps.z(), v_t, 1e-6 * v_t);
  EXPECT_LT(std::hypot(c.v_mps.x(), c.v_mps.y()), 1e-12) << "it rises straight";
  EXPECT_LT(c.omega_radps.norm(), 1e-12) << "without a turn";
  EXPECT_GT(e.drag_dissipated_j, 0.9 * (1028.0 - 920.0) * g * c.volume_m3 * (c.x_m.z() - 0.0));
  // The drag is taken at the half step's velocity (as for spheres): first order in dt, 0.047 J at
  // this step and 0.024 J at half of it.
  EXPECT_LT(std::abs(e.balanceJ() - balance0), 1e-5 * e.drag_dissipated_j);
}

namespace
{
/// A slab at the water's density spinning at 2 rad/s about z for 5 s at step dt: its final
/// omega_z and the closed form at its final time.
std::pair<double, double> spinDown(double dt)
{
  WorldSettings s = settings(dt);
  s.particle_material.density_kgpm3 = 1028.0;
  s.water = Water{ 100.0, 1028.0, 1.0 };
  World world(s);
  ClumpSpec spec = slab(1, Vec3::Zero(), 1);
  spec.angular_velocity_radps = Vec3(0.0, 0.0, 2.0);  // a flat slab's largest moment is about z
  world.addClump(spec);
  world.evaluateForces();
  const Clump& c = world.clumps().clumps[0];
  const double i3 = c.principal_moments_kgm2[2], k = 0.5 * 1028.0 * 1.0 * std::pow(equivalentRadiusM(c), 5);
  for (int n = 0; n < static_cast<int>(std::lround(5.0 / dt)); ++n)
    world.step();
  EXPECT_LT(c.v_mps.norm(), 1e-12) << "neutrally buoyant, it stays";
  EXPECT_LT(std::hypot(c.omega_radps.x(), c.omega_radps.y()), 1e-12) << "it keeps its axis";
  return { c.omega_radps.z(), 2.0 / (1.0 + k * 2.0 * world.timeS() / i3) };
}
}  // namespace

TEST(ClumpWorld, ASpinningNeutrallyBuoyantSlabSlowsByTheRotationalDrag)
{
  // At the water's density and wholly under water, the centre of buoyancy is the centre of mass:
  // only the spin's drag acts. Spinning about its principal axis of the largest moment I_3 it
  // keeps that axis, and I_3 d(omega)/dt = -1/2 rho_w C_d R_eq^5 omega^2 gives
  // omega(t) = omega_0 / (1 + k omega_0 t / I_3), k = 1/2 rho_w C_d R_eq^5. The drag is taken at
  // the half step's spin, so the error is first order in dt: it halves with the step.
  const auto [coarse, expected_coarse] = spinDown(2e-4);
  const auto [fine, expected_fine] = spinDown(1e-4);
  const double error_coarse = std::abs(coarse - expected_coarse) / expected_coarse;
  const double error_fine = std::abs(fine - expected_fine) / expected_fine;
  std::printf("spinning slab: omega %.9g rad/s against %.9g rad/s (relative %.3g at dt 2e-4, %.3g at 1e-4)\n",
              coarse, expected_coarse, error_coarse, error_fine);
  EXPECT_LT(expected_coarse, 0.9 * 2.0) << "the drag must matter over the run";
  EXPECT_LT(error_coarse, 5e-5);
  EXPECT_NEAR(error_coarse / error_fine, 2.0, 0.2) << "first order in the step";
}

TEST(ClumpWorld, AOneSphereClumpFeelsTheDragOfTheSphere)
{
  // The law is written once: a clump of one sphere and the sphere, both rising from rest, feel
  // the same drag at the same speed; their speeds differ only by the union's integrated volume
  // (the column integration's 1e-5).
  WorldSettings s = settings(2e-4);
  s.particle_material.density_kgpm3 = 920.0;
  s.water = Water{ 100.0, 1028.0, 1.0 };
  World world(s);
  ClumpSpec one;
  one.id = 1;
  one.position_m = Vec3(-2.0, 0.0, 0.0);
  one.members = { ClumpMemberSpec{ 1, Vec3::Zero(), 0.4 } };
  world.addClump(one);
  ParticleSpec sphere;
  sphere.id = 2;
  sphere.radius_m = 0.4;
  sphere.position_m = Vec3(2.0, 0.0, 0.0);
  const std::size_t i = world.addParticle(sphere);
  for (int n = 0; n < 20000; ++n)
    world.step();
  const std::size_t j = world.addedOrder()[i];
  const double v_clump = world.clumps().clumps[0].v_mps.z(), v_sphere = world.particles().v_mps[j].z();
  std::printf("one-sphere clump %.9g m/s, sphere %.9g m/s\n", v_clump, v_sphere);
  EXPECT_GT(v_sphere, 0.5);
  EXPECT_NEAR(v_clump, v_sphere, 1e-4 * v_sphere);
}

// ---- Freeze bonds with clumps (issue 27, item 2) ----

namespace
{
/// A 1 x 2 slab (members r = 0.3 at y = -+0.2): two of them 0.6 apart in x touch member to member.
ClumpSpec pairSlab(int id, const Vec3& position_m, int first_id) { return slab(id, position_m, first_id, 1, 2); }

double memberBondStiffnessNpm(const BondParams& params, double r_m)
{
  return bondStabilityStiffnessNpm(params, bondSection(params.disk_scale * r_m).area_m2);
}
}  // namespace

TEST(ClumpWorld, TheBondsStabilityBoundCountsAClumpAsOneBody)
{
  BondParams params;
  World world(settings());
  world.addClump(pairSlab(1, Vec3(-0.3, 0.0, 0.0), 1));
  world.addClump(pairSlab(2, Vec3(0.3, 0.0, 0.0), 3));
  ASSERT_EQ(world.formBonds(params, 0.0), 2u);  // member 1-3 and 2-4; none inside a clump
  const double m = world.clumps().clumps[0].mass_kg, k = memberBondStiffnessNpm(params, 0.3);
  // One body of mass m on both bonds: omega^2 = (2/m) 2 k. A per-member sum would give (2/m) k,
  // a bound sqrt(2) too long.
  const double expected = 2.0 / std::sqrt(2.0 / m * 2.0 * k);
  std::printf("two clumps of %.4g kg on two bonds of %.4g N/m: bound %.6g s (per member it would be %.6g s)\n", m, k,
              world.bondStableTimeStepS(), expected * std::sqrt(2.0));
  EXPECT_NEAR(world.bondStableTimeStepS(), expected, 1e-12 * expected);

  // The same path for free spheres: two bonded spheres, each on its one bond.
  World spheres(settings());
  for (int s : { 0, 1 })
  {
    ParticleSpec p;
    p.id = s;
    p.radius_m = 0.3;
    p.position_m = Vec3(s == 0 ? -0.3 : 0.3, 0.0, 0.0);
    spheres.addParticle(p);
  }
  ASSERT_EQ(spheres.formBonds(params, 0.0), 1u);
  const double ms = spheres.particles().mass_kg[0];
  EXPECT_NEAR(spheres.bondStableTimeStepS(), 2.0 / std::sqrt(2.0 / ms * k), 1e-12 / std::sqrt(k / ms));

  // Members to a bonded wall count on the clump too: a slab on a bonded floor has two more.
  World on_floor(settings());
  WallSpec floor = floorWall();
  floor.bonded = true;
  on_floor.addWall(floor);
  on_floor.addClump(pairSlab(1, Vec3(-0.3, 0.0, 0.3), 1));
  on_floor.addClump(pairSlab(2, Vec3(0.3, 0.0, 0.3), 3));
  ASSERT_EQ(on_floor.formBonds(params, 0.0), 6u);
  const double k_wall = memberBondStiffnessNpm(params, 0.3);  // BDS R_i to a wall: the same section
  const double expected_floor = 2.0 / std::sqrt(2.0 / m * (2.0 * k + 2.0 * k_wall));
  EXPECT_NEAR(on_floor.bondStableTimeStepS(), expected_floor, 1e-12 * expected_floor);
}

namespace
{
/// Bonded clumps: a row of three 1 x 2 slabs on a bonded floor, bonded member to member, a free
/// sphere bonded to the last, partly under water; the first slab is thrown up and a heavy sphere
/// falls on the middle one, so bonds load, soften and break.
std::unique_ptr<World> bondedRaft(int threads)
{
  WorldSettings s = settings(1e-4);
  s.threads = threads;
  s.particle_material.restitution = 0.3;
  s.water = Water{ 0.25, 1028.0, 0.0 };
  auto world = std::make_unique<World>(s);
  WallSpec floor = floorWall();
  floor.bonded = true;
  world->addWall(floor);
  for (int k = 0; k < 3; ++k)
  {
    ClumpSpec c = pairSlab(k, Vec3(-0.6 + 0.6 * k, 0.0, 0.3), 10 * k + 10);
    if (k == 0)
      c.velocity_mps = Vec3(-0.3, 0.0, 0.8);
    world->addClump(c);
  }
  ParticleSpec tail;
  tail.id = 1;
  tail.radius_m = 0.3;
  tail.position_m = Vec3(1.2, -0.2, 0.3);
  world->addParticle(tail);
  ParticleSpec hammer;
  hammer.id = 2;
  hammer.radius_m = 0.25;
  hammer.position_m = Vec3(0.0, 0.0, 1.2);
  hammer.velocity_mps = Vec3(0.0, 0.0, -3.0);
  world->addParticle(hammer);
  world->formBonds(BondParams(), 0.0);
  return world;
}
}  // namespace

TEST(ClumpWorld, BondedClumpsAreBitwiseTheSameOnOneAndTwoThreads)
{
  std::vector<std::unique_ptr<World>> worlds;
  for (int threads : { 1, 2 })
    worlds.push_back(bondedRaft(threads));
  const std::size_t formed = worlds[0]->pairBonds().size() + worlds[0]->wallBonds().size();
  EXPECT_EQ(formed, 4u + 1u + 7u);  // members 2 + 2, tail to a member, six members and the tail to the floor
  for (int k = 0; k < 4000; ++k)
    for (auto& w : worlds)
      w->step();
  const BondCounts counts = worlds[0]->bondCounts();
  std::printf("bonded raft after 4000 steps: %zu bonds, %zu intact, %zu softening, %zu broken\n", formed, counts.intact,
              counts.softening, counts.broken);
  EXPECT_GT(counts.broken, 0u);
  EXPECT_GT(counts.intact, 0u);
  EXPECT_EQ(worlds[1]->particles().x_m, worlds[0]->particles().x_m);
  EXPECT_EQ(worlds[1]->particles().v_mps, worlds[0]->particles().v_mps);
  EXPECT_EQ(savedState(*worlds[1]), savedState(*worlds[0]));
  EXPECT_EQ(worlds[1]->energy().balanceJ(), worlds[0]->energy().balanceJ());
  EXPECT_EQ(worlds[1]->bondCounts().broken, counts.broken);
}

TEST(ClumpWorld, TwoBondedClumpsVibratingElasticallyKeepAConservativeLedger)
{
  // No gravity, no damping, no friction: the clumps' kinetic energy goes into the bonds' and the
  // contacts' elastic energy and back; the bonds stay below the peak (no damage).
  const double dt = 2e-5;
  WorldSettings s = settings(dt);
  s.gravity_mps2 = Vec3::Zero();
  s.particle_material.friction = 0.0;
  s.particle_material.restitution = 1.0;
  s.particle_material.rolling_friction = 0.0;
  World world(s);
  ClumpSpec a = pairSlab(1, Vec3(-0.3, 0.0, 0.0), 1), b = pairSlab(2, Vec3(0.3, 0.0, 0.0), 3);
  a.velocity_mps = Vec3(-0.05, 0.0, 0.0);
  b.velocity_mps = Vec3(0.05, 0.01, 0.0);
  b.angular_velocity_radps = Vec3(0.0, 0.0, 0.02);
  world.addClump(a);
  world.addClump(b);
  ASSERT_EQ(world.formBonds(BondParams(), 0.0), 2u);
  ASSERT_LT(dt, 0.1 * world.bondStableTimeStepS());
  world.evaluateForces();
  const double balance0 = world.energy().balanceJ(), kinetic0 = world.energy().kinetic_j;
  double drift = 0.0, bond_max = 0.0, opening_max = 0.0;
  for (int k = 0; k < 20000; ++k)
  {
    world.step();
    drift = std::max(drift, std::abs(world.energy().balanceJ() - balance0));
    bond_max = std::max(bond_max, world.energy().bond_elastic_j);
    opening_max =
        std::max(opening_max, (world.clumps().clumps[1].x_m - world.clumps().clumps[0].x_m).x() - 0.6);
  }
  std::printf("bonded clumps vibrating: kinetic %.4g J, bonds' elastic energy up to %.4g J, opening up to %.4g mm, "
              "balance drift %.3g J\n",
              kinetic0, bond_max, opening_max * 1e3, drift);
  EXPECT_EQ(world.bondCounts().intact, 2u);
  EXPECT_GT(bond_max, 0.3 * kinetic0) << "the bonds take up the motion";
  EXPECT_LT(opening_max, 1e-3) << "below the peak";
  EXPECT_LT(drift, 1e-3 * kinetic0);
}

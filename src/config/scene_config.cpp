#include "ice_ridge_dem/config/scene_config.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/config/material_config.h"
#include "ice_ridge_dem/config/solver_config.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem
{
namespace
{
const Range kCoordinateRange = Range::closed(-limits::kMaxCoordinateM, limits::kMaxCoordinateM);

/// A velocity no faster than solver.max_speed_mps: a particle that fast stops the run as unstable
/// at its first step, and a wall that fast leaves the scene within a few steps.
void checkSpeed(const YamlMap& owner, const std::string& key, const Vec3& velocity_mps, double max_speed_mps,
                const char* quantity = "speed")
{
  const double speed_mps = velocity_mps.stableNorm();  // no overflow to inf for components near 1e308
  if (speed_mps > max_speed_mps)
  {
    std::ostringstream what;
    what << quantity << " " << speed_mps << " m/s is above solver.max_speed_mps = " << max_speed_mps
         << " m/s (a faster particle stops the run as unstable)";
    owner.fail(key, what.str());
  }
}

VelocitySchedule readSchedule(const YamlMap& owner, const std::string& key, const Vec3& initial_mps,
                              double max_speed_mps)
{
  VelocitySchedule schedule;
  schedule.initial_mps = initial_mps;
  double previous_until = 0.0;
  const std::vector<YAML::Node> items = owner.sequence(key);
  for (std::size_t k = 0; k < items.size(); ++k)
  {
    const YamlMap item(items[k], owner.file(), owner.keyPath(key) + "." + std::to_string(k));
    VelocitySchedule::Segment segment;
    segment.until_s = item.number("until_s", Range{ previous_until, 1e308, true, false, false });
    segment.velocity_mps = item.vector3("velocity_mps", Range::any());
    checkSpeed(item, "velocity_mps", segment.velocity_mps, max_speed_mps);
    item.finish();
    previous_until = segment.until_s;
    schedule.segments.push_back(segment);
  }
  return schedule;
}

WallSpec readWall(const YamlMap& w, const Material& scene_material, double max_speed_mps)
{
  WallSpec wall;
  const std::string type = w.choice("type", { "plane", "cylinder", "ring" }, "");
  if (type.empty())
    w.fail("type", "missing required key (plane | cylinder | ring)" + w.misspellingHint("type"));
  wall.name = w.text("name", type);
  if (type == "plane")
  {
    wall.type = WallType::Plane;
    wall.point_m = w.vector3("point_m", kCoordinateRange);
    wall.axis = w.direction("normal", Vec3::UnitZ());
  }
  else if (type == "cylinder")
  {
    wall.type = WallType::Cylinder;
    wall.point_m = w.vector3("axis_point_m", kCoordinateRange);
    wall.axis = w.direction("axis", Vec3::UnitZ());
    wall.radius_m = w.number("radius_m", Range{ 0.0, limits::kMaxCoordinateM, true, false, false });
    wall.inside = w.boolean("inside", true);
  }
  else
  {
    wall.type = WallType::Ring;
    wall.point_m = w.vector3("axis_point_m", kCoordinateRange);
    wall.axis = w.direction("axis", Vec3::UnitZ());
    wall.inner_radius_m = w.number("inner_radius_m", Range::closed(0.0, limits::kMaxCoordinateM), 0.0);
    wall.radius_m =
        w.number("outer_radius_m", Range{ wall.inner_radius_m, limits::kMaxCoordinateM, true, false, false });
    wall.bottom_m = w.number("bottom_m", kCoordinateRange);
    wall.top_m = w.number("top_m", Range{ wall.bottom_m, limits::kMaxCoordinateM, true, false, false });
  }
  wall.bonded = w.boolean("bonded", false);
  wall.material = w.has("material") ? readMaterial(w.map("material"), scene_material, true) : scene_material;
  const Vec3 velocity = w.vector3("velocity_mps", Range::any(), Vec3::Zero());
  checkSpeed(w, "velocity_mps", velocity, max_speed_mps);
  wall.motion = readSchedule(w, "velocity_schedule", velocity, max_speed_mps);
  w.finish();
  return wall;
}

ParticleSpec readParticle(const YamlMap& p, double max_speed_mps)
{
  ParticleSpec spec;
  spec.id = static_cast<int>(p.integer("id", 0, 2147483647L));
  spec.radius_m = p.number("radius_m", Range::closed(limits::kMinRadiusM, 100.0));
  spec.position_m = p.vector3("position_m", kCoordinateRange);
  spec.velocity_mps = p.vector3("velocity_mps", Range::any(), Vec3::Zero());
  checkSpeed(p, "velocity_mps", spec.velocity_mps, max_speed_mps);
  spec.angular_velocity_radps = p.vector3("angular_velocity_radps", Range::any(), Vec3::Zero());
  checkSpeed(p, "angular_velocity_radps", spec.angular_velocity_radps * spec.radius_m, max_speed_mps,
             "surface speed |angular_velocity_radps| radius_m");
  spec.external_force_n = p.vector3(
      "external_force_n", Range::closed(-limits::kMaxExternalForceN, limits::kMaxExternalForceN), Vec3::Zero());
  spec.kinematic = p.boolean("kinematic", false);
  spec.schedule = readSchedule(p, "velocity_schedule", spec.velocity_mps, max_speed_mps);
  p.finish();  // a misspelt "kinematic" is named as such, before the schedule's check below
  if (p.has("velocity_schedule") && !spec.kinematic)
    p.fail("velocity_schedule",
           "only a kinematic particle (" + p.keyPath("kinematic") + ": true) follows a velocity schedule");
  return spec;
}

ClumpSpec readClump(const YamlMap& c, double max_speed_mps)
{
  ClumpSpec clump;
  clump.id = static_cast<int>(c.integer("id", 0, 2147483647L));
  clump.position_m = c.vector3("position_m", kCoordinateRange);
  if (c.has("orientation_wxyz"))
  {
    const std::vector<YAML::Node> q = c.sequence("orientation_wxyz");
    double w[4] = { 0.0, 0.0, 0.0, 0.0 };
    bool numbers = q.size() == 4;
    for (std::size_t k = 0; numbers && k < 4; ++k)
    {
      numbers = q[k].IsScalar() && YAML::convert<double>::decode(q[k], w[k]) && std::isfinite(w[k]);
    }
    if (!numbers)
      c.fail("orientation_wxyz", "expected a unit quaternion as a list of four finite numbers [w, x, y, z]");
    const double norm = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
    if (!(std::abs(norm - 1.0) <= 1e-3))
    {
      std::ostringstream what;
      what << "the quaternion's norm is " << norm << ", not 1 (to within 1e-3)";
      c.fail("orientation_wxyz", what.str());
    }
    clump.orientation = Quat(w[0], w[1], w[2], w[3]).normalized();
  }
  else
  {
    c.accept("orientation_wxyz");
  }
  clump.velocity_mps = c.vector3("velocity_mps", Range::any(), Vec3::Zero());
  checkSpeed(c, "velocity_mps", clump.velocity_mps, max_speed_mps);
  clump.angular_velocity_radps = c.vector3("angular_velocity_radps", Range::any(), Vec3::Zero());
  const std::vector<YAML::Node> members = c.sequence("members");
  if (members.empty())
    c.fail("members", "a clump needs at least one member" + c.misspellingHint("members"));
  if (members.size() > kMaxClumpMembers)
    c.fail("members", std::to_string(members.size()) + " members, more than the " + std::to_string(kMaxClumpMembers) +
                          " a clump may have");
  double reach_m = 0.0;
  for (std::size_t k = 0; k < members.size(); ++k)
  {
    const YamlMap m(members[k], c.file(), c.keyPath("members") + "." + std::to_string(k));
    ClumpMemberSpec member;
    member.id = static_cast<int>(m.integer("id", 0, 2147483647L));
    member.offset_m = m.vector3("offset_m", Range::closed(-kMaxClumpOffsetM, kMaxClumpOffsetM));
    member.radius_m = m.number("radius_m", Range::closed(limits::kMinRadiusM, 100.0));
    m.finish();
    reach_m = std::max(reach_m, member.offset_m.norm() + member.radius_m);
    clump.members.push_back(member);
  }
  // A bound of the members' surface speed about the centre of mass (within the offsets' reach
  // of it, since the centre of mass lies inside the union).
  checkSpeed(c, "angular_velocity_radps", clump.angular_velocity_radps * (2.0 * reach_m), max_speed_mps,
             "surface speed bound |angular_velocity_radps| (2 x the members' reach)");
  c.finish();
  // One connected body: every member overlaps or touches another, joined to all the rest.
  const std::size_t n = clump.members.size();
  std::vector<std::size_t> root(n);
  for (std::size_t k = 0; k < n; ++k)
    root[k] = k;
  const auto find = [&](std::size_t k) {
    while (root[k] != k)
      k = root[k] = root[root[k]];
    return k;
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
    {
      const ClumpMemberSpec &ma = clump.members[a], &mb = clump.members[b];
      const double reach = ma.radius_m + mb.radius_m;
      if ((ma.offset_m - mb.offset_m).norm() <= reach * (1.0 + 1e-9))
        root[find(a)] = find(b);
    }
  for (std::size_t k = 1; k < n; ++k)
    if (find(k) != find(0))
      c.fail("members", "member " + std::to_string(k) + " (id " + std::to_string(clump.members[k].id) +
                            ") neither overlaps nor touches the body of member 0: a clump's members must join into "
                            "one connected body");
  return clump;
}

/// The scene's spheres and clump members together for the overlap and wall checks, with where
/// each came from (a key path) and its clump (-1 for a free particle).
struct PlacedSphere
{
  ParticleSpec spec;
  std::string key;
  int clump = -1;
};

std::vector<PlacedSphere> placedSpheres(const SceneConfig& scene)
{
  std::vector<PlacedSphere> out;
  for (std::size_t k = 0; k < scene.particles.size(); ++k)
    out.push_back(PlacedSphere{ scene.particles[k], "particles." + std::to_string(k), -1 });
  for (std::size_t c = 0; c < scene.clumps.size(); ++c)
  {
    const ClumpSpec& clump = scene.clumps[c];
    const std::vector<Vec3> centres = clumpMemberCentresM(clump);
    for (std::size_t k = 0; k < clump.members.size(); ++k)
    {
      ParticleSpec spec;
      spec.id = clump.members[k].id;
      spec.radius_m = clump.members[k].radius_m;
      spec.position_m = centres[k];
      out.push_back(PlacedSphere{ spec, "clumps." + std::to_string(c) + ".members." + std::to_string(k),
                                  static_cast<int>(c) });
    }
  }
  return out;
}

/// Rejects duplicate clump ids and particle ids shared by particles and members, members placed
/// beyond the coordinate limit, and deep overlaps between members of different clumps or members
/// and particles (those of one clump overlap by design), as checkParticles does for particles.
void checkClumps(const SceneConfig& scene)
{
  std::map<int, std::size_t> clump_ids;
  for (std::size_t c = 0; c < scene.clumps.size(); ++c)
  {
    const auto [it, inserted] = clump_ids.emplace(scene.clumps[c].id, c);
    if (!inserted)
      throw ConfigError(scene.file, "clumps." + std::to_string(c) + ".id",
                        "clump id " + std::to_string(scene.clumps[c].id) + " is already used by clumps." +
                            std::to_string(it->second));
  }
  const std::vector<PlacedSphere> spheres = placedSpheres(scene);
  std::map<int, std::size_t> ids;
  for (std::size_t k = 0; k < spheres.size(); ++k)
  {
    const auto [it, inserted] = ids.emplace(spheres[k].spec.id, k);
    if (!inserted)
      throw ConfigError(scene.file, spheres[k].key + ".id",
                        "id " + std::to_string(spheres[k].spec.id) + " is already used by " + spheres[it->second].key);
    if (spheres[k].clump >= 0 && !(spheres[k].spec.position_m.cwiseAbs().maxCoeff() <= limits::kMaxCoordinateM))
      throw ConfigError(scene.file, spheres[k].key + ".offset_m", "the member lies beyond the coordinate limit");
  }
  // Members against everything but their own clump (free particles against each other were
  // checkParticles', each its own body here).
  std::vector<ParticleSpec> placed;
  std::vector<int> body;
  for (std::size_t k = 0; k < spheres.size(); ++k)
  {
    placed.push_back(spheres[k].spec);
    body.push_back(spheres[k].clump >= 0 ? spheres[k].clump : -1 - static_cast<int>(k));
  }
  if (const std::optional<ParticleOverlap> deep = findDeepOverlap(placed, &body))
  {
    const PlacedSphere &a = spheres[deep->first], &b = spheres[deep->second];
    std::ostringstream what;
    what << "overlaps " << a.key << " (id " << a.spec.id << ") by " << deep->overlap_m
         << " m; initial overlaps may be at most 10 % of the smaller radius";
    throw ConfigError(scene.file, b.key, what.str());
  }
  for (const PlacedSphere& s : spheres)
  {
    if (s.clump < 0)
      continue;
    for (std::size_t w = 0; w < scene.walls.size(); ++w)
    {
      const double distance_m = wallProximity(scene.walls[w], Vec3::Zero(), s.spec.position_m).distance_m;
      if (distance_m >= 0.9 * s.spec.radius_m)
        continue;
      std::ostringstream what;
      what << "clump member " << s.spec.id << " (radius " << s.spec.radius_m << " m) ";
      if (distance_m < 0.0)
        what << "lies outside wall " << w << " ('" << scene.walls[w].name << "')";
      else
        what << "overlaps wall " << w << " ('" << scene.walls[w].name << "') by " << s.spec.radius_m - distance_m
             << " m; initial overlaps may be at most 10 % of the radius";
      throw ConfigError(scene.file, s.key + ".offset_m", what.str());
    }
  }
}

/// Rejects duplicate ids, overlapping kinematic bodies, and initial overlaps deep enough to
/// launch particles (more than 10 % of the smaller radius).
void checkParticles(const std::vector<ParticleSpec>& particles, const std::string& file)
{
  std::map<int, std::size_t> seen;
  for (std::size_t k = 0; k < particles.size(); ++k)
  {
    const auto [it, inserted] = seen.emplace(particles[k].id, k);
    if (!inserted)
      throw ConfigError(file, "particles." + std::to_string(k) + ".id",
                        "id " + std::to_string(particles[k].id) + " is already used by particles." +
                            std::to_string(it->second));
  }
  if (const std::optional<ParticleOverlap> deep = findDeepOverlap(particles))
  {
    const ParticleSpec& a = particles[deep->first];
    const bool both_kinematic = a.kinematic && particles[deep->second].kinematic;
    std::ostringstream what;
    what << "overlaps particle " << a.id << " by " << deep->overlap_m << " m; "
         << (both_kinematic ? "kinematic bodies must not overlap"
                            : "initial overlaps may be at most 10 % of the smaller radius");
    throw ConfigError(file, "particles." + std::to_string(deep->second) + ".position_m", what.str());
  }
}

/// Rejects a particle that starts behind a wall or in it by more than 10 % of its radius (the
/// contact would launch it at once). Kinematic particles never touch walls and may be anywhere.
void checkParticlesAgainstWalls(const SceneConfig& scene)
{
  for (std::size_t k = 0; k < scene.particles.size(); ++k)
  {
    const ParticleSpec& p = scene.particles[k];
    if (p.kinematic)
      continue;
    for (std::size_t w = 0; w < scene.walls.size(); ++w)
    {
      const double distance_m = wallProximity(scene.walls[w], Vec3::Zero(), p.position_m).distance_m;
      if (distance_m >= 0.9 * p.radius_m)
        continue;
      std::ostringstream what;
      what << "particle " << p.id << " (radius " << p.radius_m << " m) ";
      if (distance_m < 0.0)
        what << "lies outside wall " << w << " ('" << scene.walls[w].name << "'): its centre is " << -distance_m
             << " m behind the wall's surface";
      else
        what << "overlaps wall " << w << " ('" << scene.walls[w].name << "') by " << p.radius_m - distance_m
             << " m; initial overlaps may be at most 10 % of the radius";
      throw ConfigError(scene.file, "particles." + std::to_string(k) + ".position_m", what.str());
    }
  }
}
}  // namespace

std::optional<ParticleOverlap> findDeepOverlap(const std::vector<ParticleSpec>& particles, const std::vector<int>* body)
{
  ParticleStore store;
  for (const ParticleSpec& p : particles)
    store.add(p, 1.0);
  NeighborSearch search(0.0);
  std::vector<ParticlePair> pairs;
  search.proposePairs(store, pairs, true);
  for (const ParticlePair& pair : pairs)
  {
    if (body && (*body)[pair.first] == (*body)[pair.second])
      continue;
    const ParticleSpec& a = particles[pair.first];
    const ParticleSpec& b = particles[pair.second];
    const double overlap = a.radius_m + b.radius_m - (a.position_m - b.position_m).norm();
    const bool both_kinematic = a.kinematic && b.kinematic;
    if (overlap <= 0.0 || (!both_kinematic && overlap <= 0.1 * std::min(a.radius_m, b.radius_m)))
      continue;
    return ParticleOverlap{ static_cast<std::size_t>(pair.first), static_cast<std::size_t>(pair.second), overlap };
  }
  return std::nullopt;
}

void checkStepCount(const std::string& file, const std::string& key, double run_time_s, double time_step_s,
                    const std::string& time_step_origin)
{
  const double steps = run_time_s / time_step_s;
  if (steps <= limits::kMaxRunSteps)
    return;
  // An absurd input can make either number overflow; the message then says so, not "inf".
  const auto amount = [](double v) {
    std::ostringstream text;
    if (std::isfinite(v))
      text << v;
    else
      text << "more than 1e308";
    return text.str();
  };
  std::ostringstream what;
  what << amount(run_time_s) << " s at the time step " << time_step_s << " s (" << time_step_origin << ") is "
       << amount(steps) << " steps, more than the " << limits::kMaxRunSteps
       << " a run may take (days of computing); shorten the run or lengthen the time step";
  throw ConfigError(file, key, what.str());
}

SceneConfig loadSceneFile(const std::string& file, const std::vector<std::string>& overrides)
{
  YAML::Node root = loadYamlFile(file);
  applyOverrides(root, overrides, file);
  const YamlMap top(root, file, "");
  SceneConfig scene;
  scene.file = file;
  WorldSettings& world = scene.world;

  scene.duration_s = top.number("duration_s", Range::positive());
  scene.output_interval_s = top.number("output_interval_s", Range::positive());
  scene.time_step_fraction =
      top.number("time_step_fraction", Range::closed(limits::kMinTimeStepFraction, 1.0), 0.2);
  scene.time_step_explicit = top.has("time_step_s");
  world.time_step_s = top.number("time_step_s", Range{ 0.0, 1.0, true, false, false }, 0.0);
  world.gravity_mps2 = top.vector3("gravity_mps2", Range::closed(-limits::kMaxGravityMps2, limits::kMaxGravityMps2),
                                   Vec3(0.0, 0.0, -9.81));
  if (top.has("water"))
    world.water = readWater(top.map("water"));
  else
    top.accept("water");
  world.particle_material = top.has("material") ? readMaterial(top.map("material"), Material(), false) : Material();
  top.accept("material");
  if (top.has("solver"))
  {
    const YamlMap solver = top.map("solver");
    world.skin_m = solver.number("skin_m", Range{ 0.0, 1.0, true, false, false }, world.skin_m);
    world.clamp_normal_force = solver.boolean("clamp_normal_force", world.clamp_normal_force);
    world.max_speed_mps = solver.number("max_speed_mps", Range{ 0.0, limits::kMaxSpeedLimitMps, true, false, false },
                                        world.max_speed_mps);
    world.threads = static_cast<int>(solver.integer("threads", 1, kMaxThreads, world.threads));
    world.work_chunks = static_cast<int>(solver.integer("work_chunks", 1, kMaxWorkChunks, world.work_chunks));
    world.resort_gap_factor = readResortGapFactor(solver, world.resort_gap_factor);
    solver.finish();
  }
  top.accept("solver");

  if (top.has("bond"))
  {
    const YamlMap bond = top.map("bond");
    scene.form_bonds = bond.choice("create", { "touching", "none" }, "touching") == "touching";
    scene.bond_gap_m = bond.number("gap_m", Range::nonNegative(), 0.0);
    scene.bond = readBondParams(bond, BondParams());
    bond.finish();
  }
  top.accept("bond");
  scene.time_step_bond_fraction =
      top.number("time_step_bond_fraction", Range{ 0.0, 1.0, true, false, false }, scene.time_step_bond_fraction);
  scene.accept_unstable_time_step = top.boolean("accept_unstable_time_step", false);

  const std::vector<YAML::Node> walls = top.sequence("walls");
  for (std::size_t k = 0; k < walls.size(); ++k)
    scene.walls.push_back(readWall(YamlMap(walls[k], file, "walls." + std::to_string(k)), world.particle_material,
                                   world.max_speed_mps));

  const std::vector<YAML::Node> particles = top.sequence("particles");
  for (std::size_t k = 0; k < particles.size(); ++k)
    scene.particles.push_back(
        readParticle(YamlMap(particles[k], file, "particles." + std::to_string(k)), world.max_speed_mps));
  const std::vector<YAML::Node> clumps = top.sequence("clumps");
  for (std::size_t k = 0; k < clumps.size(); ++k)
    scene.clumps.push_back(readClump(YamlMap(clumps[k], file, "clumps." + std::to_string(k)), world.max_speed_mps));
  if (scene.particles.empty() && scene.clumps.empty())
    top.fail("particles", "a scene needs at least one particle" + top.misspellingHint("particles"));
  top.finish();
  checkParticles(scene.particles, file);
  checkParticlesAgainstWalls(scene);
  if (!scene.clumps.empty())
    checkClumps(scene);

  if (!scene.time_step_explicit)
  {
    // The smallest sphere, particle or clump member, sets the Rayleigh step.
    std::vector<ParticleSpec> spheres = scene.particles;
    for (const ClumpSpec& clump : scene.clumps)
      for (const ClumpMemberSpec& m : clump.members)
      {
        ParticleSpec sphere;
        sphere.radius_m = m.radius_m;
        spheres.push_back(sphere);
      }
    world.time_step_s = recommendedTimeStepS(spheres, world.particle_material, scene.time_step_fraction);
  }
  const std::string step_origin =
      scene.time_step_explicit ? "time_step_s"
                               : "time_step_fraction of the Rayleigh step of the smallest particle, from its radius_m "
                                 "and material.density_kgpm3, youngs_modulus_pa, poisson_ratio";
  checkStepCount(file, "duration_s", scene.duration_s, world.time_step_s, step_origin);
  if (scene.output_interval_s < world.time_step_s)
  {
    std::ostringstream what;
    what << scene.output_interval_s << " s: must be at least the time step, " << world.time_step_s << " s ("
         << step_origin << ")";
    top.fail("output_interval_s", what.str());
  }
  return scene;
}

World buildWorld(const SceneConfig& scene, std::string* warning)
{
  World world(scene.world);
  for (const WallSpec& wall : scene.walls)
    world.addWall(wall);
  for (const ParticleSpec& particle : scene.particles)
    world.addParticle(particle);
  for (const ClumpSpec& clump : scene.clumps)
    world.addClump(clump);
  if (!scene.form_bonds)
    return world;
  world.formBonds(scene.bond, scene.bond_gap_m);
  const double bound = world.bondStableTimeStepS();
  if (!scene.time_step_explicit)
  {
    world.setTimeStepS(std::min(scene.world.time_step_s, scene.time_step_bond_fraction * bound));
    checkStepCount(scene.file, "duration_s", scene.duration_s, world.timeStepS(),
                   "time_step_bond_fraction of the bonds' stability bound, from bond.normal_stiffness_npm3 and the "
                   "particles' masses");
    return world;
  }
  if (scene.world.time_step_s <= bound)
    return world;
  std::ostringstream what;
  what << scene.world.time_step_s << " s is above the stability bound of the bonds, " << bound
       << " s (2/omega_max, docs/model.md section 2)";
  if (!scene.accept_unstable_time_step)
    throw ConfigError(scene.file, "time_step_s",
                      what.str() + "; use a smaller step or set accept_unstable_time_step: true");
  if (warning)
    *warning = "warning: time_step_s: " + what.str() + "; accepted (accept_unstable_time_step: true)";
  return world;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/config/scene_config.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "ice_ridge_dem/config/material_config.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem
{
namespace
{
VelocitySchedule readSchedule(const YamlMap& owner, const std::string& key, const Vec3& initial_mps)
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
    item.finish();
    previous_until = segment.until_s;
    schedule.segments.push_back(segment);
  }
  return schedule;
}

WallSpec readWall(const YamlMap& w, const Material& scene_material)
{
  WallSpec wall;
  const std::string type = w.choice("type", { "plane", "cylinder", "ring" }, "");
  if (type.empty())
    w.fail("type", "missing required key (plane | cylinder | ring)");
  wall.name = w.text("name", type);
  if (type == "plane")
  {
    wall.type = WallType::Plane;
    wall.point_m = w.vector3("point_m", Range::any());
    wall.axis = w.direction("normal", Vec3::UnitZ());
  }
  else if (type == "cylinder")
  {
    wall.type = WallType::Cylinder;
    wall.point_m = w.vector3("axis_point_m", Range::any());
    wall.axis = w.direction("axis", Vec3::UnitZ());
    wall.radius_m = w.number("radius_m", Range::positive());
    wall.inside = w.boolean("inside", true);
  }
  else
  {
    wall.type = WallType::Ring;
    wall.point_m = w.vector3("axis_point_m", Range::any());
    wall.axis = w.direction("axis", Vec3::UnitZ());
    wall.inner_radius_m = w.number("inner_radius_m", Range::nonNegative(), 0.0);
    wall.radius_m = w.number("outer_radius_m", Range{ wall.inner_radius_m, 1e308, true, false, false });
    wall.bottom_m = w.number("bottom_m", Range::any());
    wall.top_m = w.number("top_m", Range{ wall.bottom_m, 1e308, true, false, false });
  }
  wall.bonded = w.boolean("bonded", false);
  wall.material = w.has("material") ? readMaterial(w.map("material"), scene_material, true) : scene_material;
  const Vec3 velocity = w.vector3("velocity_mps", Range::any(), Vec3::Zero());
  wall.motion = readSchedule(w, "velocity_schedule", velocity);
  w.finish();
  return wall;
}

ParticleSpec readParticle(const YamlMap& p)
{
  ParticleSpec spec;
  spec.id = static_cast<int>(p.integer("id", 0, 2147483647L));
  spec.radius_m = p.number("radius_m", Range{ 0.0, 100.0, true, false, false });
  spec.position_m = p.vector3("position_m", Range::any());
  spec.velocity_mps = p.vector3("velocity_mps", Range::any(), Vec3::Zero());
  spec.angular_velocity_radps = p.vector3("angular_velocity_radps", Range::any(), Vec3::Zero());
  spec.external_force_n = p.vector3("external_force_n", Range::any(), Vec3::Zero());
  spec.kinematic = p.boolean("kinematic", false);
  if (p.has("velocity_schedule") && !spec.kinematic)
    p.fail("velocity_schedule", "only a kinematic particle (kinematic: true) follows a velocity schedule");
  spec.schedule = readSchedule(p, "velocity_schedule", spec.velocity_mps);
  p.finish();
  return spec;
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
  ParticleStore store;
  for (const ParticleSpec& p : particles)
    store.add(p, 1.0);
  NeighborSearch search(0.0);
  std::vector<ParticlePair> pairs;
  search.proposePairs(store, pairs, true);
  for (const ParticlePair& pair : pairs)
  {
    const ParticleSpec& a = particles[pair.first];
    const ParticleSpec& b = particles[pair.second];
    const double overlap = a.radius_m + b.radius_m - (a.position_m - b.position_m).norm();
    const bool both_kinematic = a.kinematic && b.kinematic;
    if (overlap <= 0.0 || (!both_kinematic && overlap <= 0.1 * std::min(a.radius_m, b.radius_m)))
      continue;
    std::ostringstream what;
    what << "overlaps particle " << a.id << " by " << overlap << " m; "
         << (both_kinematic ? "kinematic bodies must not overlap"
                            : "initial overlaps may be at most 10 % of the smaller radius");
    throw ConfigError(file, "particles." + std::to_string(pair.second) + ".position_m", what.str());
  }
}
}  // namespace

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
  scene.time_step_fraction = top.number("time_step_fraction", Range{ 0.0, 1.0, true, false, false }, 0.2);
  scene.time_step_explicit = top.has("time_step_s");
  world.time_step_s = top.number("time_step_s", Range{ 0.0, 1.0, true, false, false }, 0.0);
  world.gravity_mps2 = top.vector3("gravity_mps2", Range::any(), Vec3(0.0, 0.0, -9.81));
  if (top.has("water"))
    world.water = readWater(top.map("water"));
  else
    top.accept("water");
  world.particle_material = top.has("material") ? readMaterial(top.map("material"), Material(), false) : Material();
  top.accept("material");
  if (top.has("solver"))
  {
    const YamlMap solver = top.map("solver");
    world.skin_m = solver.number("skin_m", Range::positive(), world.skin_m);
    world.clamp_normal_force = solver.boolean("clamp_normal_force", world.clamp_normal_force);
    world.max_speed_mps = solver.number("max_speed_mps", Range::positive(), world.max_speed_mps);
    world.threads = static_cast<int>(solver.integer("threads", 1, kMaxThreads, world.threads));
    world.work_chunks = static_cast<int>(solver.integer("work_chunks", 1, kMaxWorkChunks, world.work_chunks));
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
    scene.walls.push_back(readWall(YamlMap(walls[k], file, "walls." + std::to_string(k)), world.particle_material));

  const std::vector<YAML::Node> particles = top.sequence("particles");
  for (std::size_t k = 0; k < particles.size(); ++k)
    scene.particles.push_back(readParticle(YamlMap(particles[k], file, "particles." + std::to_string(k))));
  if (scene.particles.empty())
    top.fail("particles", "a scene needs at least one particle");
  top.finish();
  checkParticles(scene.particles, file);

  if (!scene.time_step_explicit)
  {
    world.time_step_s = recommendedTimeStepS(scene.particles, world.particle_material, scene.time_step_fraction);
  }
  if (scene.output_interval_s < world.time_step_s)
    top.fail("output_interval_s", "must be at least the time step (" + std::to_string(world.time_step_s) + " s)");
  return scene;
}

World buildWorld(const SceneConfig& scene, std::string* warning)
{
  World world(scene.world);
  for (const WallSpec& wall : scene.walls)
    world.addWall(wall);
  for (const ParticleSpec& particle : scene.particles)
    world.addParticle(particle);
  if (!scene.form_bonds)
    return world;
  world.formBonds(scene.bond, scene.bond_gap_m);
  const double bound = world.bondStableTimeStepS();
  if (!scene.time_step_explicit)
  {
    world.setTimeStepS(std::min(scene.world.time_step_s, scene.time_step_bond_fraction * bound));
    return world;
  }
  if (scene.world.time_step_s <= bound)
    return world;
  std::ostringstream what;
  what << scene.world.time_step_s << " s is above the stability bound of the bonds, " << bound
       << " s (2/omega_max, physics.md section 2)";
  if (!scene.accept_unstable_time_step)
    throw ConfigError(scene.file, "time_step_s",
                      what.str() + "; use a smaller step or set accept_unstable_time_step: true");
  if (warning)
    *warning = "warning: time_step_s: " + what.str() + "; accepted (accept_unstable_time_step: true)";
  return world;
}
}  // namespace ice_ridge_dem

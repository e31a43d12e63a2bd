#include "ice_ridge_dem/config/structure_config.h"

#include <algorithm>
#include <cmath>

#include "ice_ridge_dem/config/keel_sections.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
Range structureTravelRange(const StructureSpec& spec)
{
  const PunchGeometry& g = spec.keel.geometry;
  const double half_length_m = g.domain_box ? 0.5 * g.domain_box->length_m : 0.0;
  const double room_m = half_length_m - 2.0 * g.block_radius_max_m - 0.5 * spec.diameter_m - spec.start_x_m;
  return Range{ 0.0, room_m, true, false, false };
}

StructureConfig loadStructureFile(const std::string& file, const std::vector<std::string>& overrides)
{
  YAML::Node root = loadYamlFile(file);
  applyOverrides(root, overrides, file);
  return readStructureConfig(root, file);
}

StructureConfig readStructureConfig(const YAML::Node& root, const std::string& file)
{
  const YamlMap top(root, file, "");
  if (root.IsMap() && !root["structure"] && root["geometry"] && root["geometry"].IsMap() &&
      root["geometry"]["domain_radius_m"])  // a punch config's own key
    top.fail("structure", "missing: this is a punch config (geometry.domain_radius_m, no structure: section); run it "
                          "with ridge_dem punch");
  StructureConfig config;
  StructureSpec& st = config.spec;
  PunchSpec& s = st.keel;

  readMaterialAndWater(top, s);

  const YamlMap geometry = top.map("geometry");
  PunchGeometry& g = s.geometry;
  const YamlMap domain = geometry.map("domain");
  PlanBox box;
  box.length_m = domain.number("length_m", Range::closed(1.0, 200.0));
  box.width_m = domain.number("width_m", Range::closed(1.0, 200.0));
  domain.finish();
  g.domain_box = box;
  readKeelAndLayer(geometry, g, 0.125 * std::min(box.length_m, box.width_m),
                   "an eighth of the smaller of geometry.domain.length_m and width_m", slabBlocksRequested(top));
  geometry.finish();

  // The structure stays a block's diameter (4 radius_max_m across) inside the domain's sides, and
  // from its start to the end of its travel inside its ends, its front a block's diameter short
  // of the downstream wall.
  const double block_m = 2.0 * g.block_radius_max_m, half_length_m = 0.5 * box.length_m;
  const YamlMap structure = top.map("structure");
  st.diameter_m = structure.number("diameter_m", Range{ 0.0, box.width_m - 2.0 * block_m, true, false, false });
  const double radius_m = 0.5 * st.diameter_m;
  st.velocity_mps = structure.number("velocity_mps", indenterVelocityRange());
  st.start_x_m = structure.number(
      "start_x_m", Range{ -half_length_m + radius_m, half_length_m - radius_m - block_m, false, true, false });
  st.travel_m = structure.number("travel_m", structureTravelRange(st));
  // Up to the travel itself (the mean of the last sample): a node's run of a shorter travel than
  // the config's has its steady start moved to that travel's end, and its checkpoint must read back.
  st.steady_from_m = structure.number("steady_from_m", Range::closed(0.0, st.travel_m));
  structure.finish();

  readPackingSection(top, s, config.packing_file, config.max_blocks);

  const YamlMap bond = top.map("bond");
  readBondSection(bond, s);
  st.bond_to_structure = bond.boolean("bond_to_structure", st.bond_to_structure);
  bond.finish();

  const YamlMap run = top.map("run");
  readRunSection(run, s);
  run.finish();
  readDriveSection(top, s, config.command_file);

  const YamlMap iso = top.map("iso19906");
  config.iso_cohesion_pa = iso.number("cohesion_pa", Range::closed(0.0, 1e7));
  config.iso_friction_angle_deg = iso.number("friction_angle_deg", Range{ 0.0, 90.0, false, true, false },
                                             std::atan(s.material.friction) * 180.0 / kPi);
  iso.finish();
  top.finish();
  checkKeelRunLength(top, s, "structure.velocity_mps", st.travel_m / st.velocity_mps,
                     "structure.travel_m over structure.velocity_mps");
  return config;
}

YAML::Node structureConfigToYaml(const StructureConfig& config)
{
  const StructureSpec& st = config.spec;
  YAML::Node n;
  keelSectionsToYaml(n, st.keel, config.packing_file, config.max_blocks);
  n["geometry"]["domain"]["length_m"] = yamlReal(st.keel.geometry.domain_box->length_m);
  n["geometry"]["domain"]["width_m"] = yamlReal(st.keel.geometry.domain_box->width_m);
  n["structure"]["diameter_m"] = yamlReal(st.diameter_m);
  n["structure"]["velocity_mps"] = yamlReal(st.velocity_mps);
  n["structure"]["start_x_m"] = yamlReal(st.start_x_m);
  n["structure"]["travel_m"] = yamlReal(st.travel_m);
  n["structure"]["steady_from_m"] = yamlReal(st.steady_from_m);
  n["bond"]["bond_to_structure"] = st.bond_to_structure;
  n["iso19906"]["cohesion_pa"] = yamlReal(config.iso_cohesion_pa);
  n["iso19906"]["friction_angle_deg"] = yamlReal(config.iso_friction_angle_deg);
  driveSectionToYaml(n, st.keel.drive, config.command_file);
  return n;
}
}  // namespace ice_ridge_dem

#include "ice_ridge_dem/config/punch_config.h"

#include <string>

#include "ice_ridge_dem/config/keel_sections.h"
#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem
{
namespace
{
/// Rejects a punch of more than limits::kMaxRunSteps steps.
void checkPunchLength(const YamlMap& top, const PunchSpec& spec)
{
  checkKeelRunLength(top, spec, "run.indenter_velocity_mps", spec.final_displacement_m / spec.indenter_velocity_mps,
                     "run.final_displacement_m over run.indenter_velocity_mps");
}
}  // namespace

Range indenterVelocityRange()
{
  return Range::closed(limits::kMinIndenterVelocityMps, limits::kMaxIndenterVelocityMps);
}

Range finalDisplacementRange(const PunchGeometry& g)
{
  return Range{ 0.0, g.keel_thickness_m + g.layer_thickness_m, true, false, false };
}

PunchConfig loadPunchFile(const std::string& file, const std::vector<std::string>& overrides)
{
  YAML::Node root = loadYamlFile(file);
  applyOverrides(root, overrides, file);
  return readPunchConfig(root, file);
}

PunchConfig readPunchConfig(const YAML::Node& root, const std::string& file)
{
  const YamlMap top(root, file, "");
  // A structure config given where a punch config is taken (ridge_dem punch, a sweep's base,
  // bench --punch) said only "geometry.domain_radius_m: missing required key".
  if (root.IsMap() && root["structure"])
    top.fail("structure", "this is a structure config (it has a structure: section), and this command takes a punch "
                          "config; run it with ridge_dem structure");
  PunchConfig config;
  PunchSpec& s = config.spec;

  readMaterialAndWater(top, s);

  const YamlMap geometry = top.map("geometry");
  PunchGeometry& g = s.geometry;
  g.domain_radius_m = geometry.number("domain_radius_m", Range{ 0.5, 100.0, false, false, false });
  readKeelAndLayer(geometry, g, 0.25 * g.domain_radius_m, "a quarter of geometry.domain_radius_m",
                   slabBlocksRequested(top));
  const YamlMap indenter = geometry.map("indenter");
  g.indenter_diameter_m =
      indenter.number("diameter_m", Range{ 0.0, 2.0 * g.domain_radius_m - 2.0 * g.block_radius_max_m, true, true, false });
  indenter.finish();
  geometry.finish();

  readPackingSection(top, s, config.packing_file, config.max_blocks);

  const YamlMap bond = top.map("bond");
  readBondSection(bond, s);
  s.bond_to_indenter = bond.boolean("bond_to_indenter", s.bond_to_indenter);
  bond.finish();

  const YamlMap run = top.map("run");
  readRunSection(run, s);
  s.indenter_velocity_mps = run.number("indenter_velocity_mps", indenterVelocityRange());
  s.final_displacement_m = run.number("final_displacement_m", finalDisplacementRange(g));
  run.finish();
  readDriveSection(top, s, config.command_file);
  top.finish();
  checkPunchLength(top, s);
  return config;
}

YAML::Node punchConfigToYaml(const PunchConfig& config)
{
  const PunchSpec& s = config.spec;
  YAML::Node n;
  keelSectionsToYaml(n, s, config.packing_file, config.max_blocks);
  n["geometry"]["domain_radius_m"] = yamlReal(s.geometry.domain_radius_m);
  n["geometry"]["indenter"]["diameter_m"] = yamlReal(s.geometry.indenter_diameter_m);
  n["bond"]["bond_to_indenter"] = s.bond_to_indenter;
  n["run"]["indenter_velocity_mps"] = yamlReal(s.indenter_velocity_mps);
  n["run"]["final_displacement_m"] = yamlReal(s.final_displacement_m);
  driveSectionToYaml(n, s.drive, config.command_file);
  return n;
}
}  // namespace ice_ridge_dem

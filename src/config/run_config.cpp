#include "ice_ridge_dem/config/run_config.h"

#include "ice_ridge_dem/config/yaml_reader.h"

namespace ice_ridge_dem
{
const char* scenarioName(Scenario scenario)
{
  return scenario == Scenario::Structure ? "structure" : "punch";
}

RunConfig::RunConfig(PunchConfig punch) : config_(std::move(punch)) {}

RunConfig::RunConfig(StructureConfig structure)
  : config_(std::move(structure)), steady_from_given_m_(std::get<StructureConfig>(config_).spec.steady_from_m)
{
}

Scenario RunConfig::scenario() const
{
  return structure() ? Scenario::Structure : Scenario::Punch;
}

const PunchSpec& RunConfig::keel() const
{
  return structure() ? structure()->spec.keel : punch()->spec;
}

PunchSpec& RunConfig::keel()
{
  return const_cast<PunchSpec&>(static_cast<const RunConfig&>(*this).keel());
}

const std::string& RunConfig::packingFile() const
{
  return structure() ? structure()->packing_file : punch()->packing_file;
}

long RunConfig::maxBlocks() const
{
  return structure() ? structure()->max_blocks : punch()->max_blocks;
}

const std::string& RunConfig::commandFile() const
{
  return structure() ? structure()->command_file : punch()->command_file;
}

double RunConfig::velocityMps() const
{
  return structure() ? structure()->spec.velocity_mps : punch()->spec.indenter_velocity_mps;
}

double RunConfig::travelM() const
{
  return structure() ? structure()->spec.travel_m : punch()->spec.final_displacement_m;
}

std::optional<std::string> RunConfig::checkMotion(double velocity_mps, double travel_m, const MotionNames& names) const
{
  if (auto e = outsideRange(names.velocity, velocity_mps, indenterVelocityRange()))  // the same slow push
    return e;
  return outsideRange(names.travel, travel_m,
                      structure() ? structureTravelRange(structure()->spec) : finalDisplacementRange(punch()->spec.geometry));
}

void RunConfig::setMotion(double velocity_mps, double travel_m)
{
  if (auto* s = std::get_if<StructureConfig>(&config_))
  {
    s->spec.velocity_mps = velocity_mps;
    s->spec.travel_m = travel_m;
    s->spec.steady_from_m = std::min(steady_from_given_m_, travel_m);
    return;
  }
  PunchSpec& p = std::get<PunchConfig>(config_).spec;
  p.indenter_velocity_mps = velocity_mps;
  p.final_displacement_m = travel_m;
}

DrivenRun RunConfig::makeRun(const Keel& keel) const
{
  return structure() ? makeStructureRun(structure()->spec, keel) : makePunchRun(punch()->spec, keel);
}

YAML::Node RunConfig::toYaml() const
{
  return structure() ? structureConfigToYaml(*structure()) : punchConfigToYaml(*punch());
}

bool isStructureConfig(const YAML::Node& root)
{
  return root.IsMap() && root["structure"];
}

RunConfig loadRunFile(const std::string& file, const std::vector<std::string>& overrides)
{
  YAML::Node root = loadYamlFile(file);
  applyOverrides(root, overrides, file);
  if (isStructureConfig(root))
    return RunConfig(readStructureConfig(root, file));
  return RunConfig(readPunchConfig(root, file));
}

RunConfig loadRunText(const std::string& text, Scenario scenario, const std::string& name)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::Exception& e)
  {
    throw ConfigError(name, "", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " +
                                    yamlParseError(e));
  }
  if (scenario == Scenario::Structure)
    return RunConfig(readStructureConfig(root, name));
  return RunConfig(readPunchConfig(root, name));
}
}  // namespace ice_ridge_dem

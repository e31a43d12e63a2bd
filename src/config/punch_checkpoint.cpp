#include "ice_ridge_dem/config/punch_checkpoint.h"

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/engine/checkpoint_file.h"

namespace ice_ridge_dem
{
void savePunchSetup(StateWriter& out, const std::string& kind, const PunchConfig& config, const Keel& keel)
{
  out.text(kind);
  const std::string config_yaml = YAML::Dump(punchConfigToYaml(config));
  out.text(config_yaml);
  out.u64(fnv1a64(config_yaml));
  out.u64(keel.blocks.size());
  for (const ParticleSpec& block : keel.blocks)
  {
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(block.id)));
    out.f64(block.radius_m);
    out.vec3(block.position_m);
  }
  out.f64(keel.thickness_m);
  out.f64(keel.porosity);
  out.f64(keel.pack_sim_time_s);
  out.u8(keel.settled ? 1 : 0);
}

void loadPunchSetup(StateReader& in, const std::string& kind, const std::string& name, PunchConfig& config, Keel& keel)
{
  if (const std::string found = in.text("its kind"); found != kind)
    throw StateError("a checkpoint of " + (found.size() < 40 ? "'" + found + "'" : std::string("another program")) +
                     ", not of " + kind);
  const std::string config_yaml = in.text("its config");
  if (in.u64("its config") != fnv1a64(config_yaml))
    throw StateError("corrupt: its config does not match the config's hash");
  config = loadPunchText(config_yaml, name + " (its config)");
  keel.blocks.resize(in.u64("its keel"));
  for (ParticleSpec& block : keel.blocks)
  {
    block.id = static_cast<int>(static_cast<std::int64_t>(in.u64("its keel")));
    block.radius_m = in.f64("its keel");
    block.position_m = in.vec3("its keel");
  }
  keel.thickness_m = in.f64("its keel");
  keel.porosity = in.f64("its keel");
  keel.pack_sim_time_s = in.f64("its keel");
  keel.settled = in.u8("its keel") != 0;
}
}  // namespace ice_ridge_dem

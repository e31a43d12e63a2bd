#include "ice_ridge_dem/config/run_setup.h"

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/engine/checkpoint_file.h"

namespace ice_ridge_dem
{
void saveRunSetup(StateWriter& out, const std::string& kind, const RunConfig& config, const Keel& keel)
{
  out.text(kind);
  out.text(config.name());
  const std::string config_yaml = YAML::Dump(config.toYaml());
  out.text(config_yaml);
  out.u64(fnv1a64(config_yaml));
  out.u64(keel.blocks.size());
  for (const ParticleSpec& block : keel.blocks)
  {
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(block.id)));
    out.f64(block.radius_m);
    out.vec3(block.position_m);
  }
  // Slab blocks: each slab's pose and members (their mass properties are integrated again on load,
  // to the same bits).
  out.u64(keel.slabs.size());
  for (const ClumpSpec& slab : keel.slabs)
  {
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(slab.id)));
    out.vec3(slab.position_m);
    for (double c : { slab.orientation.w(), slab.orientation.x(), slab.orientation.y(), slab.orientation.z() })
      out.f64(c);
    out.u64(slab.members.size());
    for (const ClumpMemberSpec& m : slab.members)
    {
      out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(m.id)));
      out.vec3(m.offset_m);
      out.f64(m.radius_m);
    }
  }
  out.f64(keel.thickness_m);
  out.f64(keel.porosity);
  out.f64(keel.pack_sim_time_s);
  out.u8(keel.settled ? 1 : 0);
}

RunConfig loadRunSetup(StateReader& in, const std::string& kind, const std::string& name, Keel& keel)
{
  if (const std::string found = in.text("its kind"); found != kind)
    throw StateError("a checkpoint of " + (found.size() < 40 ? "'" + found + "'" : std::string("another program")) +
                     ", not of " + kind);
  const std::string scenario = in.text("its scenario");
  if (scenario != scenarioName(Scenario::Punch) && scenario != scenarioName(Scenario::Structure))
    throw StateError("corrupt: its scenario is '" + scenario.substr(0, 40) + "'");
  const std::string config_yaml = in.text("its config");
  if (in.u64("its config") != fnv1a64(config_yaml))
    throw StateError("corrupt: its config does not match the config's hash");
  RunConfig config = loadRunText(config_yaml,
                                 scenario == scenarioName(Scenario::Structure) ? Scenario::Structure : Scenario::Punch,
                                 name + " (its config)");
  const std::uint64_t blocks = in.u64("its keel");
  if (blocks > in.remaining() / 40)  // each block is 40 bytes
    throw StateError("corrupt: it counts " + std::to_string(blocks) + " blocks");
  keel.blocks.resize(blocks);
  for (ParticleSpec& block : keel.blocks)
  {
    block.id = static_cast<int>(static_cast<std::int64_t>(in.u64("its keel")));
    block.radius_m = in.f64("its keel");
    block.position_m = in.vec3("its keel");
  }
  const std::uint64_t slabs = in.u64("its keel");
  if (slabs > in.remaining() / 80)  // each slab is at least 80 bytes
    throw StateError("corrupt: it counts " + std::to_string(slabs) + " slabs");
  keel.slabs.resize(slabs);
  for (ClumpSpec& slab : keel.slabs)
  {
    slab.id = static_cast<int>(static_cast<std::int64_t>(in.u64("its keel")));
    slab.position_m = in.vec3("its keel");
    double q[4];
    for (double& c : q)
      c = in.f64("its keel");
    slab.orientation = Quat(q[0], q[1], q[2], q[3]);
    const std::uint64_t members = in.u64("its keel");
    if (members == 0 || members > in.remaining() / 40)  // each member is 40 bytes
      throw StateError("corrupt: a slab counts " + std::to_string(members) + " members");
    slab.members.resize(members);
    for (ClumpMemberSpec& m : slab.members)
    {
      m.id = static_cast<int>(static_cast<std::int64_t>(in.u64("its keel")));
      m.offset_m = in.vec3("its keel");
      m.radius_m = in.f64("its keel");
    }
  }
  keel.thickness_m = in.f64("its keel");
  keel.porosity = in.f64("its keel");
  keel.pack_sim_time_s = in.f64("its keel");
  keel.settled = in.u8("its keel") != 0;
  if (!keel.slabs.empty())
  {
    const double density = config.keel().material.density_kgpm3;
    for (ClumpSpec& slab : keel.slabs)
      slab.mass = clumpMassProperties(slab, density);
  }
  return config;
}
}  // namespace ice_ridge_dem

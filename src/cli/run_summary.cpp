#include "run_summary.h"

#include <cerrno>
#include <cstdlib>

#include "csv_writers.h"

namespace ice_ridge_dem
{
nlohmann::json yamlToJson(const YAML::Node& node)
{
  if (node.IsMap())
  {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& entry : node)
      out[entry.first.as<std::string>()] = yamlToJson(entry.second);
    return out;
  }
  if (node.IsSequence())
  {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& element : node)
      out.push_back(yamlToJson(element));
    return out;
  }
  const std::string text = node.Scalar();
  if (text == "true" || text == "false")
    return text == "true";
  char* end = nullptr;
  // Integers (a seed, a thread count) as JSON integers, other numbers as doubles.
  errno = 0;
  const long long integer = std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && end && *end == '\0' && errno != ERANGE)
    return integer;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0')
    return v;
  return text;
}
void addBodyCounts(nlohmann::json& summary, const World& world)
{
  std::size_t members = 0;
  for (const Clump& clump : world.clumps().clumps)
    members += clump.member_index.size();
  summary["particle_count"] = world.particles().size() - members + world.clumps().size();
  summary["sphere_count"] = world.particles().size();
  summary["clump_count"] = world.clumps().size();
}

void addRunFigures(nlohmann::json& summary, const World& world, double wall_s, int threads, std::uint64_t seed)
{
  const double particle_steps = static_cast<double>(world.stepCount()) * static_cast<double>(world.particles().size());
  summary["time_step_s"] = world.timeStepS();
  summary["steps"] = world.stepCount();
  summary["sim_time_s"] = world.timeS();
  summary["wall_s"] = wall_s;
  summary["real_time_factor"] = wall_s > 0.0 ? world.timeS() / wall_s : 0.0;
  summary["ns_per_particle_step"] = particle_steps > 0.0 ? 1e9 * wall_s / particle_steps : 0.0;
  summary["threads"] = threads;
  summary["seed"] = seed;
  if (world.initialEnergy())
    summary["energy_initial"] = energyJson(*world.initialEnergy());
  summary["energy"] = energyJson(world.energy());
}
}  // namespace ice_ridge_dem

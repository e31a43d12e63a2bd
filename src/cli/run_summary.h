#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// A resolved config (YAML) as JSON for summary.json: maps and lists as they are, integers as
/// JSON integers, other numbers as doubles, true/false as booleans, the rest as strings.
nlohmann::json yamlToJson(const YAML::Node& node);

/// The figures every run's summary.json has: time_step_s, steps, sim_time_s, wall_s,
/// real_time_factor, ns_per_particle_step, threads, seed, and the energy ledger at the first force
/// evaluation (energy_initial) and now (energy). Their balances differ by the energy the
/// integration created or lost (a few per cent of the work done for a sound step).
void addRunFigures(nlohmann::json& summary, const World& world, double wall_s, int threads, std::uint64_t seed);
/// particle_count (the blocks: free spheres and clumps, each one body), sphere_count (every
/// sphere, clump members included) and clump_count.
void addBodyCounts(nlohmann::json& summary, const World& world);
}  // namespace ice_ridge_dem

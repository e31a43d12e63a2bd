// ridge_dem bench: cost of the DEM step on a dense buoyant packing of polydisperse blocks.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "packing_io.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
namespace
{
/// A bounded count option: "--flag N" with N a whole decimal integer in [lo, hi].
struct CountOption
{
  const char* flag;
  long* value;
  long lo, hi;
  const char* why;  ///< the reason for the upper bound
};

/// Why `text` is not a valid value of `option` ("" when it is, then stored).
std::string parseCount(const CountOption& option, const std::string& text)
{
  long v = 0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, v);
  const std::string range = "[" + std::to_string(option.lo) + ", " + std::to_string(option.hi) + "]";
  if (text.empty() || r.ptr != end || r.ec == std::errc::invalid_argument)
    return "'" + text + "' is not a whole number; allowed: an integer in " + range;
  if (r.ec == std::errc::result_out_of_range || v < option.lo || v > option.hi)
    return text + " is outside the allowed range " + range + " (" + option.why + ")";
  *option.value = v;
  return "";
}
}  // namespace

int runBenchCommand(const std::vector<std::string>& args)
{
  long particles = 5000, steps = 2000, seed = 1, threads = 1;
  std::string packing_file, json_file;
  const std::vector<CountOption> options = {
    { "--particles", &particles, 1, limits::kMaxBenchParticles, "the bound of a punch keel without packing.max_blocks" },
    { "--steps", &steps, 1, limits::kMaxBenchSteps, "a billion steps of the default 5000 blocks take days" },
    { "--seed", &seed, 0, 2147483647L, "as run.seed" },
    { "--threads", &threads, 1, kMaxThreads, "the most threads a step may use, as run.threads" },
  };
  const auto bad = [](const std::string& what) {
    std::fprintf(stderr, "ridge_dem bench: %s\n", what.c_str());
    return kExitBadInput;
  };
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--packing" && k + 1 < args.size())
    {
      packing_file = args[++k];
      continue;
    }
    if (args[k] == "--json" && k + 1 < args.size())
    {
      json_file = args[++k];
      continue;
    }
    const auto option = std::find_if(options.begin(), options.end(),
                                      [&](const CountOption& o) { return args[k] == o.flag; });
    if (option == options.end() || k + 1 >= args.size())
      return bad("unknown or incomplete argument '" + args[k] +
                 "' (allowed: --particles N, --steps N, --seed N, --threads N; --packing FILE, --json FILE)");
    if (const std::string problem = parseCount(*option, args[++k]); !problem.empty())
      return bad(std::string(option->flag) + ": " + problem);
  }

  BuoyantPackingSpec spec;
  spec.count = static_cast<int>(particles);
  spec.seed = static_cast<std::uint64_t>(seed);
  spec.threads = static_cast<int>(threads);
  std::fprintf(stderr, "ridge_dem bench: packing %ld blocks (radius %.4f-%.4f m) in a %.0f m cylinder...\n", particles,
               spec.radius_min_m, spec.radius_max_m, spec.domain_radius_m);
  const auto pack_start = std::chrono::steady_clock::now();
  // --packing FILE reuses a packing saved by an earlier run (written when the file is absent).
  BuoyantPacking packing;
  std::ifstream cached(packing_file);
  if (!packing_file.empty() && cached)
  {
    try
    {
      packing.particles = readPackingCsv(packing_file);
    }
    catch (const std::runtime_error& e)
    {
      return bad(std::string("--packing: ") + e.what());
    }
    packing.settled = true;
  }
  else
  {
    packing = packUnderLid(spec);
    if (!packing_file.empty())
      writePackingCsv(packing_file, packing.particles);
  }
  const double pack_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pack_start).count();

  WorldSettings settings;
  settings.particle_material = spec.material;
  settings.water = spec.water;
  settings.time_step_s = recommendedTimeStepS(packing.particles, spec.material, 0.2);
  settings.threads = static_cast<int>(threads);
  const auto make_world = [&] {
    World world(settings);
    for (const WallSpec& wall : packingWalls(spec, spec.material))
      world.addWall(wall);
    for (const ParticleSpec& p : orderedAlongX(packing.particles))
      world.addParticle(p);
    for (int s = 0; s < 200; ++s)  // let the real stiffness take over from the soft packing
      world.step();
    return world;
  };
  const auto time_steps = [&](World& world) {
    const auto start = std::chrono::steady_clock::now();
    for (long s = 0; s < steps; ++s)
      world.step();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  World world = make_world();
  const std::uint64_t builds_before = world.neighborSearch().buildCount();
  const double wall_s = time_steps(world);

  // The same packing fully bonded: every pair closer than 2 cm, and the blocks to the lid and wall.
  World bonded = make_world();
  BondParams bond;
  const double bond_gap_m = 0.02;
  bonded.formBonds(bond, bond_gap_m);
  const double bonds = static_cast<double>(bonded.pairBonds().size());
  const double bonded_wall_s = time_steps(bonded);

  const double n = static_cast<double>(world.particles().size());
  const double ns_per_particle_step = 1e9 * wall_s / (n * static_cast<double>(steps));
  const ContactTable& contacts = world.contacts();
  const auto touching = [](const std::vector<std::uint8_t>& flags) {
    return static_cast<double>(std::count(flags.begin(), flags.end(), 1));
  };
  const double pair_contacts = touching(contacts.pairs.touching);
  const double contacts_per_particle = (2.0 * pair_contacts + touching(contacts.walls.touching)) / n;
  std::printf("particles               %zu\n", world.particles().size());
  std::printf("packing                 %.1f s wall, %.1f s simulated, %s\n", pack_s, packing.sim_time_s,
              packing.settled ? "settled" : "NOT settled (time limit)");
  std::printf("time step               %.4g s (0.2 Rayleigh)\n", settings.time_step_s);
  std::printf("steps timed             %ld\n", steps);
  std::printf("threads                 %ld\n", threads);
  std::printf("neighbour rebuilds      %llu\n",
              static_cast<unsigned long long>(world.neighborSearch().buildCount() - builds_before));
  std::printf("contacts per particle   %.2f (a pair contact counts for both, a wall contact once)\n",
              contacts_per_particle);
  std::printf("candidate pairs         %zu (%.0f touching)\n", contacts.pairs.size(), pair_contacts);
  std::printf("ns per particle-step    %.1f\n", ns_per_particle_step);
  std::printf("us per step             %.1f\n", 1e6 * wall_s / static_cast<double>(steps));
  std::printf("real-time factor        %.3f\n", static_cast<double>(steps) * settings.time_step_s / wall_s);
  std::printf("bonded: bonds           %.0f (%.2f per particle, gap %.3f m)\n", bonds, 2.0 * bonds / n, bond_gap_m);
  std::printf("bonded: ns per particle-step %.1f\n", 1e9 * bonded_wall_s / (n * static_cast<double>(steps)));
  if (bonds > 0.0)
    std::printf("bonded: ns per bond-step     %.1f (extra time over the unbonded run, per bond)\n",
                1e9 * (bonded_wall_s - wall_s) / (bonds * static_cast<double>(steps)));
  else
    std::printf("bonded: ns per bond-step     n/a (no pair closer than the bond gap: no bonds)\n");
  if (pair_contacts > 0.0)
    std::printf("unbonded: ns per touching contact-step %.1f (whole step time over pair contacts, an upper bound)\n",
                1e9 * wall_s / (pair_contacts * static_cast<double>(steps)));
  else
    std::printf("unbonded: ns per touching contact-step n/a (no touching pairs)\n");
  if (json_file.empty())
    return kExitOk;
  // The same figures for comparisons across commits (null where a figure has no meaning).
  nlohmann::json out;
  out["particles"] = world.particles().size();
  out["steps"] = steps;
  out["threads"] = threads;
  out["work_chunks"] = settings.work_chunks;
  out["time_step_s"] = settings.time_step_s;
  out["contacts_per_particle"] = contacts_per_particle;
  out["neighbour_rebuilds"] = world.neighborSearch().buildCount() - builds_before;
  out["ns_per_particle_step"] = ns_per_particle_step;
  out["us_per_step"] = 1e6 * wall_s / static_cast<double>(steps);
  out["real_time_factor"] = static_cast<double>(steps) * settings.time_step_s / wall_s;
  out["bonded_bonds"] = bonded.pairBonds().size();
  out["bonded_ns_per_particle_step"] = 1e9 * bonded_wall_s / (n * static_cast<double>(steps));
  out["bonded_ns_per_bond_step"] =
      bonds > 0.0 ? nlohmann::json(1e9 * (bonded_wall_s - wall_s) / (bonds * static_cast<double>(steps)))
                  : nlohmann::json(nullptr);
  out["packing_wall_s"] = pack_s;
  try
  {
    writeTextFile(json_file, out.dump(2) + "\n");
  }
  catch (const std::runtime_error& e)
  {
    std::fprintf(stderr, "ridge_dem bench: --json: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}
}  // namespace ice_ridge_dem

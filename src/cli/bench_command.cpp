// ridge_dem bench: cost of the DEM step on a dense buoyant packing of polydisperse blocks, at
// one or more thread counts, unbonded and fully bonded; optionally the scaling with the block
// count (with the memory per block) and the real-time factor of a punch config.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <malloc.h>
#include <unistd.h>

#include "cli_options.h"
#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/world.h"
#include "packing_io.h"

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

/// "1,2,all": thread counts in [1, kMaxThreads] ("all": this machine's processors), sorted and
/// without repeats; why not ("" when valid).
std::string parseThreadList(const std::string& text, std::vector<int>& threads)
{
  std::vector<int> out;
  std::stringstream items(text);
  std::string item;
  long value = 0;
  const CountOption one{ "--threads", &value, 1, kMaxThreads, "the most threads a step may use, as run.threads" };
  if (!text.empty() && text.back() == ',')  // getline yields no empty last item: "1," would pass as "1"
    return "'" + text + "' ends with a comma; allowed: a comma-separated list of integers in [1, " +
           std::to_string(kMaxThreads) + "] or 'all', such as 1,2,all";
  while (std::getline(items, item, ','))
  {
    if (item == "all")
      value = std::clamp<long>(sysconf(_SC_NPROCESSORS_ONLN), 1, kMaxThreads);
    else if (const std::string problem = parseCount(one, item); !problem.empty())
      return problem + "; or 'all', in a comma-separated list such as 1,2,all";
    out.push_back(static_cast<int>(value));
  }
  if (out.empty())
    return "'" + text + "' names no thread count; allowed: a comma-separated list of integers in [1, " +
           std::to_string(kMaxThreads) + "] or 'all', such as 1,2,all";
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  threads = out;
  return "";
}

/// Heap memory in use, bytes (glibc's mallinfo2: the arena's allocated bytes and the mmapped
/// blocks), so that a world's size is measured whatever memory earlier worlds freed for reuse.
double heapInUseBytes()
{
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks) + static_cast<double>(info.hblkhd);
}

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The bed of the benchmark: a packing under a lid, ready to be stepped.
struct Bed
{
  BuoyantPackingSpec spec;
  BuoyantPacking packing;
  double pack_wall_s = 0.0;
  WorldSettings settings;

  /// The bed as a world on `threads` threads (bonded: every pair closer than the bond gap and
  /// every block to the lid and wall), after 200 steps that let the real stiffness take over
  /// from the soft packing.
  World world(int threads, bool bonded) const
  {
    WorldSettings s = settings;
    s.threads = threads;
    World w(s);
    for (const WallSpec& wall : packingWalls(spec, spec.material))
      w.addWall(wall);
    for (const ParticleSpec& p : orderedInSlabs(packing.particles))
      w.addParticle(p);
    for (int k = 0; k < 200; ++k)
      w.step();
    if (bonded)
      w.formBonds(BondParams(), kBondGapM);
    return w;
  }
  static constexpr double kBondGapM = 0.02;
};

/// The blocks of the bed whose cylinder is 10 m in radius: a bed about 5.5 m thick, near the
/// paper keel's 4.6 m.
constexpr double kBaseBedBlocks = 5000.0, kBaseBedRadiusM = 10.0;

/// The bed's cylinder: 10 m up to 5000 blocks, and beyond that wider with the square root of the
/// count, so that every bed has that thickness and grows in area, as a keel under a wider
/// structure or a whole ridge section does (80 000 blocks stood 90 m deep in the 10 m cylinder).
double benchDomainRadiusM(long particles)
{
  return kBaseBedRadiusM * std::sqrt(std::max(1.0, static_cast<double>(particles) / kBaseBedBlocks));
}

Bed packBed(long particles, long seed, int threads, const std::string& packing_file)
{
  Bed bed;
  bed.spec.count = static_cast<int>(particles);
  bed.spec.domain_radius_m = benchDomainRadiusM(particles);
  bed.spec.seed = static_cast<std::uint64_t>(seed);
  bed.spec.threads = threads;
  const auto start = std::chrono::steady_clock::now();
  // --packing FILE reuses a packing saved by an earlier run (written when the file is absent).
  std::ifstream cached(packing_file);
  if (!packing_file.empty() && cached)
  {
    bed.packing.particles = readPackingCsv(packing_file);
    bed.packing.settled = true;
    std::fprintf(stderr, "ridge_dem bench: %zu blocks from %s\n", bed.packing.particles.size(), packing_file.c_str());
  }
  else
  {
    if (!packing_file.empty())
      checkWritable(packing_file);  // before the packing, not after it
    std::fprintf(stderr, "ridge_dem bench: packing %ld blocks (radius %.4f-%.4f m) in a %.0f m cylinder...\n",
                 particles, bed.spec.radius_min_m, bed.spec.radius_max_m, bed.spec.domain_radius_m);
    bed.packing = packUnderLid(bed.spec);
    if (!packing_file.empty())
      writePackingCsv(packing_file, bed.packing.particles);
  }
  bed.pack_wall_s = secondsSince(start);
  bed.settings.particle_material = bed.spec.material;
  bed.settings.water = bed.spec.water;
  bed.settings.time_step_s = recommendedTimeStepS(bed.packing.particles, bed.spec.material, 0.2);
  return bed;
}

/// The bonds' extra cost over the unbonded bed, ns per bond-step; -1 without bonds.
double nsPerBondStep(double bonded_s, double unbonded_s, std::size_t bonds, double steps)
{
  return bonds > 0 ? 1e9 * (bonded_s - unbonded_s) / (static_cast<double>(bonds) * steps) : -1.0;
}

/// The median of a case's timings (the mean of the middle two for an even count); values not empty.
double medianOf(std::vector<double> values)
{
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1)
    return upper;
  return 0.5 * (*std::max_element(values.begin(), values.begin() + mid) + upper);
}

double timeSteps(World& world, long steps)
{
  const auto start = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s)
    world.step();
  return secondsSince(start);
}

/// One thread count's figures on the bed, of the median timings.
struct ThreadRow
{
  int threads = 1;
  std::vector<double> unbonded_s, bonded_s;  ///< each round's timing
  double unbonded_ns = 0.0, bonded_ns = 0.0;  ///< per particle-step
  double bonded_ns_per_bond = 0.0;           ///< extra over unbonded, per bond-step; < 0: no bonds
  double us_per_step = 0.0, real_time_factor = 0.0;
};

/// One block count of the scaling row.
struct ScalingRow
{
  long particles = 0;
  double pack_wall_s = 0.0, ns_per_particle_step = 0.0, bytes_per_block = 0.0;
  bool settled = false;
  std::size_t bonds = 0;
  double bonded_ns_per_particle_step = 0.0, bonded_ns_per_bond_step = 0.0, bonded_bytes_per_block = 0.0;
};

/// The punch config's stepping on one thread count.
struct PunchRow
{
  int threads = 1;
  std::size_t steps = 0;
  std::vector<double> round_wall_s;  ///< each round's timing
  double wall_s = 0.0;               ///< the median of round_wall_s
  double sim_time_s = 0.0, peak_force_n = 0.0;
};

nlohmann::json orNull(double value, bool valid) { return valid ? nlohmann::json(value) : nlohmann::json(nullptr); }
}  // namespace

int runBenchCommand(const std::vector<std::string>& args)
{
  long particles = 5000, steps = 2000, seed = 1, scaling_max = 80000, repeats = 1;
  std::vector<int> thread_list;
  std::string packing_file, json_file, punch_file;
  bool scaling = false;
  double punch_displacement_m = 0.1;
  const std::vector<CountOption> options = {
    { "--particles", &particles, 1, limits::kMaxBenchParticles, "the bound of a punch keel without packing.max_blocks" },
    { "--steps", &steps, 1, limits::kMaxBenchSteps, "a billion steps of the default 5000 blocks take days" },
    { "--seed", &seed, 0, 2147483647L, "as run.seed" },
    { "--scaling-max", &scaling_max, 5000, limits::kMaxBenchParticles, "the largest bed of the scaling row" },
    { "--repeats", &repeats, 1, limits::kMaxBenchRepeats, "a hundred rounds of the default bench take about six minutes" },
  };
  const auto bad = [](const std::string& what) {
    std::fprintf(stderr, "ridge_dem bench: %s\n", what.c_str());
    return kExitBadInput;
  };
  const std::string allowed =
      "allowed: --particles N, --steps N, --seed N, --threads LIST, --packing FILE, --scaling, --scaling-max N, "
      "--punch CONFIG, --punch-displacement-m D, --repeats N, --json FILE";
  std::string threads_text = "1,2,all";
  if (const std::string twice = repeatedOptionError(args); !twice.empty())
    return bad(twice);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    const bool has_value = k + 1 < args.size();
    if (args[k] == "--scaling")
    {
      scaling = true;
      continue;
    }
    if (has_value && (args[k] == "--packing" || args[k] == "--json" || args[k] == "--punch" || args[k] == "--threads"))
    {
      if (args[k + 1].empty() && args[k] != "--threads")
        return bad(args[k] + ": needs a file name, found an empty string");
      (args[k] == "--packing" ? packing_file : args[k] == "--json" ? json_file : args[k] == "--punch" ? punch_file
                                                                                                      : threads_text) =
          args[k + 1];
      ++k;
      continue;
    }
    if (has_value && args[k] == "--punch-displacement-m")
    {
      const std::string& text = args[++k];
      char* end = nullptr;
      const double d = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !(d > 0.0 && d <= 1.0))
        return bad("--punch-displacement-m: '" + text + "' is not a number in (0, 1] m (a punch's final displacement)");
      punch_displacement_m = d;
      continue;
    }
    const auto option = std::find_if(options.begin(), options.end(),
                                     [&](const CountOption& o) { return args[k] == o.flag; });
    if (option == options.end() || !has_value)
      return bad("unknown or incomplete argument '" + args[k] + "' (" + allowed + ")");
    if (const std::string problem = parseCount(*option, args[++k]); !problem.empty())
      return bad(std::string(option->flag) + ": " + problem);
  }
  if (const std::string problem = parseThreadList(threads_text, thread_list); !problem.empty())
    return bad("--threads: " + problem);
  const auto given = [&](const char* option) { return std::find(args.begin(), args.end(), option) != args.end(); };
  if (punch_file.empty() && given("--punch-displacement-m"))
    return bad("--punch-displacement-m: applies only with --punch CONFIG (the punch row's displacement)");
  if (!scaling && given("--scaling-max"))
    return bad("--scaling-max: applies only with --scaling (the scaling row's largest bed)");
  const int most_threads = thread_list.back();
  PunchConfig punch_config;
  KeelFile punch_keel;
  if (!punch_file.empty())
  {
    try
    {
      punch_config = loadPunchFile(punch_file, { "run.final_displacement_m=" + std::to_string(punch_displacement_m) });
      punch_keel = readConfiguredKeel(punch_config, punch_file);
    }
    catch (const ConfigError& e)
    {
      return bad(std::string("--punch: ") + e.what());
    }
  }

  if (!json_file.empty())
  {
    try
    {
      checkWritable(json_file);  // before the benchmark, not after it
    }
    catch (const std::runtime_error& e)
    {
      std::fprintf(stderr, "ridge_dem bench: --json: %s\n", e.what());
      return kExitFailure;
    }
  }
  Bed bed;
  try
  {
    bed = packBed(particles, seed, most_threads, packing_file);
  }
  catch (const std::runtime_error& e)
  {
    return bad(std::string("--packing: ") + e.what());
  }
  const double n = static_cast<double>(bed.packing.particles.size());
  const double step_count = static_cast<double>(steps);

  // The thread rows: unbonded and bonded, each thread count in turn, in `repeats` rounds, so that
  // a machine whose speed drifts slows every thread count alike; each world is made anew, so that
  // every round times the same steps.
  std::vector<ThreadRow> rows(thread_list.size());
  std::size_t bond_count = 0, candidate_pairs = 0;
  double contacts_per_particle = 0.0, touching_pairs = 0.0;
  std::uint64_t rebuilds = 0;
  for (long round = 0; round < repeats; ++round)
    for (std::size_t t = 0; t < thread_list.size(); ++t)
    {
      ThreadRow& row = rows[t];
      row.threads = thread_list[t];
      World world = bed.world(row.threads, false);
      const std::uint64_t builds_before = world.neighborSearch().buildCount();
      row.unbonded_s.push_back(timeSteps(world, steps));
      World bonded = bed.world(row.threads, true);
      row.bonded_s.push_back(timeSteps(bonded, steps));
      bond_count = bonded.pairBonds().size();
      const ContactTable& contacts = world.contacts();
      const auto touching = [](const std::vector<std::uint8_t>& flags) {
        return static_cast<double>(std::count(flags.begin(), flags.end(), 1));
      };
      touching_pairs = touching(contacts.pairs.touching);
      contacts_per_particle = (2.0 * touching_pairs + touching(contacts.walls.touching)) / n;
      candidate_pairs = contacts.pairs.size();
      rebuilds = world.neighborSearch().buildCount() - builds_before;
    }
  for (ThreadRow& row : rows)
  {
    const double unbonded_s = medianOf(row.unbonded_s), bonded_s = medianOf(row.bonded_s);
    row.unbonded_ns = 1e9 * unbonded_s / (n * step_count);
    row.bonded_ns = 1e9 * bonded_s / (n * step_count);
    row.bonded_ns_per_bond = nsPerBondStep(bonded_s, unbonded_s, bond_count, step_count);
    row.us_per_step = 1e6 * unbonded_s / step_count;
    row.real_time_factor = step_count * bed.settings.time_step_s / unbonded_s;
  }

  // The scaling row: beds of 5000, 20 000, 80 000, 320 000 and 1 000 000 blocks up to
  // --scaling-max (all about 5.5 m thick, benchDomainRadiusM), on the most threads, each packed
  // anew; unbonded and fully bonded, with the heap each world takes per block.
  std::vector<ScalingRow> scaling_rows;
  if (scaling)
  {
    for (long count : { 5000L, 20000L, 80000L, 320000L, 1000000L })
    {
      if (count > scaling_max)
        break;
      ScalingRow row;
      row.particles = count;
      const Bed scaled = packBed(count, seed, most_threads, "");
      row.pack_wall_s = scaled.pack_wall_s;
      row.settled = scaled.packing.settled;
      const double n_blocks = static_cast<double>(count);
      double before = heapInUseBytes();
      double unbonded_s = 0.0;
      {
        World world = scaled.world(most_threads, false);
        row.bytes_per_block = (heapInUseBytes() - before) / n_blocks;
        unbonded_s = timeSteps(world, steps);
      }
      row.ns_per_particle_step = 1e9 * unbonded_s / (n_blocks * step_count);
      before = heapInUseBytes();
      World bonded = scaled.world(most_threads, true);
      row.bonded_bytes_per_block = (heapInUseBytes() - before) / n_blocks;
      row.bonds = bonded.pairBonds().size();
      const double bonded_s = timeSteps(bonded, steps);
      row.bonded_ns_per_particle_step = 1e9 * bonded_s / (n_blocks * step_count);
      row.bonded_ns_per_bond_step = nsPerBondStep(bonded_s, unbonded_s, row.bonds, step_count);
      scaling_rows.push_back(row);
    }
  }

  // The punch config's first punch_displacement_m, on one keel, at each thread count.
  std::vector<PunchRow> punch_rows;
  if (!punch_file.empty())
  {
    PunchSpec spec = punch_config.spec;
    std::fprintf(stderr, "ridge_dem bench: packing the keel of %s...\n", punch_file.c_str());
    const Keel keel = punch_keel.empty() ? packKeel(spec) : describeKeel(spec, punch_keel.blocks, punch_keel.slabs);
    punch_rows.resize(thread_list.size());
    for (long round = 0; round < repeats; ++round)
      for (std::size_t t = 0; t < thread_list.size(); ++t)
      {
        spec.threads = thread_list[t];
        DrivenRun run = makePunchRun(spec, keel);
        const std::uint64_t steps_before = run.world().stepCount();
        const double t0 = run.world().timeS();
        const auto start = std::chrono::steady_clock::now();
        while (!run.finished())
          run.step();
        PunchRow& row = punch_rows[t];
        row.threads = spec.threads;
        row.round_wall_s.push_back(secondsSince(start));
        row.sim_time_s = run.world().timeS() - t0;
        row.steps = static_cast<std::size_t>(run.world().stepCount() - steps_before);
        row.peak_force_n = run.peakForceN();
      }
    for (PunchRow& row : punch_rows)
      row.wall_s = medianOf(row.round_wall_s);
  }

  std::printf("particles               %.0f\n", n);
  std::printf("packing                 %.1f s wall, %.1f s simulated, %s\n", bed.pack_wall_s, bed.packing.sim_time_s,
              bed.packing.settled ? "settled" : "NOT settled (time limit)");
  std::printf("time step               %.4g s (0.2 Rayleigh)\n", bed.settings.time_step_s);
  std::printf("steps timed             %ld per case\n", steps);
  if (repeats > 1)
    std::printf("repeats                 %ld rounds over the thread counts; each figure is a median\n", repeats);
  std::printf("neighbour rebuilds      %llu\n", static_cast<unsigned long long>(rebuilds));
  std::printf("contacts per particle   %.2f (a pair contact counts for both, a wall contact once)\n",
              contacts_per_particle);
  std::printf("candidate pairs         %zu (%.0f touching)\n", candidate_pairs, touching_pairs);
  std::printf("bonded: bonds           %zu (%.2f per particle, gap %.3f m)\n", bond_count,
              2.0 * static_cast<double>(bond_count) / n, Bed::kBondGapM);
  std::printf("\nns per particle-step, by threads (speed-up against the first row):\n");
  std::printf("threads  unbonded  speed-up  bonded  speed-up  ns per bond-step  us per step  real-time factor\n");
  for (const ThreadRow& r : rows)
  {
    char per_bond[32] = "n/a";
    if (r.bonded_ns_per_bond >= 0.0)
      std::snprintf(per_bond, sizeof per_bond, "%.1f", r.bonded_ns_per_bond);
    std::printf("%7d  %8.1f  %7.2fx  %6.1f  %7.2fx  %16s  %11.1f  %16.3f\n", r.threads, r.unbonded_ns,
                rows.front().unbonded_ns / r.unbonded_ns, r.bonded_ns, rows.front().bonded_ns / r.bonded_ns, per_bond,
                r.us_per_step, r.real_time_factor);
  }
  if (!scaling_rows.empty())
  {
    std::printf("\nscaling, %d threads, beds about 5.5 m thick (O(N): ns per particle-step flat):\n", most_threads);
    std::printf("blocks   domain m  packing s  unbonded ns  against 5000  bytes per block  bonds     bonded ns  ns per "
                "bond-step  bonded bytes per block\n");
    for (const ScalingRow& r : scaling_rows)
      std::printf("%7ld  %8.1f  %9.1f%s  %11.1f  %11.2fx  %15.0f  %8zu  %9.1f  %17.1f  %22.0f\n", r.particles,
                  benchDomainRadiusM(r.particles), r.pack_wall_s, r.settled ? " " : "*", r.ns_per_particle_step,
                  r.ns_per_particle_step / scaling_rows.front().ns_per_particle_step, r.bytes_per_block, r.bonds,
                  r.bonded_ns_per_particle_step, r.bonded_ns_per_bond_step, r.bonded_bytes_per_block);
    if (std::any_of(scaling_rows.begin(), scaling_rows.end(), [](const ScalingRow& r) { return !r.settled; }))
      std::printf("(* not settled: the packing reached its time limit)\n");
  }
  if (!punch_rows.empty())
  {
    std::printf("\npunch %s, first %.3f m, one keel:\n", punch_file.c_str(), punch_displacement_m);
    std::printf("threads  steps  wall s  real-time factor  peak kN\n");
    for (const PunchRow& r : punch_rows)
      std::printf("%7d  %5zu  %6.2f  %16.3f  %7.1f\n", r.threads, r.steps, r.wall_s, r.sim_time_s / r.wall_s,
                  1e-3 * r.peak_force_n);
  }
  if (json_file.empty())
    return kExitOk;
  // The same figures for comparisons across commits (null where a figure has no meaning).
  nlohmann::json out;
  out["particles"] = bed.packing.particles.size();
  out["steps"] = steps;
  out["repeats"] = repeats;
  out["work_chunks"] = bed.settings.work_chunks;
  out["time_step_s"] = bed.settings.time_step_s;
  out["contacts_per_particle"] = contacts_per_particle;
  out["neighbour_rebuilds"] = rebuilds;
  out["bonded_bonds"] = bond_count;
  out["packing_wall_s"] = bed.pack_wall_s;
  for (const ThreadRow& r : rows)
    out["threads"].push_back({ { "threads", r.threads },
                               { "ns_per_particle_step", r.unbonded_ns },
                               { "bonded_ns_per_particle_step", r.bonded_ns },
                               { "bonded_ns_per_bond_step", orNull(r.bonded_ns_per_bond, r.bonded_ns_per_bond >= 0.0) },
                               { "us_per_step", r.us_per_step },
                               { "real_time_factor", r.real_time_factor },
                               { "unbonded_round_s", r.unbonded_s },
                               { "bonded_round_s", r.bonded_s } });
  for (const ScalingRow& r : scaling_rows)
    out["scaling"].push_back({ { "particles", r.particles },
                               { "domain_radius_m", benchDomainRadiusM(r.particles) },
                               { "packing_wall_s", r.pack_wall_s },
                               { "packing_settled", r.settled },
                               { "ns_per_particle_step", r.ns_per_particle_step },
                               { "bytes_per_block", r.bytes_per_block },
                               { "bonds", r.bonds },
                               { "bonded_ns_per_particle_step", r.bonded_ns_per_particle_step },
                               { "bonded_ns_per_bond_step", orNull(r.bonded_ns_per_bond_step, r.bonds > 0) },
                               { "bonded_bytes_per_block", r.bonded_bytes_per_block } });
  for (const PunchRow& r : punch_rows)
    out["punch"].push_back({ { "threads", r.threads },
                             { "config", punch_file },
                             { "displacement_m", punch_displacement_m },
                             { "steps", r.steps },
                             { "wall_s", r.wall_s },
                             { "round_wall_s", r.round_wall_s },
                             { "real_time_factor", r.sim_time_s / r.wall_s },
                             { "peak_force_n", r.peak_force_n } });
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

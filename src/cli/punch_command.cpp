// ridge_dem punch: the paper's punch-through test on a packed keel.
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "packing_io.h"
#include "plug_shear.h"
#include "process.h"
#include "progress.h"
#include "punch_snapshots.h"

namespace ice_ridge_dem
{
namespace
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

void writeForceCsv(const std::string& path, const std::vector<PunchSample>& history)
{
  OutputFile out(path);
  std::fputs("time_s,displacement_m,force_n,bonds_intact,bonds_softening,bonds_broken\n", out.get());
  for (const PunchSample& s : history)
    std::fprintf(out.get(), "%.9g,%.9g,%.9g,%zu,%zu,%zu\n", s.time_s, s.displacement_m, s.force_n, s.bonds.intact,
                 s.bonds.softening, s.bonds.broken);
}

/// force.png with gnuplot (Debian's gnuplot-nox): force against displacement, the peak marked,
/// broken bonds on the second axis. gnuplot runs in the output directory on a script that names
/// no path (it would expand backquotes in one). Returns false when gnuplot is not there.
bool plotForce(const std::string& dir, double peak_n, double at_m, const std::string& mode, std::size_t bonds)
{
  const std::string script = dir + "/force.gp";
  {
    OutputFile gp(script);
    std::fprintf(gp.get(),
                 "set terminal pngcairo size 1000,600 font ',11'\n"
                 "set output 'force.png'\n"
                 "set datafile separator ','\n"
                 "set key top right\n"
                 "set grid\n"
                 "set xlabel 'indenter displacement (m)'\n"
                 "set ylabel 'indenter force (kN)'\n"
                 "set y2label 'bonds broken'\n"
                 "set y2tics\n"
                 "set ytics nomirror\n"
                 "set title 'peak %.1f kN at %.3f m, %s breakage (%zu bonds formed)'\n"
                 "set label 1 sprintf('peak %.1f kN', %.6g) at %.6g,%.6g point pt 7 ps 1.5 offset 1,0.5\n"
                 "plot 'force.csv' skip 1 using 2:($3/1000) with lines lw 2 lc rgb '#1f77b4' title 'force', "
                 "'' skip 1 using 2:6 axes x1y2 with lines lw 1 lc rgb '#d62728' title 'bonds broken'\n",
                 peak_n / 1e3, at_m, mode.c_str(), bonds, peak_n / 1e3, peak_n / 1e3, at_m, peak_n / 1e3);
  }
  const bool plotted = runProgram({ "gnuplot", "force.gp" }, dir, true) == 0;
  std::filesystem::remove(script);
  return plotted;
}
}  // namespace

int runPunchCommand(const CommandLine& cmd)
{
  PunchConfig config;
  std::vector<ParticleSpec> loaded;
  try
  {
    config = loadPunchFile(cmd.input, cmd.overrides);
    if (!config.packing_file.empty())
    {
      try
      {
        loaded = readPackingCsv(config.packing_file);
      }
      catch (const std::runtime_error& e)
      {
        throw ConfigError(cmd.input, "packing.file", e.what());
      }
      if (const std::string problem = checkKeelBlocks(config.spec, loaded); !problem.empty())
        throw ConfigError(cmd.input, "packing.file", config.packing_file + ": " + problem);
    }
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem punch: %s\n", e.what());
    return kExitBadInput;
  }
  std::filesystem::create_directories(cmd.out_dir);
  const PunchSpec& spec = config.spec;

  const auto pack_start = std::chrono::steady_clock::now();
  Keel keel;
  if (loaded.empty())
  {
    std::fprintf(stderr, "ridge_dem punch: packing %d blocks by buoyancy under the layer (seed %llu)...\n",
                 keelBlockCount(spec), static_cast<unsigned long long>(spec.seed));
    keel = packKeel(spec);
  }
  else
  {
    keel = describeKeel(spec, loaded);
    keel.settled = true;
  }
  const double pack_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pack_start).count();
  writePackingCsv(cmd.out_dir + "/keel.csv", keel.blocks);
  std::fprintf(stderr, "ridge_dem punch: keel of %zu blocks, thickness %.2f m, porosity %.3f (%s, %.1f s)\n",
               keel.blocks.size(), keel.thickness_m, keel.porosity,
               loaded.empty() ? (keel.settled ? "packed" : "packed, NOT settled") : "loaded", pack_wall_s);

  PunchRun run(spec, keel);
  const double dt = run.world().timeStepS();
  Progress progress("ridge_dem punch");
  PunchSnapshots snapshots;
  nlohmann::json summary;
  summary["status"] = "ok";
  int exit_code = kExitOk;
  const auto start = std::chrono::steady_clock::now();
  char detail[160];
  try
  {
    while (!run.finished())
    {
      run.step();
      if (cmd.snapshots)
        snapshots.afterStep(run);
      std::snprintf(detail, sizeof detail, "d = %.3f m, F = %.1f kN, peak %.1f kN, bonds broken %zu",
                    run.displacementM(), run.forceN() / 1e3, run.peakForceN() / 1e3,
                    run.world().brokenBonds().size());
      progress.update(run.displacementM() / spec.final_displacement_m, detail);
    }
    run.world().checkEnergyNow();  // a run shorter than the guard's interval is checked too
  }
  catch (const InstabilityError& e)
  {
    std::fprintf(stderr, "ridge_dem punch: %s: stopped: %s\n", cmd.input.c_str(), e.what());
    summary["status"] = "unstable";
    summary["message"] = e.what();
    exit_code = kExitUnstable;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const World& world = run.world();
  const FailureMode mode = classifyFailure(run.history(), run.bondsFormed());
  const double particle_steps = static_cast<double>(world.stepCount()) * static_cast<double>(world.particles().size());

  writeForceCsv(cmd.out_dir + "/force.csv", run.history());
  if (cmd.snapshots)
    snapshots.write(cmd.out_dir, run);
  summary["peak_force_n"] = run.peakForceN();
  summary["displacement_at_peak_m"] = run.displacementAtPeakM();
  summary["failure_mode"] = failureModeName(mode);
  summary["particle_count"] = world.particles().size();
  summary["porosity"] = keel.porosity;
  summary["keel_thickness_m"] = keel.thickness_m;
  summary["keel_settled"] = keel.settled;
  summary["plug_shear_stress_pa"] = plugShearStressPa(run.peakForceN(), spec.geometry.indenter_diameter_m, keel.thickness_m);
  summary["packing_wall_s"] = pack_wall_s;
  summary["bond_count_initial"] = run.bondsFormed();
  summary["bonds_broken"] = world.brokenBonds().size();
  summary["time_step_s"] = dt;
  summary["steps"] = world.stepCount();
  summary["sim_time_s"] = world.timeS();
  summary["final_displacement_m"] = run.displacementM();
  summary["wall_s"] = wall_s;
  summary["real_time_factor"] = wall_s > 0.0 ? world.timeS() / wall_s : 0.0;
  summary["ns_per_particle_step"] = particle_steps > 0.0 ? 1e9 * wall_s / particle_steps : 0.0;
  summary["threads"] = spec.threads;
  summary["seed"] = spec.seed;
  summary["config"] = yamlToJson(punchConfigToYaml(config));
  // The ledger at the first force evaluation and now: their balances differ by the energy the
  // integration created or lost (a few per cent of the indenter's work for a sound step).
  if (world.initialEnergy())
    summary["energy_initial"] = energyJson(*world.initialEnergy());
  summary["energy"] = energyJson(world.energy());
  // Written whole, then renamed: a run killed while writing leaves no summary (a sweep redoes it).
  std::ofstream(cmd.out_dir + "/summary.json.partial") << summary.dump(2) << "\n";
  std::filesystem::rename(cmd.out_dir + "/summary.json.partial", cmd.out_dir + "/summary.json");
  if (!plotForce(cmd.out_dir, run.peakForceN(), run.displacementAtPeakM(), failureModeName(mode), run.bondsFormed()))
    std::fprintf(stderr, "ridge_dem punch: warning: gnuplot is missing, force.png not written\n");
  std::snprintf(detail, sizeof detail, "peak %.1f kN at %.3f m, %s breakage", run.peakForceN() / 1e3,
                run.displacementAtPeakM(), failureModeName(mode));
  progress.finish(detail);
  return exit_code;
}
}  // namespace ice_ridge_dem

// ridge_dem structure: the keel of the punch's generator against a vertical structure (issue 15).
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/structure_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/keel_load.h"
#include "packing_io.h"
#include "progress.h"
#include "run_job.h"
#include "run_summary.h"
#include "structure_plots.h"

namespace ice_ridge_dem
{
namespace
{
const char* const kCommand = "ridge_dem structure";

/// force.csv of a structure run: horizontal_force_n is the load against the travel (the run's
/// force), lateral_force_n and vertical_force_n the y and z of the blocks' load on the structure.
void writeStructureForceCsv(const std::string& path, const std::vector<DrivenSample>& history,
                            const DriveSettings& drive)
{
  OutputFile out(path);
  std::fprintf(out.get(),
               "time_s,displacement_m,horizontal_force_n,lateral_force_n,vertical_force_n,bonds_intact,"
               "bonds_softening,bonds_broken%s\n",
               driveColumnsHeader(drive).c_str());
  for (const DrivenSample& s : history)
    std::fprintf(out.get(), "%.9g,%.9g,%.9g,%.9g,%.9g,%zu,%zu,%zu%s\n", s.time_s, s.displacement_m, s.force_n,
                 s.load_n.y(), s.load_n.z(), s.bonds.intact, s.bonds.softening, s.bonds.broken,
                 driveColumns(drive, s).c_str());
  out.close();
}

/// The design code's keel load for this keel and structure, with its inputs for the summary.
nlohmann::json isoReference(const StructureConfig& config, const Keel& keel, const World& world, KeelLoad& load)
{
  const PunchSpec& k = config.spec.keel;
  KeelLoadInputs in;
  in.keel_thickness_m = keel.thickness_m;
  in.width_m = config.spec.diameter_m;
  in.cohesion_pa = config.iso_cohesion_pa;
  in.friction_angle_deg = config.iso_friction_angle_deg;
  in.porosity = keel.porosity;
  in.water_density_kgpm3 = k.water.density_kgpm3;
  in.ice_density_kgpm3 = k.material.density_kgpm3;
  in.gravity_mps2 = world.settings().gravity_mps2.norm();
  load = dolgopolovKeelLoad(in);
  return { { "formula", "F = mu h_k w (h_k mu gamma_e / 2 + 2 c) (1 + h_k / (6 w)), mu = tan(45 deg + phi / 2), "
                        "gamma_e = (1 - e)(rho_w - rho_i) g (Dolgopolov et al. 1975)" },
           { "keel_load_n", load.load_n },
           { "cohesion_pa", in.cohesion_pa },
           { "cohesion_source", "iso19906.cohesion_pa: a punch run's plug_shear_stress_pa (same keel and bonds)" },
           { "friction_angle_deg", in.friction_angle_deg },
           { "friction_source", "iso19906.friction_angle_deg (default atan(material.friction), the blocks' sliding "
                                "friction taken for the rubble's internal friction)" },
           { "passive_factor", load.passive_factor },
           { "effective_buoyancy_npm3", load.effective_buoyancy_npm3 },
           { "keel_thickness_m", in.keel_thickness_m },
           { "width_m", in.width_m },
           { "porosity", in.porosity } };
}
}  // namespace

int runStructureCommand(const CommandLine& cmd)
{
  RunJob job;
  job.input = cmd.input;
  job.out_dir = cmd.out_dir;
  job.snapshots = true;  // the bond pictures are drawn from the peak's snapshot
  job.vtk = cmd.vtk;
  job.checkpoint_interval_s = cmd.checkpoint_interval_s;
  KeelFile loaded;
  try
  {
    StructureConfig config = loadStructureFile(cmd.input, cmd.overrides);
    loaded = readConfiguredKeel(config.spec.keel, config.packing_file, cmd.input);
    job.config = RunConfig(std::move(config));
    checkReplayable(job.config, cmd.input);
    checkKeelFitsMemory(job.config, loaded, cmd.input);
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "%s: %s\n", kCommand, e.what());
    return kExitBadInput;
  }
  OutputSet outputs(cmd.out_dir, runOutputNames(Scenario::Structure), std::string(kCommand) + " " + cmd.input);
  prepareKeel(job, loaded, kCommand);
  DrivenRun run = job.config.makeRun(job.keel);
  std::fprintf(stderr, "%s: %zu blocks cut away for the structure, %zu bonds\n", kCommand, run.blocksRemoved(),
               run.bondsFormed());
  PunchSnapshots snapshots;
  return finishRun(job, run, snapshots, outputs, kCommand);
}

std::string writeStructureOutputs(const RunJob& job, const DrivenRun& run, OutputSet& outputs, nlohmann::json& summary,
                                  const char* command)
{
  const StructureConfig& config = *job.config.structure();
  const StructureSpec& spec = config.spec;
  const PunchSpec& k = spec.keel;
  const World& world = run.world();
  KeelLoad iso;
  summary["iso19906"] = isoReference(config, job.keel, world, iso);
  summary["peak_horizontal_force_n"] = run.peakForceN();
  summary["displacement_at_peak_m"] = run.displacementAtPeakM();
  summary["mean_horizontal_force_n"] = run.meanForceN();
  summary["steady_from_m"] = spec.steady_from_m;
  summary["steady_steps"] = run.steadySteps();
  summary["iso19906_keel_load_n"] = iso.load_n;
  summary["peak_to_iso19906"] = iso.load_n > 0.0 ? run.peakForceN() / iso.load_n : 0.0;
  summary["mean_to_iso19906"] = iso.load_n > 0.0 ? run.meanForceN() / iso.load_n : 0.0;
  summary["blocks_removed_for_structure"] = run.blocksRemoved();

  const std::string force_csv = outputs.stagedPath("force.csv");
  writeStructureForceCsv(force_csv, run.history(), k.drive);
  writeTextFile(outputs.stagedPath("summary.json"), summary.dump(2) + "\n");
  StructurePlotInfo info;
  info.peak_n = run.peakForceN();
  info.displacement_at_peak_m = run.displacementAtPeakM();
  info.mean_n = run.meanForceN();
  info.steady_from_m = spec.steady_from_m;
  info.iso_n = iso.load_n;
  info.diameter_m = spec.diameter_m;
  info.start_x_m = spec.start_x_m;
  info.velocity_mps = spec.velocity_mps;
  info.layer_underside_z_m = layerUndersideZM(k);
  info.structure_bottom_z_m = structureBottomZM(spec);
  info.layer_top_z_m = layerFreeboardM(k);
  if (const std::string problem = plotStructureForce(force_csv, outputs.stagedPath("force.png"), info);
      !problem.empty())
    std::fprintf(stderr, "%s: warning: force.png not written: %s\n", command, problem.c_str());
  if (const std::string problem = plotStructureBonds(
          outputs.stagedPath("snapshot_peak_bonds.csv"), outputs.stagedPath("snapshot_peak_particles.csv"),
          outputs.stagedPath("particle_properties.csv"), outputs.stagedPath("bonds_plan.png"),
          outputs.stagedPath("bonds_side.png"), info);
      !problem.empty())
    std::fprintf(stderr, "%s: warning: bonds_plan.png and bonds_side.png not written: %s\n", command,
                 problem.c_str());
  char detail[160];
  std::snprintf(detail, sizeof detail, "peak %.1f kN at %.3f m, steady mean %.1f kN, ISO 19906 %.1f kN",
                run.peakForceN() / 1e3, run.displacementAtPeakM(), run.meanForceN() / 1e3, iso.load_n / 1e3);
  return detail;
}
}  // namespace ice_ridge_dem

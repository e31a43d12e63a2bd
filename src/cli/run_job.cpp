// The run loop of ridge_dem punch, structure and resume: checkpoints, progress, and the outputs
// every driven run has; the scenarios' own outputs are in punch_command.cpp and
// structure_command.cpp.
#include "run_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include <unistd.h>

#include "commands.h"
#include "csv_writers.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/sphere.h"
#include "packing_io.h"
#include "progress.h"
#include "run_summary.h"
#include "vtk_output.h"

namespace ice_ridge_dem
{
std::vector<std::string> runOutputNames(Scenario scenario)
{
  std::vector<std::string> names{ "keel.csv", "slabs.csv", "force.csv", "summary.json", "force.png", "snapshot_peak_bonds.csv",
                                  "snapshot_peak_particles.csv", "snapshot_end_bonds.csv",
                                  "snapshot_end_particles.csv", "particle_properties.csv", "vtk" };
  if (scenario == Scenario::Structure)
    names.insert(names.begin() + 5, { "bonds_plan.png", "bonds_side.png" });
  return names;
}

std::string driveColumnsHeader(const DriveSettings& drive)
{
  switch (drive.mode)
  {
    case DriveMode::Schedule:
      return "";
    case DriveMode::Command:
      return ",velocity_mps";
    case DriveMode::Compliant:
      return ",velocity_mps,relative_displacement_m,relative_velocity_mps";
  }
  return "";
}

std::string driveColumns(const DriveSettings& drive, const DrivenSample& s)
{
  char text[96];
  if (drive.mode == DriveMode::Command)
    std::snprintf(text, sizeof text, ",%.9g", s.velocity_mps);
  else if (drive.mode == DriveMode::Compliant)
    std::snprintf(text, sizeof text, ",%.9g,%.9g,%.9g", s.velocity_mps, s.relative_displacement_m,
                  s.relative_velocity_mps);
  else
    text[0] = '\0';
  return text;
}

nlohmann::json driveSummary(const DrivenRun& run)
{
  const DriveMotion& drive = run.drive();
  const DriveSettings& d = drive.settings();
  nlohmann::json out;
  out["mode"] = driveModeName(d.mode);
  if (drive.takesCommands())
  {
    out["commands_taken"] = drive.commandsTaken().size();
    out["command_timeout_s"] = d.command_timeout_s;
  }
  if (d.mode == DriveMode::Compliant)
  {
    const double omega_radps = naturalAngularFrequencyRadps(d);
    out["support"] = supportDriveName(d.support);
    out["natural_frequency_hz"] = omega_radps / (2.0 * kPi);
    out["damping_coefficient_nspm"] = dampingCoefficientNspm(d);
    out["support_displacement_m"] = drive.supportDisplacementM();
    out["relative_displacement_m"] = drive.bodyDisplacementM() - drive.supportDisplacementM();
    double largest_m = 0.0;
    for (const DrivenSample& s : run.history())
      largest_m = std::max(largest_m, std::abs(s.relative_displacement_m));
    out["max_relative_displacement_m"] = largest_m;
    const DriveEnergy& e = drive.energy();
    out["energy"] = { { "kinetic_j", e.kinetic_j },
                      { "spring_j", e.spring_j },
                      { "damping_dissipated_j", e.damping_dissipated_j },
                      { "load_work_j", e.load_work_j },
                      { "support_work_j", e.support_work_j },
                      { "balance_j", e.balanceJ() } };
  }
  return out;
}

void checkReplayable(const DriveSettings& drive, const std::string& command_file, const std::string& input)
{
  const bool commanded = takesCommands(drive);
  if (commanded && command_file.empty())
    throw ConfigError(input, "drive.command_file",
                      "missing: ridge_dem replays the commands of this file (time_s,velocity_mps); commands over ROS "
                      "are the node's (ridge_sim_node, ~drive/command)");
  if (commanded && drive.replay.empty())
    throw ConfigError(input, "drive.command_file", command_file + " holds no commands");
}

void checkReplayable(const RunConfig& config, const std::string& input)
{
  checkReplayable(config.keel().drive, config.commandFile(), input);
}

void checkKeelFitsMemory(const RunConfig& config, const KeelFile& loaded, const std::string& input)
{
  if (!loaded.empty())
    return;  // read already, within the file's size bound
  const PunchSpec& spec = config.keel();
  const double spheres =
      static_cast<double>(keelBlockCount(spec)) * (spec.slab_blocks ? spec.slab_blocks->membersPerSlab() : 1.0);
  const long pages = sysconf(_SC_PHYS_PAGES), page_bytes = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_bytes <= 0)
    return;  // the machine does not say
  const double gib = 1024.0 * 1024.0 * 1024.0;
  const double need_gib = spheres * kPackingBytesPerSphere / gib;
  const double have_gib = static_cast<double>(pages) * static_cast<double>(page_bytes) / gib;
  if (need_gib <= have_gib)
    return;
  std::ostringstream what;
  what << "a keel of about " << spheres << " spheres needs about " << need_gib << " GiB to pack ("
       << kPackingBytesPerSphere << " bytes a sphere), more than the " << have_gib
       << " GiB of this machine's memory: make the domain or the keel smaller, or its blocks larger";
  throw ConfigError(input, "geometry.keel", what.str());
}

void prepareKeel(RunJob& job, const KeelFile& loaded, const char* command)
{
  const PunchSpec& spec = job.config.keel();
  const auto pack_start = std::chrono::steady_clock::now();
  if (loaded.empty())
  {
    std::fprintf(stderr, "%s: packing %d %s by buoyancy under the layer (seed %llu)...\n", command,
                 keelBlockCount(spec), spec.slab_blocks ? "slab blocks" : "blocks",
                 static_cast<unsigned long long>(spec.seed));
    job.keel = packKeel(spec);
  }
  else
  {
    job.keel = describeKeel(spec, loaded.blocks, loaded.slabs);
    job.keel.settled = true;
    job.keel_loaded = true;
  }
  job.packing_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pack_start).count();
  std::fprintf(stderr, "%s: keel of %zu blocks%s, thickness %.2f m, porosity %.3f (%s, %.1f s)\n", command,
               job.keel.blockCount(),
               job.keel.slabs.empty() ? "" : (" (slabs of " + std::to_string(job.keel.sphereCount()) + " spheres)").c_str(),
               job.keel.thickness_m, job.keel.porosity,
               loaded.empty() ? (job.keel.settled ? "packed" : "packed, NOT settled") : "loaded", job.packing_wall_s);
}

int finishRun(RunJob& job, DrivenRun& run, PunchSnapshots& snapshots, OutputSet& outputs, const char* command)
{
  const PunchSpec& spec = job.config.keel();
  if (job.keel.slabs.empty())
    writePackingCsv(outputs.stagedPath("keel.csv"), job.keel.blocks);
  else
    writeSlabsCsv(outputs.stagedPath("slabs.csv"), job.keel.slabs);
  Progress progress(command);
  nlohmann::json summary;
  summary["status"] = "ok";
  int exit_code = kExitOk;
  const auto start = std::chrono::steady_clock::now();
  const auto wallS = [&] {
    return job.run_wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // A checkpoint at once when the run is new (the packing is saved), then every interval of wall time.
  const std::string checkpoint = checkpointPath(job.out_dir);
  auto last_checkpoint = start;
  // A checkpoint that cannot be written (a full disk) does not stop the run: the previous one
  // stays in place, and the run goes on to write its outputs.
  const auto saveCheckpoint = [&] {
    const double before = job.run_wall_s;
    job.run_wall_s = wallS();
    try
    {
      writeCheckpointFile(checkpoint, runCheckpointPayload(job, run, snapshots));
    }
    catch (const std::runtime_error& e)  // it removed its partial file
    {
      std::fprintf(stderr, "%s: warning: checkpoint not written: %s\n", command, e.what());
    }
    job.run_wall_s = before;
    last_checkpoint = std::chrono::steady_clock::now();
  };
  if (job.checkpoint_interval_s > 0.0 && run.world().stepCount() == 0)
    saveCheckpoint();
  // The ParaView series: every output sample; a resumed run's earlier samples are on disk from
  // the process before (in the staged directory), the later ones are written again.
  std::unique_ptr<VtkSeries> vtk;
  const bool fresh = run.world().stepCount() == 0;
  std::size_t vtk_written = fresh ? 0 : run.history().size();
  if (job.vtk)
  {
    vtk = std::make_unique<VtkSeries>(outputs.stagedPath("vtk"));
    if (fresh)
      vtk->clear();
  }
  const auto writeVtk = [&] {
    for (; vtk && vtk_written < run.history().size(); ++vtk_written)
      vtk->write(vtk_written, run.world());
  };
  writeVtk();
  // How far the run is: its travel, or for a replay, which may hold the body still or move it back,
  // the run time towards the end of the file's commands (its last time_s plus the watchdog's
  // timeout), whichever is further.
  const double travel_m = run.drive().travelM();
  const DriveSettings& drive = run.drive().settings();
  const double replay_end_s = drive.replay.empty() ? 0.0 : drive.replay.back().time_s + drive.command_timeout_s;
  const auto doneFraction = [&] {
    double done = run.drive().travelledM() / travel_m;
    if (replay_end_s > 0.0)
      done = std::max(done, run.world().timeS() / replay_end_s);
    return std::clamp(done, 0.0, 1.0);
  };
  try
  {
    while (!run.finished())
    {
      run.step();
      writeVtk();
      if (job.snapshots)
        snapshots.afterStep(run);
      progress.update(doneFraction(), [&] {
        char detail[160];
        std::snprintf(detail, sizeof detail, "d = %.3f m, F = %.1f kN, peak %.1f kN, bonds broken %zu",
                      run.displacementM(), run.forceN() / 1e3, run.peakForceN() / 1e3,
                      run.world().brokenBonds().size());
        return std::string(detail);
      });
      if (job.checkpoint_interval_s > 0.0 && !run.finished() &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
              job.checkpoint_interval_s)
        saveCheckpoint();
    }
    run.world().checkEnergyNow();  // a run shorter than the guard's interval is checked too
  }
  catch (const InstabilityError& e)
  {
    std::fprintf(stderr, "%s: %s: stopped: %s\n", command, job.input.c_str(), e.what());
    summary["status"] = "unstable";
    summary["message"] = e.what();
    exit_code = kExitUnstable;
  }
  const double wall_s = wallS();
  const World& world = run.world();
  if (job.snapshots)
    snapshots.write(outputs, run.world());
  if (vtk)
  {
    std::vector<double> times_s;
    for (const DrivenSample& s : run.history())
      times_s.push_back(s.time_s);
    if (const std::size_t missing = vtk->writeCollection(times_s))
      std::fprintf(stderr, "%s: warning: %zu samples of the VTK series are missing from %s (a resumed run whose "
                   "earlier files were removed); vtk/run.pvd lists the others\n", command, missing,
                   vtk->directory().c_str());
  }
  addBodyCounts(summary, world);
  summary["porosity"] = job.keel.porosity;
  summary["keel_thickness_m"] = job.keel.thickness_m;
  summary["keel_settled"] = job.keel.settled;
  summary["packing_wall_s"] = job.packing_wall_s;
  summary["bond_count_initial"] = run.bondsFormed();
  summary["bonds_broken"] = world.brokenBonds().size();
  summary["final_displacement_m"] = run.displacementM();
  summary["drive"] = driveSummary(run);
  summary["config"] = yamlToJson(job.config.toYaml());
  addRunFigures(summary, world, wall_s, spec.threads, spec.seed);
  const std::string result = job.config.scenario() == Scenario::Structure
                                 ? writeStructureOutputs(job, run, outputs, summary, command)
                                 : writePunchOutputs(job, run, outputs, summary, command);
  outputs.commit();
  // The run has ended and DIR holds its outputs: a checkpoint left there (this run's, or an
  // older run's) must not be resumed over them.
  std::remove(checkpoint.c_str());
  std::remove((checkpoint + ".partial").c_str());
  progress.finish(result);
  return exit_code;
}
}  // namespace ice_ridge_dem

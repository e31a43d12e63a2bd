#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "csv_writers.h"
#include "run_summary.h"
#include "ice_ridge_dem/config/scene_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "progress.h"
#include "vtk_output.h"

namespace ice_ridge_dem
{

int runSceneCommand(const CommandLine& cmd)
{
  SceneConfig scene;
  std::optional<World> built;
  std::string warning;
  try
  {
    scene = loadSceneFile(cmd.input, cmd.overrides);
    built.emplace(buildWorld(scene, &warning));
  }
  catch (const ConfigError& e)
  {
    std::fprintf(stderr, "ridge_dem scene: %s\n", e.what());
    return kExitBadInput;
  }
  if (!warning.empty())
    std::fprintf(stderr, "ridge_dem scene: %s: %s\n", cmd.input.c_str(), warning.c_str());
  World& world = *built;
  const double dt = world.timeStepS();
  // Both counts are bounded: loadSceneFile and buildWorld refuse more than limits::kMaxRunSteps.
  const auto total_steps = static_cast<std::uint64_t>(std::ceil(scene.duration_s / dt - 1e-9));
  const auto output_every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(std::min(scene.output_interval_s / dt, static_cast<double>(total_steps)))));

  OutputSet outputs(cmd.out_dir, { "particle_properties.csv", "particles.csv", "walls.csv", "energy.csv",
                                   "bonds.csv", "clumps.csv", "summary.json", "vtk" },
                    "ridge_dem scene " + cmd.input);
  OutputFile properties_csv(outputs.stagedPath("particle_properties.csv"));
  writeParticleProperties(properties_csv.get(), world);
  properties_csv.close();
  OutputFile particles_csv(outputs.stagedPath("particles.csv"));
  OutputFile walls_csv(outputs.stagedPath("walls.csv"));
  OutputFile energy_csv(outputs.stagedPath("energy.csv"));
  OutputFile bonds_csv(outputs.stagedPath("bonds.csv"));
  writeBondsHeader(bonds_csv.get());
  writeParticlesHeader(particles_csv.get());
  writeWallsHeader(walls_csv.get());
  writeEnergyHeader(energy_csv.get());
  // clumps.csv only in a scene with clumps (an older one is removed by commit otherwise).
  std::unique_ptr<OutputFile> clumps_csv;
  if (!world.clumps().empty())
  {
    clumps_csv = std::make_unique<OutputFile>(outputs.stagedPath("clumps.csv"));
    writeClumpsHeader(clumps_csv->get());
  }
  // The ledger of the last output: after an instability, the last state that was good (the
  // summary then holds no NaN).
  EnergyReport last_output_energy = world.energy();
  double last_output_time_s = world.timeS();
  std::unique_ptr<VtkSeries> vtk;
  if (cmd.vtk)
  {
    vtk = std::make_unique<VtkSeries>(outputs.stagedPath("vtk"));
    vtk->clear();
  }
  std::vector<double> vtk_times_s;
  const auto write_outputs = [&] {
    if (vtk)
    {
      vtk->write(vtk_times_s.size(), world);
      vtk_times_s.push_back(world.timeS());
    }
    writeParticlesRows(particles_csv.get(), world);
    writeWallsRows(walls_csv.get(), world);
    writeEnergyRow(energy_csv.get(), world);
    writeBondsRows(bonds_csv.get(), world);
    if (clumps_csv)
      writeClumpsRows(clumps_csv->get(), world);
    last_output_energy = world.energy();
    last_output_time_s = world.timeS();
  };

  nlohmann::json summary;
  summary["status"] = "ok";
  Progress progress("ridge_dem scene");
  const auto start = std::chrono::steady_clock::now();
  int exit_code = kExitOk;
  try
  {
    world.step();  // computes the t = 0 forces too; the first row is written after it
    write_outputs();
    for (std::uint64_t s = 1; s < total_steps; ++s)
    {
      world.step();
      if (world.stepCount() % output_every == 0)
        write_outputs();
      progress.update(static_cast<double>(s) / total_steps,
                      [&] { return "t = " + std::to_string(world.timeS()) + " s"; });
    }
    if (world.stepCount() % output_every != 0)
      write_outputs();  // the final state is always in the outputs
    world.checkEnergyNow();  // a run shorter than the guard's interval is checked too
  }
  catch (const InstabilityError& e)
  {
    std::fprintf(stderr, "ridge_dem scene: %s: stopped: %s\n", cmd.input.c_str(), e.what());
    summary["status"] = "unstable";
    summary["message"] = e.what();
    exit_code = kExitUnstable;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double particle_steps = static_cast<double>(world.stepCount()) * world.particles().size();

  summary["steps"] = world.stepCount();
  summary["time_step_s"] = dt;
  summary["time_step_explicit"] = scene.time_step_explicit;
  summary["sim_time_s"] = world.timeS();
  summary["wall_s"] = wall_s;
  summary["real_time_factor"] = wall_s > 0.0 ? world.timeS() / wall_s : 0.0;
  summary["ns_per_particle_step"] = particle_steps > 0.0 ? 1e9 * wall_s / particle_steps : 0.0;
  addBodyCounts(summary, world);
  summary["wall_count"] = world.walls().size();
  const std::size_t bonds_initial = world.pairBonds().size() + world.wallBonds().size() + world.brokenBonds().size();
  const BondCounts bonds = world.bondCounts();
  summary["bond_count"] = bonds_initial;
  summary["bonds_intact"] = bonds.intact;
  summary["bonds_softening"] = bonds.softening;
  summary["bonds_broken"] = bonds.broken;
  summary["bond_stable_time_step_s"] = std::isfinite(world.bondStableTimeStepS()) ? world.bondStableTimeStepS() : 0.0;
  summary["contacts_touching"] = world.touchingContactCount();
  summary["neighbor_builds"] = world.neighborSearch().buildCount();
  summary["energy"] = energyJson(last_output_energy);
  summary["energy_time_s"] = last_output_time_s;
  for (OutputFile* csv : { &particles_csv, &walls_csv, &energy_csv, &bonds_csv })
    csv->close();
  if (clumps_csv)
    clumps_csv->close();
  if (vtk)
    vtk->writeCollection(vtk_times_s);
  writeTextFile(outputs.stagedPath("summary.json"), summary.dump(2) + "\n");
  outputs.commit();
  progress.finish(std::to_string(world.stepCount()) + " steps");
  return exit_code;
}
}  // namespace ice_ridge_dem

#include "punch_snapshots.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "csv_writers.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
namespace
{
/// What a CSV writer prints, as a string (held until the run's end).
std::string capture(void (*header)(std::FILE*), void (*rows)(std::FILE*, const World&), const World& world)
{
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  if (!memory)
    throw std::runtime_error("out of memory for a bond snapshot");
  header(memory);
  rows(memory, world);
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

void writeText(const std::string& path, const std::string& text)
{
  OutputFile out(path);
  std::fwrite(text.data(), 1, text.size(), out.get());
}
}  // namespace

void PunchSnapshots::afterStep(const DrivenRun& run)
{
  afterStep(run.history().size(), run.history().back().force_n, run.world());
}

void PunchSnapshots::afterStep(std::size_t samples, double last_force_n, const World& world)
{
  if (samples == samples_seen_)
    return;
  samples_seen_ = samples;
  if (!peak_bonds_.empty() && last_force_n <= peak_force_n_)
    return;
  peak_force_n_ = last_force_n;
  peak_bonds_ = capture(writeBondsHeader, writeBondsRows, world);
  peak_particles_ = capture(writeParticlesHeader, writeParticlesRows, world);
}

void PunchSnapshots::write(OutputSet& outputs, const World& world) const
{
  writeText(outputs.stagedPath("snapshot_peak_bonds.csv"), peak_bonds_);
  writeText(outputs.stagedPath("snapshot_peak_particles.csv"), peak_particles_);
  writeText(outputs.stagedPath("snapshot_end_bonds.csv"), capture(writeBondsHeader, writeBondsRows, world));
  writeText(outputs.stagedPath("snapshot_end_particles.csv"), capture(writeParticlesHeader, writeParticlesRows, world));
  OutputFile properties(outputs.stagedPath("particle_properties.csv"));
  writeParticleProperties(properties.get(), world);
  properties.close();
}

void PunchSnapshots::saveState(StateWriter& out) const
{
  out.u64(samples_seen_);
  out.f64(peak_force_n_);
  out.text(peak_bonds_);
  out.text(peak_particles_);
}

void PunchSnapshots::loadState(StateReader& in)
{
  samples_seen_ = in.u64("the snapshots");
  peak_force_n_ = in.f64("the snapshots");
  peak_bonds_ = in.text("the snapshots");
  peak_particles_ = in.text("the snapshots");
}
}  // namespace ice_ridge_dem

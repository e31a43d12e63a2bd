#pragma once

#include <string>

#include "ice_ridge_dem/engine/driven_run.h"

namespace ice_ridge_dem
{
class OutputSet;
/// Snapshots of a driven run: of a punch run for the paper's Figure 2 (`ridge_dem punch --snapshots`), and of a
/// structure run for its bond pictures: every bond's state and every block's position at the
/// output sample of the highest force (the peak to within one output interval) and at the end of
/// the run, in bonds.csv and particles.csv columns, plus particle_properties.csv (radii). Reads
/// only the World's public state.
class PunchSnapshots
{
public:
  /// After each step: keeps the state when a new sample holds the highest force so far.
  void afterStep(const DrivenRun& run);
  /// The same for any run: `samples` is its number of samples so far, `last_force_n` the force
  /// of the last one.
  void afterStep(std::size_t samples, double last_force_n, const World& world);
  /// Writes snapshot_peak_bonds.csv, snapshot_peak_particles.csv, snapshot_end_bonds.csv,
  /// snapshot_end_particles.csv and particle_properties.csv as staged outputs of the run
  /// (committed with the others).
  void write(OutputSet& outputs, const World& world) const;
  /// The snapshot of the peak so far, for a checkpoint.
  void saveState(StateWriter& out) const;
  void loadState(StateReader& in);

private:
  std::size_t samples_seen_ = 0;
  double peak_force_n_ = 0.0;
  std::string peak_bonds_, peak_particles_;
};
}  // namespace ice_ridge_dem

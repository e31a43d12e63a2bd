#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/drive.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// The direction a driven body travels in: `sign` times the unit vector of world axis
/// `component` (0 x, 1 y, 2 z). The punch's indenter travels down (2, -1), the structure along
/// +x (0, +1). Displacements and loads along it are sign times the world component, exactly.
struct DriveAxis
{
  int component = 2;
  double sign = -1.0;

  double along(const Vec3& v) const { return sign * v[component]; }
  Vec3 vector(double value) const
  {
    Vec3 v = Vec3::Zero();
    v[component] = sign * value;
    return v;
  }
};

/// One sample of a driven run's history (a row of force.csv).
struct DrivenSample
{
  double time_s = 0.0;
  double displacement_m = 0.0;  ///< of the body along its axis
  /// The load of the blocks on the body against its travel (the punch's force, up positive; the
  /// structure's horizontal force against +x).
  double force_n = 0.0;
  Vec3 load_n = Vec3::Zero();   ///< the resultant force of the blocks on the body (contacts and bonds)
  double velocity_mps = 0.0;    ///< of the body along its axis (over the step just taken)
  double relative_displacement_m = 0.0;  ///< compliant: the body from its support (spring stretch)
  double relative_velocity_mps = 0.0;    ///< compliant: the body's velocity relative to its support
  /// The largest force_n of every step since the previous sample, this one's included: sampling
  /// never hides the peak (the node's peak_force_n).
  double peak_since_last_n = 0.0;
  BondCounts bonds;
};

/// How a scenario's world holds its driven body.
struct DrivenBody
{
  std::size_t wall = 0;          ///< the body's wall in the world
  DriveAxis axis;
  std::size_t bonds_formed = 0;  ///< freeze bonds formed at the start (the run's, not only the body's)
  std::size_t blocks_removed = 0;  ///< blocks the scenario cut away for the body (the structure's footprint)
};

/// What a driven run does besides its drive: how often it samples, and from where it averages.
struct DrivenRunSpec
{
  DriveSettings drive;
  double velocity_mps = 0.03;   ///< the schedule's, along the axis
  double travel_m = 1.0;        ///< the run ends when the body (a compliant body's support) has moved this far
  double output_interval_s = 0.05;
  /// The steady part: the mean load over every step from this displacement on (none: no mean).
  std::optional<double> steady_from_m;
};

/// A run of a scenario: the world and its driven body, a rigid wall that moves along one axis by
/// the drive's law (drive.h), its load, displacement, peak, steady mean, samples and checkpoint
/// state. The punch (makePunchRun, punch.h) and the structure (makeStructureRun, structure.h) are
/// both such runs; the CLI and the node hold either as a DrivenRun.
class DrivenRun
{
public:
  DrivenRun(World world, const DrivenBody& body, const DrivenRunSpec& spec);

  /// One time step: the body's velocity from its drive, the world's step, the body's response;
  /// the peak (and the steady sums) from every step, a sample every output interval and at the end.
  void step();
  bool finished() const;

  /// A velocity command (drive.h, DriveMotion::command), in effect from the next step; nothing
  /// when taken, else why it was refused (the body keeps its last valid command).
  std::optional<std::string> command(double velocity_mps);

  double displacementM() const;   ///< of the body along its axis from its start
  double velocityMps() const;     ///< of the body along its axis over the last step
  double forceN() const;          ///< the load against the travel now
  Vec3 loadN() const;             ///< the resultant force of the blocks on the body now
  Vec3 loadTorqueNm() const;      ///< their torque about the body's reference point
  /// Where the body's reference point (its wall's point) is now.
  Vec3 bodyPositionM() const;
  double peakForceN() const { return peak_force_n_; }
  double displacementAtPeakM() const { return displacement_at_peak_m_; }
  /// Mean force over the steps of the steady part so far (0 before it, or without one).
  double meanForceN() const;
  std::uint64_t steadySteps() const { return steady_steps_; }
  std::size_t bondsFormed() const { return body_.bonds_formed; }
  std::size_t blocksRemoved() const { return body_.blocks_removed; }
  const std::vector<DrivenSample>& history() const { return history_; }
  const World& world() const { return world_; }
  std::size_t bodyWall() const { return body_.wall; }
  const DriveAxis& axis() const { return body_.axis; }
  const DrivenRunSpec& spec() const { return spec_; }
  const DriveMotion& drive() const { return drive_; }

  /// Saves the run for a checkpoint: the world (World::saveState), the drive, the peak and
  /// steady sums so far and the history (the rows of force.csv so far).
  void saveState(StateWriter& out) const;
  /// Loads a saveState into a run built from the same spec and keel: it then continues bitwise
  /// as the saved run would have. Throws StateError when the state does not fit.
  void loadState(StateReader& in);

private:
  void sample();

  DrivenRunSpec spec_;
  DrivenBody body_;
  World world_;
  DriveMotion drive_;
  std::uint64_t steps_per_sample_ = 1;
  double peak_force_n_ = 0.0, displacement_at_peak_m_ = 0.0, peak_since_sample_n_ = 0.0;
  double steady_force_sum_n_ = 0.0;
  std::uint64_t steady_steps_ = 0;
  std::vector<DrivenSample> history_;
};
}  // namespace ice_ridge_dem

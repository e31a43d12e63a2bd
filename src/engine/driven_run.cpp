#include "ice_ridge_dem/engine/driven_run.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
DrivenRun::DrivenRun(World world, const DrivenBody& body, const DrivenRunSpec& spec)
  : spec_(spec)
  , body_(body)
  , world_(std::move(world))
  , drive_(spec.drive, spec.velocity_mps, spec.travel_m)
  , peak_since_sample_n_(-std::numeric_limits<double>::infinity())
{
  steps_per_sample_ = std::max<std::uint64_t>(1, std::llround(spec.output_interval_s / world_.timeStepS()));
  // A compliant body's first half kick needs the load at the start. The rigid drives leave the
  // first evaluation to the first step, as the runs always did (their first sample then reads
  // no load yet, and their outputs stay the same to the bit).
  if (spec_.drive.mode == DriveMode::Compliant)
    world_.evaluateForces();
  sample();
}

std::optional<std::string> DrivenRun::command(double velocity_mps)
{
  return drive_.command(world_.timeS(), velocity_mps);
}

double DrivenRun::displacementM() const
{
  return body_.axis.along(world_.wallOffsetM(body_.wall));
}

double DrivenRun::velocityMps() const
{
  return drive_.bodyVelocityMps();
}

double DrivenRun::forceN() const
{
  return -body_.axis.along(world_.wallForceN(body_.wall));
}

Vec3 DrivenRun::loadN() const
{
  return world_.wallForceN(body_.wall);
}

Vec3 DrivenRun::loadTorqueNm() const
{
  return world_.wallTorqueNm(body_.wall);
}

Vec3 DrivenRun::bodyPositionM() const
{
  return world_.walls()[body_.wall].point_m + world_.wallOffsetM(body_.wall);
}

double DrivenRun::meanForceN() const
{
  return steady_steps_ > 0 ? steady_force_sum_n_ / static_cast<double>(steady_steps_) : 0.0;
}

bool DrivenRun::finished() const
{
  return drive_.finished();
}

void DrivenRun::step()
{
  const double dt = world_.timeStepS();
  const double velocity_mps = drive_.velocityForStep(world_.timeS(), dt, -forceN());
  world_.setWallVelocity(body_.wall, body_.axis.vector(velocity_mps));
  world_.step();
  const double force = forceN(), displacement = displacementM();
  drive_.afterStep(dt, displacement, -force);
  if (force > peak_force_n_)
  {
    peak_force_n_ = force;
    displacement_at_peak_m_ = displacement;
  }
  peak_since_sample_n_ = std::max(peak_since_sample_n_, force);
  if (spec_.steady_from_m && displacement >= *spec_.steady_from_m)
  {
    steady_force_sum_n_ += force;
    ++steady_steps_;
  }
  if (world_.stepCount() % steps_per_sample_ == 0 || finished())
    sample();
}

void DrivenRun::sample()
{
  DrivenSample s;
  s.time_s = world_.timeS();
  s.displacement_m = displacementM();
  s.force_n = forceN();
  s.load_n = loadN();
  s.velocity_mps = drive_.bodyVelocityMps();
  s.relative_displacement_m = drive_.bodyDisplacementM() - drive_.supportDisplacementM();
  s.relative_velocity_mps = drive_.bodyVelocityMps() - drive_.supportVelocityMps();
  s.peak_since_last_n = std::max(peak_since_sample_n_, s.force_n);
  s.bonds = world_.bondCounts();
  history_.push_back(s);
  peak_since_sample_n_ = -std::numeric_limits<double>::infinity();
}

void DrivenRun::saveState(StateWriter& out) const
{
  out.u64(body_.wall);
  out.u64(body_.bonds_formed);
  out.u64(body_.blocks_removed);
  out.u64(steps_per_sample_);
  out.f64(peak_force_n_);
  out.f64(displacement_at_peak_m_);
  out.f64(peak_since_sample_n_);
  out.f64(steady_force_sum_n_);
  out.u64(steady_steps_);
  drive_.saveState(out);
  out.u64(history_.size());
  for (const DrivenSample& s : history_)
  {
    out.f64(s.time_s);
    out.f64(s.displacement_m);
    out.f64(s.force_n);
    out.vec3(s.load_n);
    out.f64(s.velocity_mps);
    out.f64(s.relative_displacement_m);
    out.f64(s.relative_velocity_mps);
    out.f64(s.peak_since_last_n);
    out.u64(s.bonds.intact);
    out.u64(s.bonds.softening);
    out.u64(s.bonds.broken);
  }
  world_.saveState(out);
}

void DrivenRun::loadState(StateReader& in)
{
  if (in.u64("the run") != body_.wall)
    throw StateError("its driven body is another wall than this run's");
  body_.bonds_formed = in.u64("the run");
  body_.blocks_removed = in.u64("the run");
  steps_per_sample_ = in.u64("the run");
  if (steps_per_sample_ == 0)
    throw StateError("its output interval is zero steps");
  peak_force_n_ = in.f64("the run");
  displacement_at_peak_m_ = in.f64("the run");
  peak_since_sample_n_ = in.f64("the run");
  steady_force_sum_n_ = in.f64("the run");
  steady_steps_ = in.u64("the run");
  drive_.loadState(in);
  const std::uint64_t samples = in.u64("the force history");
  constexpr std::uint64_t kSampleBytes = 13 * 8;  // each sample's values
  if (samples > in.remaining() / kSampleBytes)
    throw StateError("corrupt: it counts " + std::to_string(samples) + " samples");
  history_.resize(samples);
  for (DrivenSample& s : history_)
  {
    s.time_s = in.f64("the force history");
    s.displacement_m = in.f64("the force history");
    s.force_n = in.f64("the force history");
    s.load_n = in.vec3("the force history");
    s.velocity_mps = in.f64("the force history");
    s.relative_displacement_m = in.f64("the force history");
    s.relative_velocity_mps = in.f64("the force history");
    s.peak_since_last_n = in.f64("the force history");
    s.bonds.intact = in.u64("the force history");
    s.bonds.softening = in.u64("the force history");
    s.bonds.broken = in.u64("the force history");
  }
  world_.loadState(in);
}
}  // namespace ice_ridge_dem

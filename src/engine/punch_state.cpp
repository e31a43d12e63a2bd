// The punch run's state for checkpoints: the world's, the peak so far and the history.
#include <string>

#include "ice_ridge_dem/engine/punch.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem
{
void PunchRun::saveState(StateWriter& out) const
{
  out.u64(indenter_);
  out.u64(bonds_formed_);
  out.u64(steps_per_sample_);
  out.f64(peak_force_n_);
  out.f64(displacement_at_peak_m_);
  out.u64(history_.size());
  for (const PunchSample& s : history_)
  {
    out.f64(s.time_s);
    out.f64(s.displacement_m);
    out.f64(s.force_n);
    out.u64(s.bonds.intact);
    out.u64(s.bonds.softening);
    out.u64(s.bonds.broken);
  }
  world_.saveState(out);
}

void PunchRun::loadState(StateReader& in)
{
  if (in.u64("the punch run") != indenter_)
    throw StateError("its indenter is another wall than this run's");
  bonds_formed_ = in.u64("the punch run");
  steps_per_sample_ = in.u64("the punch run");
  if (steps_per_sample_ == 0)
    throw StateError("its output interval is zero steps");
  peak_force_n_ = in.f64("the punch run");
  displacement_at_peak_m_ = in.f64("the punch run");
  history_.resize(in.u64("the force history"));
  for (PunchSample& s : history_)
  {
    s.time_s = in.f64("the force history");
    s.displacement_m = in.f64("the force history");
    s.force_n = in.f64("the force history");
    s.bonds.intact = in.u64("the force history");
    s.bonds.softening = in.u64("the force history");
    s.bonds.broken = in.u64("the force history");
  }
  world_.loadState(in);
}
}  // namespace ice_ridge_dem

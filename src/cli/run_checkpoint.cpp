// The payload of a ridge_dem checkpoint: the setup (kind, scenario, resolved config, keel), the
// job's figures, the snapshots and the run, in this order.
#include <cstdint>
#include <string>

#include "ice_ridge_dem/config/run_setup.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "run_job.h"

namespace ice_ridge_dem
{
namespace
{
constexpr const char* kRunKind = "ridge_dem";
}

std::string checkpointPath(const std::string& out_dir)
{
  return out_dir + "/checkpoint.bin";
}

std::string runCheckpointPayload(const RunJob& job, const DrivenRun& run, const PunchSnapshots& snapshots)
{
  StateWriter out;
  saveRunSetup(out, kRunKind, job.config, job.keel);
  out.text(job.input);
  out.f64(job.checkpoint_interval_s);
  out.u8(job.keel_loaded ? 1 : 0);
  out.f64(job.packing_wall_s);
  out.f64(job.run_wall_s);
  out.u8((job.snapshots ? 1 : 0) | (job.vtk ? 2 : 0));  // flags: checkpoints before --vtk hold 0 or 1
  snapshots.saveState(out);
  run.saveState(out);
  return out.bytes();
}

ResumedRun resumeRun(const std::string& payload, const std::string& name)
{
  StateReader in(payload.data(), payload.size());
  ResumedRun resumed;
  RunJob& job = resumed.job;
  job.config = loadRunSetup(in, kRunKind, name, job.keel);
  job.input = in.text("its job");
  job.checkpoint_interval_s = in.f64("its job");
  job.keel_loaded = in.u8("its job") != 0;
  job.packing_wall_s = in.f64("its job");
  job.run_wall_s = in.f64("its job");
  const std::uint8_t flags = in.u8("its job");
  if (flags > 3)
    throw StateError("corrupt: its job's output flags are " + std::to_string(flags) + ", not in [0, 3]");
  job.snapshots = (flags & 1) != 0;
  job.vtk = (flags & 2) != 0;
  resumed.snapshots.loadState(in);
  resumed.run = std::make_unique<DrivenRun>(job.config.makeRun(job.keel));
  resumed.run->loadState(in);
  if (!in.atEnd())
    throw StateError("corrupt: bytes are left after its state");
  return resumed;
}
}  // namespace ice_ridge_dem

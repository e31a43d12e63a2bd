// The payload of a punch checkpoint: the setup (kind, resolved config, keel), the job's figures,
// the snapshots and the run, in this order.
#include "ice_ridge_dem/config/punch_checkpoint.h"
#include "ice_ridge_dem/engine/state_io.h"
#include "punch_job.h"

namespace ice_ridge_dem
{
namespace
{
constexpr const char* kPunchKind = "ridge_dem punch";
}

std::string checkpointPath(const std::string& out_dir)
{
  return out_dir + "/checkpoint.bin";
}

std::string punchCheckpointPayload(const PunchJob& job, const PunchRun& run, const PunchSnapshots& snapshots)
{
  StateWriter out;
  savePunchSetup(out, kPunchKind, job.config, job.keel);
  out.text(job.input);
  out.f64(job.checkpoint_interval_s);
  out.u8(job.keel_loaded ? 1 : 0);
  out.f64(job.packing_wall_s);
  out.f64(job.run_wall_s);
  out.u8(job.snapshots ? 1 : 0);
  snapshots.saveState(out);
  run.saveState(out);
  return out.bytes();
}

ResumedPunch resumePunch(const std::string& payload, const std::string& name)
{
  StateReader in(payload.data(), payload.size());
  ResumedPunch resumed;
  PunchJob& job = resumed.job;
  loadPunchSetup(in, kPunchKind, name, job.config, job.keel);
  job.input = in.text("its job");
  job.checkpoint_interval_s = in.f64("its job");
  job.keel_loaded = in.u8("its job") != 0;
  job.packing_wall_s = in.f64("its job");
  job.run_wall_s = in.f64("its job");
  job.snapshots = in.u8("its job") != 0;
  resumed.snapshots.loadState(in);
  resumed.run = std::make_unique<PunchRun>(job.config.spec, job.keel);
  resumed.run->loadState(in);
  if (!in.atEnd())
    throw StateError("corrupt: bytes are left after its state");
  return resumed;
}
}  // namespace ice_ridge_dem

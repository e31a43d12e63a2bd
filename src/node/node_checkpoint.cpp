// The node's checkpoints (~save_checkpoint, ~checkpoint): the punch setup and run as ridge_dem
// saves them, and the node's own state of the run (its phase, run id and clock).
#include "sim_node.h"

#include "ice_ridge_dem/config/punch_checkpoint.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem::node
{
namespace
{
constexpr const char* kNodeKind = "ridge_sim_node";
}

std::string nodeCheckpointPayload(const PunchConfig& config, const Keel& keel, const PunchRun& run,
                                  const NodeRunState& state)
{
  StateWriter out;
  savePunchSetup(out, kNodeKind, config, keel);
  out.u8(static_cast<std::uint8_t>(state.phase));
  out.u32(state.run_id);
  out.f64(state.clock_offset_s);
  out.f64(state.next_sample_s);
  out.f64(state.next_clock_s);
  out.f64(state.peak_since_sample_n);
  out.u64(state.broken_at_last_message);
  run.saveState(out);
  return out.bytes();
}

NodeCheckpoint readNodeCheckpoint(const std::string& path)
{
  const std::string payload = readCheckpointFile(path);
  StateReader in(payload.data(), payload.size());
  NodeCheckpoint cp;
  loadPunchSetup(in, kNodeKind, path, cp.config, cp.keel);
  const std::uint8_t phase = in.u8("its phase");
  if (phase > static_cast<std::uint8_t>(Phase::Failed) || phase == static_cast<std::uint8_t>(Phase::Packing))
    throw StateError("corrupt: its phase is " + std::to_string(phase));
  cp.state.phase = static_cast<Phase>(phase);
  cp.state.run_id = in.u32("its run");
  cp.state.clock_offset_s = in.f64("its clock");
  cp.state.next_sample_s = in.f64("its clock");
  cp.state.next_clock_s = in.f64("its clock");
  cp.state.peak_since_sample_n = in.f64("its run");
  cp.state.broken_at_last_message = in.u64("its run");
  cp.run = std::make_unique<PunchRun>(cp.config.spec, cp.keel);
  cp.run->loadState(in);
  if (!in.atEnd())
    throw StateError("corrupt: bytes are left after its state");
  return cp;
}
}  // namespace ice_ridge_dem::node

#include "node_checkpoint.h"

#include "ice_ridge_dem/config/run_setup.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/state_io.h"

namespace ice_ridge_dem::node
{
namespace
{
constexpr const char* kNodeKind = "ridge_sim_node";
}  // namespace

RunConfig NodeCheckpoint::runConfig() const
{
  RunConfig run = config;
  run.setMotion(state.run_velocity_mps, state.run_travel_m);
  return run;
}

std::string nodeCheckpointPayload(const RunConfig& config, const Keel& keel, const DrivenRun& run,
                                  const NodeRunState& state)
{
  StateWriter out;
  saveRunSetup(out, kNodeKind, config, keel);
  out.u8(static_cast<std::uint8_t>(state.phase));
  out.u32(state.run_id);
  out.u8(state.run_active ? 1 : 0);
  out.f64(state.clock_offset_s);
  out.f64(state.next_clock_s);
  out.f64(state.run_velocity_mps);
  out.f64(state.run_travel_m);
  out.u64(state.break_places.size());
  for (const BondPlace& place : state.break_places)
  {
    out.vec3(place.a_m);
    out.vec3(place.b_m);
  }
  run.saveState(out);
  return out.bytes();
}

NodeCheckpoint readNodeCheckpoint(const std::string& path)
{
  const std::string payload = readCheckpointFile(path);
  StateReader in(payload.data(), payload.size());
  NodeCheckpoint cp;
  cp.config = loadRunSetup(in, kNodeKind, path, cp.keel);
  const std::uint8_t phase = in.u8("its phase");
  if (phase > static_cast<std::uint8_t>(Phase::Failed) || phase == static_cast<std::uint8_t>(Phase::Packing))
    throw StateError("corrupt: its phase is " + std::to_string(phase));
  NodeRunState& s = cp.state;
  s.phase = static_cast<Phase>(phase);
  s.run_id = in.u32("its run");
  s.run_active = in.u8("its run") != 0;
  s.clock_offset_s = in.f64("its clock");
  s.next_clock_s = in.f64("its clock");
  s.run_velocity_mps = in.f64("its run");
  s.run_travel_m = in.f64("its run");
  const uint64_t places = in.u64("its broken bonds");
  if (places > in.remaining() / 48)  // each one is 48 bytes: a count beyond the file is corrupt
    throw StateError("corrupt: it counts " + std::to_string(places) + " broken bonds");
  s.break_places.resize(places);
  for (BondPlace& place : s.break_places)
  {
    place.a_m = in.vec3("its broken bonds");
    place.b_m = in.vec3("its broken bonds");
  }
  cp.run = std::make_unique<DrivenRun>(cp.runConfig().makeRun(cp.keel));
  cp.run->loadState(in);
  if (!in.atEnd())
    throw StateError("corrupt: bytes are left after its state");
  return cp;
}
}  // namespace ice_ridge_dem::node

#include "phase_machine.h"

namespace ice_ridge_dem::node
{
const char* phaseName(Phase phase)
{
  switch (phase)
  {
    case Phase::Packing:
      return "packing";
    case Phase::Ready:
      return "ready";
    case Phase::Running:
      return "running";
    case Phase::Paused:
      return "paused";
    case Phase::Done:
      return "done";
    case Phase::Stopped:
      return "stopped";
    case Phase::Failed:
      return "failed";
  }
  return "unknown";
}

namespace
{
PhaseTransition to(Phase phase)
{
  return { true, phase, "" };
}

PhaseTransition refused(Phase phase, std::string reason)
{
  return { false, phase, std::move(reason) };
}
}  // namespace

PhaseTransition nextPhase(Phase phase, PhaseEvent event)
{
  const std::string name = phaseName(phase);
  const bool punching = phase == Phase::Running || phase == Phase::Paused;
  switch (event)
  {
    case PhaseEvent::Start:
      if (phase == Phase::Packing)
        return refused(phase, "refused: the phase is packing; wait until it is ready");
      if (punching)
        return refused(phase, "refused: the phase is " + name + "; a punch is already running");
      return to(Phase::Running);
    case PhaseEvent::Pause:
      return phase == Phase::Running ? to(Phase::Paused) : refused(phase, "cannot pause: the phase is " + name);
    case PhaseEvent::Resume:
      return phase == Phase::Paused ? to(Phase::Running) : refused(phase, "cannot resume: the phase is " + name);
    case PhaseEvent::Stop:
      return punching ? to(Phase::Stopped) : refused(phase, "no punch is running (phase " + name + ")");
    case PhaseEvent::Reset:
      return phase == Phase::Packing ? refused(phase, "already packing a keel") : to(Phase::Packing);
    case PhaseEvent::ChangeBonds:
      if (punching)
        return refused(phase, "refused: a punch is running (phase " + name + "); call ~stop_punch first");
      if (phase == Phase::Packing)
        return refused(phase, "refused: the keel is being packed; try again when the phase is ready");
      return to(phase);
    case PhaseEvent::SaveCheckpoint:
      if (phase == Phase::Packing)
        return refused(phase, "refused: the keel is being packed; there is no run to save yet");
      return to(phase);
    case PhaseEvent::Step:
      if (phase == Phase::Paused)
        return to(phase);
      if (phase == Phase::Ready || phase == Phase::Done || phase == Phase::Stopped || phase == Phase::Failed)
        return to(Phase::Paused);  // a new run, held at its start and stepped
      return refused(phase, "refused: the phase is " + name + "; ~step advances a paused run (~pause true first)");
    case PhaseEvent::KeelReady:
      return phase == Phase::Packing ? to(Phase::Ready) : refused(phase, "no keel is being packed");
    case PhaseEvent::Finished:
      return punching ? to(Phase::Done) : refused(phase, "no punch is running");
    case PhaseEvent::Unstable:
      return punching ? to(Phase::Failed) : refused(phase, "no punch is running");
  }
  return refused(phase, "unknown event");
}
}  // namespace ice_ridge_dem::node

// The node's phase machine (phase_machine.h), without ROS: every phase against every event.
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "phase_machine.h"

using namespace ice_ridge_dem::node;

namespace
{
const Phase kPhases[] = { Phase::Packing, Phase::Ready,   Phase::Running, Phase::Paused,
                          Phase::Done,    Phase::Stopped, Phase::Failed };
const PhaseEvent kEvents[] = { PhaseEvent::Start,       PhaseEvent::Pause,     PhaseEvent::Resume,
                               PhaseEvent::Stop,        PhaseEvent::Reset,     PhaseEvent::ChangeBonds,
                               PhaseEvent::SaveCheckpoint, PhaseEvent::Step,  PhaseEvent::KeelReady,
                               PhaseEvent::Finished,    PhaseEvent::Unstable };
}  // namespace

TEST(PhaseMachine, TheAcceptedTransitionsAreExactlyThese)
{
  using P = Phase;
  using E = PhaseEvent;
  const std::map<std::pair<P, E>, P> accepted = {
    { { P::Packing, E::KeelReady }, P::Ready },
    { { P::Ready, E::Start }, P::Running },     { { P::Done, E::Start }, P::Running },
    { { P::Stopped, E::Start }, P::Running },   { { P::Failed, E::Start }, P::Running },
    { { P::Running, E::Pause }, P::Paused },    { { P::Paused, E::Resume }, P::Running },
    { { P::Running, E::Stop }, P::Stopped },    { { P::Paused, E::Stop }, P::Stopped },
    { { P::Running, E::Finished }, P::Done },   { { P::Running, E::Unstable }, P::Failed },
    { { P::Paused, E::Finished }, P::Done },  // a ~step that reaches the run's end
    { { P::Paused, E::Step }, P::Paused },    // lockstep: a paused run is stepped,
    { { P::Ready, E::Step }, P::Paused },     // or a new one, held at its start
    { { P::Done, E::Step }, P::Paused },      { { P::Stopped, E::Step }, P::Paused },
    { { P::Failed, E::Step }, P::Paused },
    { { P::Paused, E::Unstable }, P::Failed },
    { { P::Ready, E::Reset }, P::Packing },     { { P::Running, E::Reset }, P::Packing },
    { { P::Paused, E::Reset }, P::Packing },    { { P::Done, E::Reset }, P::Packing },
    { { P::Stopped, E::Reset }, P::Packing },   { { P::Failed, E::Reset }, P::Packing },
    { { P::Ready, E::ChangeBonds }, P::Ready }, { { P::Done, E::ChangeBonds }, P::Done },
    { { P::Stopped, E::ChangeBonds }, P::Stopped }, { { P::Failed, E::ChangeBonds }, P::Failed },
    // A checkpoint saves the run in any phase but packing (there is no run then).
    { { P::Ready, E::SaveCheckpoint }, P::Ready },     { { P::Running, E::SaveCheckpoint }, P::Running },
    { { P::Paused, E::SaveCheckpoint }, P::Paused },   { { P::Done, E::SaveCheckpoint }, P::Done },
    { { P::Stopped, E::SaveCheckpoint }, P::Stopped }, { { P::Failed, E::SaveCheckpoint }, P::Failed },
  };
  for (Phase phase : kPhases)
    for (PhaseEvent event : kEvents)
    {
      const PhaseTransition t = nextPhase(phase, event);
      const auto it = accepted.find({ phase, event });
      SCOPED_TRACE(std::string(phaseName(phase)) + " event " + std::to_string(static_cast<int>(event)));
      if (it == accepted.end())
      {
        EXPECT_FALSE(t.accepted);
        EXPECT_EQ(t.phase, phase);  // a refusal changes nothing
        EXPECT_FALSE(t.reason.empty());
      }
      else
      {
        EXPECT_TRUE(t.accepted);
        EXPECT_EQ(t.phase, it->second);
        EXPECT_TRUE(t.reason.empty());
      }
    }
}

TEST(PhaseMachine, RefusalsSayWhyInTheServicesWords)
{
  EXPECT_EQ(nextPhase(Phase::Packing, PhaseEvent::Start).reason, "refused: the phase is packing; wait until it is ready");
  EXPECT_NE(nextPhase(Phase::Running, PhaseEvent::Start).reason.find("already running"), std::string::npos);
  EXPECT_EQ(nextPhase(Phase::Ready, PhaseEvent::Stop).reason, "no punch is running (phase ready)");
  EXPECT_EQ(nextPhase(Phase::Done, PhaseEvent::Pause).reason, "cannot pause: the phase is done");
  EXPECT_EQ(nextPhase(Phase::Running, PhaseEvent::Resume).reason, "cannot resume: the phase is running");
  EXPECT_EQ(nextPhase(Phase::Packing, PhaseEvent::Reset).reason, "already packing a keel");
  EXPECT_NE(nextPhase(Phase::Paused, PhaseEvent::ChangeBonds).reason.find("~stop_punch"), std::string::npos);
  EXPECT_EQ(nextPhase(Phase::Packing, PhaseEvent::SaveCheckpoint).reason,
            "refused: the keel is being packed; there is no run to save yet");
  EXPECT_EQ(nextPhase(Phase::Running, PhaseEvent::Step).reason,
            "refused: the phase is running; ~step advances a paused run (~pause true first)");
  EXPECT_EQ(nextPhase(Phase::Packing, PhaseEvent::Step).reason,
            "refused: the phase is packing; ~step advances a paused run (~pause true first)");
}

// The node's run driver (run_driver.h), without ROS: its commands in order with their answers, the
// lockstep's determinism, the goal replacement, the drive commands and their refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <thread>
#include <unistd.h>
#include <vector>

#include "ice_ridge_dem/config/punch_config.h"
#include "node_test_support.h"
#include "run_driver.h"

using namespace ice_ridge_dem;
using namespace ice_ridge_dem::node;

namespace
{
/// What the driver told: the samples, the commands taken, the run ends and the log.
class Recorder : public RunListener
{
public:
  struct Sample
  {
    uint32_t run_id;
    DrivenSample sample;
    Phase phase;
  };
  void onClock(double) override {}
  void onRunInfo(const std::string& yaml) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    run_infos.push_back(yaml);
  }
  void onRunStarted(uint32_t run_id) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    started.push_back(run_id);
  }
  void onSample(const DrivenRun&, const DrivenSample& sample, const DrivenSample*, double, uint32_t run_id,
                Phase phase) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    samples.push_back({ run_id, sample, phase });
  }
  void onCommandTaken(uint32_t, const VelocityCommand& command) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    commands.push_back(command);
  }
  void onRunEnded(const RunOutcome& outcome) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    outcomes.push_back(outcome);
  }
  void onMarkers(const DrivenRun*, uint64_t, const std::vector<BondPlace>&, double) override {}
  void onFailed(const std::string& why) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    failures.push_back(why);
  }
  void onLog(bool warning, const std::string& line) override
  {
    std::lock_guard<std::mutex> lock(mutex);
    (warning ? warnings : infos).push_back(line);
  }
  std::vector<Sample> samplesOf(uint32_t run_id)
  {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<Sample> out;
    for (const Sample& s : samples)
      if (s.run_id == run_id)
        out.push_back(s);
    return out;
  }

  std::mutex mutex;
  std::vector<std::string> run_infos, warnings, infos, failures;
  std::vector<uint32_t> started;
  std::vector<Sample> samples;
  std::vector<VelocityCommand> commands;
  std::vector<RunOutcome> outcomes;
};

/// The tiny punch config on a hand-made keel (no packing): a ring of blocks bonded to the layer,
/// one under the indenter.
class DriverTest : public ::testing::Test
{
protected:
  explicit DriverTest(std::vector<std::string> overrides = {})
  {
    overrides.push_back("run.final_displacement_m=0.2");
    config_ = RunConfig(loadPunchFile(RIDGE_TEST_DATA "/punch_tiny.yaml", overrides));
    keel_.blocks = ringOfBlocks(config_.keel(), 8, 0.9, 0.25, true);
  }

  std::unique_ptr<RunDriver> makeDriver(Recorder& recorder, const DriverOptions& options = {})
  {
    auto driver = std::make_unique<RunDriver>(options, config_, keel_, nullptr, recorder);
    driver->start();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (driver->status().phase != Phase::Ready && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(driver->status().phase, Phase::Ready);
    return driver;
  }

  static DriverCommand command(DriverCommand::Kind kind)
  {
    DriverCommand c;
    c.kind = kind;
    return c;
  }

  static DriverCommand step(uint64_t steps, std::optional<double> velocity = std::nullopt)
  {
    DriverCommand c = command(DriverCommand::Kind::Step);
    c.steps = steps;
    c.drive_velocity_mps = velocity;
    return c;
  }

  RunConfig config_;
  KeelFile keel_;
};

class CommandDriverTest : public DriverTest
{
protected:
  CommandDriverTest() : DriverTest({ "drive.mode=command", "drive.command_timeout_s=0.5" }) {}
};

/// The slowest indenter: 0.2 m of travel is millions of steps, more than one ~step may ask for.
class SlowDriverTest : public DriverTest
{
protected:
  SlowDriverTest() : DriverTest({ "run.indenter_velocity_mps=0.0001" }) {}
};
}  // namespace

TEST_F(DriverTest, CommandsAreAnsweredInOrderAndRefusedInTheWrongPhase)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  using Kind = DriverCommand::Kind;
  EXPECT_FALSE(driver->call(command(Kind::Stop)).success);
  EXPECT_EQ(driver->call(command(Kind::Pause)).message, "cannot pause: the phase is ready");
  DriverCommand bad = command(Kind::Start);
  bad.velocity_mps = 5e-324;
  EXPECT_EQ(driver->call(bad).message,
            "refused: velocity_mps: 5e-324 is outside the allowed range [0.0001, 1] (0 keeps the config's value)");
  const DriverReply started = driver->call(command(Kind::Start));
  ASSERT_TRUE(started.success) << started.message;
  EXPECT_EQ(started.run_id, 1u);
  EXPECT_EQ(driver->call(command(Kind::Start)).message, "refused: the phase is running; a punch is already running");
  EXPECT_TRUE(driver->call(command(Kind::Pause)).success);
  EXPECT_EQ(driver->status().phase, Phase::Paused);
  const uint64_t paused_at = driver->status().snapshot.step;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(driver->status().snapshot.step, paused_at);  // a paused run does not step
  DriverCommand bonds = command(Kind::SetParams);
  bonds.bonds = config_.keel().bond;
  EXPECT_NE(driver->call(bonds).message.find("~stop_punch"), std::string::npos);
  EXPECT_TRUE(driver->call(command(Kind::Stop)).success);
  ASSERT_EQ(recorder.outcomes.size(), 1u);
  EXPECT_EQ(recorder.outcomes[0].phase, Phase::Stopped);
  EXPECT_EQ(recorder.outcomes[0].run_id, 1u);
  EXPECT_FALSE(recorder.outcomes[0].failure_mode.empty());
  driver->stop();
}

TEST_F(DriverTest, TheSameLockstepSequenceGivesTheSameSamplesBitForBit)
{
  const auto sequence = [&](RunDriver& driver) {
    std::vector<DriverReply> replies;
    for (uint64_t n : { 300u, 450u, 1u, 600u })
    {
      replies.push_back(driver.call(step(n)));
      EXPECT_TRUE(replies.back().success) << replies.back().message;
      EXPECT_EQ(driver.status().phase, Phase::Paused);
    }
    DriverCommand by_time = command(DriverCommand::Kind::Step);
    by_time.duration_s = 0.05;
    replies.push_back(driver.call(by_time));
    EXPECT_TRUE(replies.back().success) << replies.back().message;
    return replies;
  };
  Recorder a, b;
  auto first = makeDriver(a);
  const std::vector<DriverReply> ra = sequence(*first);
  first->stop();
  auto second = makeDriver(b);
  const std::vector<DriverReply> rb = sequence(*second);
  second->stop();
  ASSERT_EQ(ra.size(), rb.size());
  EXPECT_EQ(ra[0].step, 300u);
  EXPECT_EQ(ra[3].step, 1351u);
  EXPECT_GE(ra[4].sim_time_s - ra[3].sim_time_s, 0.05);  // as many steps as reach the duration
  for (std::size_t k = 0; k < ra.size(); ++k)
  {
    EXPECT_EQ(ra[k].step, rb[k].step);
    EXPECT_EQ(ra[k].sim_time_s, rb[k].sim_time_s);
    EXPECT_EQ(ra[k].force_n, rb[k].force_n);
    EXPECT_EQ(ra[k].displacement_m, rb[k].displacement_m);
  }
  const auto sa = a.samplesOf(1), sb = b.samplesOf(1);
  ASSERT_EQ(sa.size(), sb.size());
  ASSERT_GT(sa.size(), 5u);
  for (std::size_t k = 0; k < sa.size(); ++k)
  {
    EXPECT_EQ(sa[k].sample.force_n, sb[k].sample.force_n) << k;
    EXPECT_EQ(sa[k].sample.displacement_m, sb[k].sample.displacement_m) << k;
    EXPECT_EQ(sa[k].sample.peak_since_last_n, sb[k].sample.peak_since_last_n) << k;
  }
  EXPECT_NE(sa.back().sample.force_n, 0.0);  // the indenter pushes a block: not a comparison of zeros
}

TEST_F(DriverTest, ANewGoalStopsTheRunOfTheOneBeforeWhichEndsWithItsOwnResult)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  DriverCommand first = command(DriverCommand::Kind::Start);
  first.goal = 1;
  first.replace = true;
  first.velocity_mps = 0.002;
  ASSERT_TRUE(driver->call(first).success);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  DriverCommand second = first;
  second.goal = 2;
  second.velocity_mps = 0.0;
  second.travel_m = 0.01;
  const DriverReply reply = driver->call(second);
  ASSERT_TRUE(reply.success) << reply.message;
  EXPECT_EQ(reply.run_id, 2u);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (driver->status().phase != Phase::Done && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  driver->stop();
  ASSERT_EQ(recorder.outcomes.size(), 2u);
  EXPECT_EQ(recorder.outcomes[0].goal, 1u);
  EXPECT_EQ(recorder.outcomes[0].run_id, 1u);
  EXPECT_EQ(recorder.outcomes[0].phase, Phase::Stopped);
  EXPECT_EQ(recorder.outcomes[0].message, "stopped: replaced by a new ~punch goal");
  EXPECT_EQ(recorder.outcomes[1].goal, 2u);
  EXPECT_EQ(recorder.outcomes[1].run_id, 2u);
  EXPECT_EQ(recorder.outcomes[1].phase, Phase::Done);
  EXPECT_GT(recorder.outcomes[1].peak_force_n, 0.0);
  // A stop for a goal whose run ended stops nothing.
  DriverCommand late = command(DriverCommand::Kind::Stop);
  late.goal = 1;
  auto fresh = makeDriver(recorder);
  EXPECT_EQ(fresh->call(late).message, "not stopped: the run of that goal has ended");
}

TEST_F(CommandDriverTest, DriveCommandsTakeEffectAtTheNextStepAndARefusalIsLoggedOnce)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  ASSERT_TRUE(driver->call(step(10)).success);  // a new run, held at its start
  EXPECT_EQ(driver->status().snapshot.displacement_m, 0.0);  // no command yet: held still
  driver->driveCommand(0.02);
  const DriverReply moved = driver->call(step(20));
  ASSERT_TRUE(moved.success);
  const double dt = driver->status().snapshot.time_step_s;
  EXPECT_NEAR(moved.displacement_m, 20 * dt * 0.02, 1e-15);
  ASSERT_EQ(recorder.commands.size(), 1u);
  EXPECT_EQ(recorder.commands[0].time_s, 10 * dt);  // taken at the step after it came
  for (double bad : { 7.0, -7.0, std::nan("") })
  {
    driver->driveCommand(bad);
    ASSERT_TRUE(driver->call(step(1)).success);
  }
  EXPECT_EQ(driver->status().commands_refused, 3u);
  std::size_t refusals = 0;
  for (const std::string& w : recorder.warnings)
    refusals += w.find("~drive/command refused") != std::string::npos ? 1 : 0;
  EXPECT_EQ(refusals, 1u);  // logged once a run
  EXPECT_EQ(recorder.commands.size(), 1u);
  const DriverReply after = driver->call(step(10));
  EXPECT_NEAR(after.displacement_m, 33 * dt * 0.02, 1e-15);  // the last valid command holds
  // A command within a ~step request; a refused one steps nothing.
  DriverCommand with = step(5, 3.0);
  const DriverReply refused = driver->call(with);
  EXPECT_FALSE(refused.success);
  EXPECT_EQ(refused.step, after.step);
  driver->stop();
}

TEST_F(DriverTest, APauseWhileRunningTakesNoStepAfterItsAnswer)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  for (int k = 0; k < 5; ++k)
  {
    ASSERT_TRUE(driver->call(command(DriverCommand::Kind::Start)).success);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const DriverReply paused = driver->call(command(DriverCommand::Kind::Pause));
    ASSERT_TRUE(paused.success) << paused.message;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(driver->status().snapshot.step, paused.step) << "round " << k;
    // A ~step right behind a pause, in one batch: exactly its steps, none after its answer.
    const DriverReply stepped = driver->call(step(7));
    ASSERT_TRUE(stepped.success) << stepped.message;
    EXPECT_EQ(stepped.step, paused.step + 7);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(driver->status().snapshot.step, stepped.step);
    ASSERT_TRUE(driver->call(command(DriverCommand::Kind::Stop)).success);
  }
  driver->stop();
}

TEST_F(SlowDriverTest, ASecondStepWhileOneStepsIsRefusedAtOnceAndHoldsUpNoOtherCommand)
{
  // A ~step queued during another waited at the front of the queue until the first one ended,
  // and every command behind it (a stop, a pause, a reset) with it; then it was carried out.
  Recorder recorder;
  auto driver = makeDriver(recorder);
  DriverReply long_reply;
  std::thread long_step([&] { long_reply = driver->call(step(kMaxLockstepSteps)); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (driver->status().snapshot.step == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const DriverReply second = driver->call(step(1));
  EXPECT_FALSE(second.success);
  EXPECT_EQ(second.message, "refused: another ~step is under way");
  const DriverReply stopped = driver->call(command(DriverCommand::Kind::Stop));
  EXPECT_TRUE(stopped.success) << stopped.message;
  long_step.join();
  // The stop came between two slices of the long step, which then ended early.
  EXPECT_NE(long_reply.message.find("took "), std::string::npos) << long_reply.message;
  EXPECT_EQ(long_reply.message.find("took " + std::to_string(kMaxLockstepSteps) + " of"), std::string::npos)
      << long_reply.message;
  EXPECT_NE(long_reply.message.find("phase stopped"), std::string::npos) << long_reply.message;
  driver->stop();
}

TEST_F(SlowDriverTest, AStepRefusedWhileRunningAnswersWithTheRunsState)
{
  // It answered sim_time_s 0, force_n 0, step 0, as if there were no run.
  Recorder recorder;
  auto driver = makeDriver(recorder);
  ASSERT_TRUE(driver->call(command(DriverCommand::Kind::Start)).success);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (driver->status().snapshot.step == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const DriverReply refused = driver->call(step(1));
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("running"), std::string::npos) << refused.message;
  EXPECT_GT(refused.step, 0u);
  EXPECT_GT(refused.sim_time_s, 0.0);
  EXPECT_EQ(refused.run_id, driver->status().run_id);
  EXPECT_TRUE(driver->call(command(DriverCommand::Kind::Stop)).success);
  driver->stop();
}

TEST(PackingDriver, ThePhysicsWhilePackingAreTheConfigs)
{
  // ~get_physics_properties gave gravity (0, 0, 0) and no water while the keel was packed.
  const RunConfig config(loadPunchFile(RIDGE_TEST_DATA "/punch_tiny.yaml"));
  Recorder recorder;
  RunDriver driver(DriverOptions{}, config, KeelFile{}, nullptr, recorder);  // no keel: it packs one
  driver.start();
  bool seen = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!seen && std::chrono::steady_clock::now() < deadline)
  {
    const RunDriver::Status s = driver.status();
    if (s.phase != Phase::Packing)
      break;
    if (s.snapshot.sim_time_s > 0.0)  // the packing's first report
    {
      seen = true;
      EXPECT_EQ(s.snapshot.gravity_mps2, Vec3(0.0, 0.0, -9.81));
      ASSERT_TRUE(s.snapshot.water.has_value());
      EXPECT_EQ(s.snapshot.water->density_kgpm3, config.keel().water.density_kgpm3);
      EXPECT_EQ(s.snapshot.drive_mode, DriveMode::Schedule);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_TRUE(seen) << "the packing ended before a report was seen";
  driver.stop();
}

TEST_F(DriverTest, AResetDuringARunEndsItAsStoppedByTheReset)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  ASSERT_TRUE(driver->call(command(DriverCommand::Kind::Start)).success);
  const DriverReply reset = driver->call(command(DriverCommand::Kind::Reset));
  ASSERT_TRUE(reset.success) << reset.message;
  ASSERT_EQ(recorder.outcomes.size(), 1u);
  EXPECT_EQ(recorder.outcomes[0].phase, Phase::Stopped);
  EXPECT_EQ(recorder.outcomes[0].message, "stopped by ~reset");
  driver->stop();
}

TEST_F(CommandDriverTest, ARefusedStepStartsNoRunAndTheRequestsCommandWinsOverATopicsBeforeIt)
{
  Recorder recorder;
  auto driver = makeDriver(recorder);
  const DriverReply refused = driver->call(step(5, 3.0));
  EXPECT_FALSE(refused.success);
  // By the request's field, the value as given (it said "velocity_mps: 1" for 1.0000001).
  EXPECT_EQ(refused.message, "refused: command_velocity_mps: 3 is outside the allowed range [-1, 1]");
  EXPECT_EQ(driver->call(step(5, 1.0000001)).message,
            "refused: command_velocity_mps: 1.0000001 is outside the allowed range [-1, 1]");
  EXPECT_EQ(driver->call(step(5, std::nan(""))).message.rfind("refused: command_velocity_mps: NaN is not allowed", 0), 0u);
  EXPECT_EQ(driver->status().phase, Phase::Ready);
  EXPECT_EQ(driver->status().run_id, 0u);
  EXPECT_TRUE(recorder.started.empty());
  ASSERT_TRUE(driver->call(step(3)).success);  // a run, held at its start
  driver->driveCommand(0.05);                   // on the topic, not yet taken ...
  const DriverReply moved = driver->call(step(10, 0.01));  // ... and the request's own command
  ASSERT_TRUE(moved.success);
  const double dt = driver->status().snapshot.time_step_s;
  EXPECT_NEAR(moved.displacement_m, 10 * dt * 0.01, 1e-15);
  ASSERT_EQ(recorder.commands.size(), 1u);
  EXPECT_EQ(recorder.commands[0].velocity_mps, 0.01);
  driver->stop();
}

TEST_F(CommandDriverTest, AResumedRunsCommandLogStartsAtItsStart)
{
  const std::string path = "/tmp/ridge_driver_resume_" + std::to_string(getpid()) + ".ckpt";
  DriverOptions options;
  options.checkpoint_file = path;
  std::vector<VelocityCommand> before;
  {
    Recorder recorder;
    auto driver = makeDriver(recorder, options);
    ASSERT_TRUE(driver->call(step(5, 0.01)).success);
    ASSERT_TRUE(driver->call(step(5, 0.02)).success);
    ASSERT_TRUE(driver->call(command(DriverCommand::Kind::SaveCheckpoint)).success);
    driver->stop();
    before = recorder.commands;
  }
  ASSERT_EQ(before.size(), 2u);
  Recorder recorder;
  RunDriver resumed(options, config_, keel_, std::make_unique<NodeCheckpoint>(readNodeCheckpoint(path)), recorder);
  resumed.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (resumed.status().phase != Phase::Paused && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(resumed.call(step(5, 0.03)).success);
  resumed.stop();
  std::remove(path.c_str());
  ASSERT_EQ(recorder.commands.size(), 3u);  // the two before the save, then the new one
  EXPECT_EQ(recorder.commands[0].time_s, before[0].time_s);
  EXPECT_EQ(recorder.commands[1].velocity_mps, 0.02);
  EXPECT_EQ(recorder.commands[2].velocity_mps, 0.03);
}

TEST_F(DriverTest, AnInternalErrorStopsTheEngineAndTellsTheListener)
{
  config_.keel().drive.command_timeout_s = 0.0;  // past the config's checks: the run cannot be made
  Recorder recorder;
  RunDriver driver(DriverOptions{}, config_, keel_, nullptr, recorder);
  driver.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!driver.failed() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(driver.failed());
  {
    std::lock_guard<std::mutex> lock(recorder.mutex);
    ASSERT_EQ(recorder.failures.size(), 1u);
    EXPECT_NE(recorder.failures[0].find("stopped on an internal error: DriveMotion"), std::string::npos)
        << recorder.failures[0];
  }
  EXPECT_EQ(driver.status().phase, Phase::Failed);
  const DriverReply late = driver.call(command(DriverCommand::Kind::Start), std::chrono::seconds(5));
  EXPECT_FALSE(late.success);
  driver.stop();
}

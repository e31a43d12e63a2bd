#include "run_driver.h"

#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/engine/packing.h"

namespace ice_ridge_dem::node
{
namespace
{
using WallClock = std::chrono::steady_clock;

double secondsBetween(WallClock::time_point a, WallClock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

/// The wall time of one slice of steps: commands wait at most this long (and a step).
constexpr double kSliceS = 0.02;
}  // namespace

std::optional<std::string> checkRealTimeFactor(double factor, const std::string& name)
{
  if (factor == 0.0 || (factor >= 1e-3 && factor <= 1e6))
    return std::nullopt;
  if (std::isnan(factor))
    return name + ": NaN is not allowed (0, as fast as possible, or [0.001, 1e+06])";
  return name + ": " + shortestNumber(factor) + " is outside the allowed values 0 (as fast as possible) or [0.001, 1e+06]";
}

RunDriver::RunDriver(const DriverOptions& options, RunConfig config, KeelFile keel_file,
                     std::unique_ptr<NodeCheckpoint> resume, RunListener& listener)
  : options_(options)
  , listener_(listener)
  , keel_file_(std::move(keel_file))
  , config_(resume ? resume->config : std::move(config))
  , real_time_factor_(options.real_time_factor)
  , resume_(std::move(resume))
{
}

void RunDriver::setRealTimeFactor(double factor)
{
  real_time_factor_ = factor;
  pace_reset_ = true;
  wake_.notify_all();
}

void RunDriver::setMessage(const std::string& message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  message_ = message;
}

RunDriver::~RunDriver()
{
  stop();
}

void RunDriver::start()
{
  engine_ = std::thread([this] { engineLoop(); });
}

void RunDriver::stop()
{
  shutdown_ = true;
  wake_.notify_all();
  if (engine_.joinable())
    engine_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  for (Pending& p : queue_)
    p.reply.set_value(DriverReply{ false, "refused: the node is shutting down" });
  queue_.clear();
}

std::future<DriverReply> RunDriver::submit(const DriverCommand& command)
{
  uint64_t id = 0;
  return submit(command, id);
}

std::future<DriverReply> RunDriver::submit(const DriverCommand& command, uint64_t& id)
{
  std::lock_guard<std::mutex> lock(mutex_);
  id = next_command_id_++;
  queue_.push_back(Pending{ id, command, {} });
  std::future<DriverReply> reply = queue_.back().reply.get_future();
  if (shutdown_)
  {
    queue_.back().reply.set_value(DriverReply{ false, "refused: the node is shutting down" });
    queue_.pop_back();
  }
  work_ = true;
  wake_.notify_all();
  return reply;
}

DriverReply RunDriver::call(const DriverCommand& command, std::chrono::milliseconds timeout)
{
  uint64_t id = 0;
  std::future<DriverReply> reply = submit(command, id);
  if (reply.wait_for(timeout) == std::future_status::ready)
    return reply.get();
  {
    // Not begun yet: withdrawn, so that a late start does not surprise the caller.
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (it->id == id)
      {
        queue_.erase(it);
        return DriverReply{ false, "not done: the engine did not come to it within " +
                                       std::to_string(timeout.count() / 1000) + " s; withdrawn" };
      }
  }
  reply.wait();  // begun: its answer is on the way
  return reply.get();
}

void RunDriver::driveCommand(double velocity_mps)
{
  std::lock_guard<std::mutex> lock(mutex_);
  drive_pending_ = velocity_mps;
  work_ = true;
}

void RunDriver::markersDue()
{
  markers_due_ = true;
  wake_.notify_all();
}

RunDriver::Status RunDriver::status() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  Status s;
  s.snapshot = snapshot_;
  s.phase = phase_;
  s.message = message_;
  s.run_id = run_id_;
  s.bonds = config_.keel().bond;
  s.velocity_mps = config_.velocityMps();
  s.travel_m = config_.travelM();
  s.commands_refused = commands_refused_;
  return s;
}

RunConfig RunDriver::config() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return config_;
}

bool RunDriver::apply(PhaseEvent event, std::string* reason)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const PhaseTransition t = nextPhase(phase_, event);
  if (t.accepted)
    phase_ = t.phase;
  else if (reason)
    *reason = t.reason;
  return t.accepted;
}

void RunDriver::setPhase(Phase phase, const std::string& message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = phase;
  message_ = message;
}

double RunDriver::clockS() const
{
  return clock_offset_s_ + (run_ ? run_->world().timeS() : packing_time_s_);
}

DriverReply RunDriver::replyOf(bool success, const std::string& message) const
{
  DriverReply r;
  r.success = success;
  r.message = message;
  std::lock_guard<std::mutex> lock(mutex_);
  r.run_id = run_id_;
  if (run_)
  {
    r.sim_time_s = run_->world().timeS();
    r.force_n = std::isfinite(run_->forceN()) ? run_->forceN() : 0.0;
    r.displacement_m = run_->displacementM();
    r.step = run_->world().stepCount();
  }
  return r;
}

void RunDriver::updateSnapshot()
{
  EngineSnapshot s;
  s.clock_s = clockS();
  if (run_)
  {
    const World& world = run_->world();
    s.sim_time_s = world.timeS();
    s.step = world.stepCount();
    s.time_step_s = world.timeStepS();
    s.particle_count = static_cast<uint32_t>(world.particles().size());
    s.bond_count = static_cast<uint32_t>(world.pairBonds().size() + world.wallBonds().size());
    s.displacement_m = run_->displacementM();
    s.force_n = std::isfinite(run_->forceN()) ? run_->forceN() : 0.0;
    s.bonds_broken = static_cast<uint32_t>(world.bondCounts().broken);
    s.has_body = true;
    s.body_position_m = run_->bodyPositionM();
    s.gravity_mps2 = world.settings().gravity_mps2;
    s.water = world.settings().water;
    s.drive_mode = run_->drive().mode();
  }
  else
  {
    s.sim_time_s = packing_time_s_;
    s.gravity_mps2 = WorldSettings().gravity_mps2;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!run_)
  {
    // Packing: the physics the run will have are the config's (it said gravity 0 and no water),
    // read here under the lock rather than from a copy of the whole config at every report.
    s.water = config_.keel().water;
    s.drive_mode = config_.keel().drive.mode;
  }
  snapshot_ = s;
}

void RunDriver::engineLoop()
{
  try
  {
    if (resume_)
      adoptCheckpoint(*resume_);
    else
      prepareKeel();
    resume_.reset();
    while (!stopping())
      turn();
  }
  catch (const PackingCancelled&)
  {
    // shutting down
  }
  catch (const std::exception& e)
  {
    // The run under way ends as failed (its goal and bag are answered), the commands still to
    // come are refused, and the node is told to shut down.
    const std::string why = std::string("stopped on an internal error: ") + e.what();
    failed_ = true;
    shutdown_ = true;
    setPhase(Phase::Failed, why);
    try
    {
      endRun();
    }
    catch (const std::exception&)
    {
      // the run's result cannot be read: its end goes unanswered
    }
    listener_.onFailed(why);
    return;
  }
  if (run_active_)
  {
    // A clean shutdown ends the run under way as it stands (its bag and goal are answered).
    Phase phase = Phase::Stopped;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      phase = phase_;
    }
    if (phase == Phase::Running || phase == Phase::Paused)
      setPhase(Phase::Stopped, "stopped: the node shut down");
    endRun();
  }
}

// One turn of the engine loop: the commands that came, a slice of steps when running, otherwise
// a wait for a command, the marker timer or shutdown.
void RunDriver::turn()
{
  serveQueue();
  if (reset_pending_)
  {
    reset_pending_ = false;
    prepareKeel();
    return;
  }
  Phase phase = Phase::Packing;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase = phase_;
  }
  if (phase == Phase::Running)
    advance();
  else
  {
    waitForWork(std::chrono::milliseconds(100));
    pace_wall_ = WallClock::now();  // a pause earns no credit for a later burst
    pace_sim_s_ = run_ ? run_->world().timeS() : 0.0;
  }
  updateSnapshot();
  if (markers_due_.exchange(false))
    listener_.onMarkers(run_.get(), run_serial_, break_places_, clockS());
}

void RunDriver::waitForWork(std::chrono::milliseconds timeout)
{
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, timeout, [this] { return !queue_.empty() || shutdown_ || markers_due_; });
}

void RunDriver::serveQueue(bool steps_too)
{
  while (!stopping())
  {
    Pending pending;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.empty())
      {
        work_ = drive_pending_.has_value();
        return;
      }
      // Between the steps of a paced run a ~step waits for the next turn, which serves it (a
      // step cannot run inside a step). Within a ~step one is served, and so refused at once:
      // left at the front, it held every command behind it until the first one ended.
      if (!steps_too && !stepping_ && queue_.front().command.kind == DriverCommand::Kind::Step)
        return;
      pending = std::move(queue_.front());
      queue_.pop_front();
    }
    DriverReply reply;
    try
    {
      reply = serve(pending.command);
    }
    catch (const std::exception& e)
    {
      pending.reply.set_value(DriverReply{ false, std::string("the engine stopped on an internal error: ") + e.what() });
      throw;
    }
    updateSnapshot();  // once answered, status() is the state the answer left (a pause's last step)
    pending.reply.set_value(reply);
  }
}

DriverReply RunDriver::serve(const DriverCommand& c)
{
  using Kind = DriverCommand::Kind;
  std::string reason;
  switch (c.kind)
  {
    case Kind::Start:
      return start(c);
    case Kind::Stop:
      if (c.goal != 0 && (c.goal != run_goal_ || !run_active_))
        return replyOf(false, "not stopped: the run of that goal has ended");
      if (!apply(PhaseEvent::Stop, &reason))
        return replyOf(false, reason);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        message_ = c.reason.empty() ? "stopped by ~stop_punch" : c.reason;
      }
      endRun();
      return replyOf(true, std::string(config_.name()) + " run " + std::to_string(run_id_) + " stopped");
    case Kind::Pause:
      return apply(PhaseEvent::Pause, &reason) ? replyOf(true, "paused") : replyOf(false, reason);
    case Kind::Resume:
      if (!apply(PhaseEvent::Resume, &reason))
        return replyOf(false, reason);
      pace_wall_ = WallClock::now();
      pace_sim_s_ = run_ ? run_->world().timeS() : 0.0;
      return replyOf(true, "resumed");
    case Kind::Reset:
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (const PhaseTransition t = nextPhase(phase_, PhaseEvent::Reset); !t.accepted)
          return DriverReply{ false, t.reason, run_id_ };
      }
      if (run_active_)
      {
        setPhase(Phase::Stopped, "stopped by ~reset");
        endRun();
      }
      reset_pending_ = true;
      uint64_t seed = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        phase_ = Phase::Packing;
        message_ = "packing a new keel";
        seed = config_.keel().seed;
      }
      return replyOf(true, "packing a new keel from the config (seed " + std::to_string(seed) + ")");
    }
    case Kind::SetParams:
    {
      const DriverReply reply = setParams(c);
      if (!c.report_as.empty())
      {
        std::lock_guard<std::mutex> lock(mutex_);
        message_ = reply.success ? c.report_as + ": parameters set for the next run" : c.report_as + " " + reply.message;
      }
      return reply;
    }
    case Kind::SaveCheckpoint:
      return saveCheckpoint();
    case Kind::Step:
      return stepLockstep(c);
  }
  return replyOf(false, "unknown command");
}

DriverReply RunDriver::setParams(const DriverCommand& c)
{
  std::string reason;
  if (!apply(PhaseEvent::ChangeBonds, &reason))
    return replyOf(false, reason);
  if (!c.invalid.empty())
    return replyOf(false, "refused: " + c.invalid + "; nothing changed");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (c.set_motion)
      if (const auto error = config_.checkMotion(c.velocity_mps, c.travel_m, c.motion_names))
        return DriverReply{ false, "refused: " + *error + "; nothing changed", run_id_ };
    if (c.bonds)
      config_.keel().bond = *c.bonds;
    if (c.set_motion)
      config_.setMotion(c.velocity_mps, c.travel_m);
    message_ = "parameters set for the next run";
  }
  if (c.bonds)
  {
    makeRun();  // the keel bonded anew: the markers and a checkpoint show the new bonds
    publishRunInfo();
    return replyOf(true, "bond parameters set; the keel is bonded anew for the next " + std::string(config_.name()) +
                             " run");
  }
  return replyOf(true, "velocity and travel set for the next " + std::string(config_.name()) + " run");
}

DriverReply RunDriver::start(const DriverCommand& c, bool paused)
{
  double velocity = 0.0, travel = 0.0;
  Phase phase = Phase::Packing;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase = phase_;
    if (phase == Phase::Packing)  // the phase machine's words, before any value is looked at
      return DriverReply{ false, nextPhase(phase_, PhaseEvent::Start).reason, run_id_ };
    velocity = c.velocity_mps == 0.0 ? config_.velocityMps() : c.velocity_mps;
    travel = c.travel_m == 0.0 ? config_.travelM() : c.travel_m;
    if (const auto error = config_.checkMotion(velocity, travel))
      return DriverReply{ false, "refused: " + *error + " (0 keeps the config's value)", run_id_ };
  }
  if (c.replace && (phase == Phase::Running || phase == Phase::Paused))
  {
    apply(PhaseEvent::Stop);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      message_ = "stopped: replaced by a new ~punch goal";
    }
    endRun(true);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const PhaseTransition t = nextPhase(phase_, PhaseEvent::Start); !t.accepted)
      return DriverReply{ false, t.reason, run_id_ };
    config_.setMotion(velocity, travel);
  }
  makeRun();
  publishRunInfo();
  {
    // The new run's phase and id with its snapshot, at once.
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = paused ? Phase::Paused : Phase::Running;
    message_ = paused ? "paused at the start (~step advances it)" : "running";
    ++run_id_;
    commands_refused_ = 0;
    drive_pending_.reset();  // a command sent before the run does not move it at its start
  }
  updateSnapshot();
  run_goal_ = c.goal;
  run_active_ = true;
  refusal_logged_ = false;
  listener_.onRunStarted(run_id_);
  // The run's first sample (t = 0), as ridge_dem's force.csv begins with it.
  const DrivenSample& first = run_->history().front();
  listener_.onSample(*run_, first, nullptr, clockS(), run_id_, paused ? Phase::Paused : Phase::Running);
  samples_published_ = 1;
  openVtkSeries(true);
  writeVtkSample(first);
  pace_wall_ = WallClock::now();
  pace_sim_s_ = 0.0;
  std::ostringstream m;
  m << config_.name() << " run " << run_id_ << " started at " << config_.velocityMps() << " m/s to "
    << config_.travelM() << " m (drive " << driveModeName(config_.keel().drive.mode) << ")"
    << (paused ? ", paused" : "");
  return replyOf(true, m.str());
}

// A new run of the config in force on the keel, bonds formed; the clock goes on from the last,
// one step on: the new run's start is a new stamp, so that its body's pose there (back at the
// start) does not share a stamp with the last run's end (tf2 drops such a second pose).
void RunDriver::makeRun()
{
  if (run_)
    clock_offset_s_ += run_->world().timeS() + run_->world().timeStepS();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_config_ = config_;
  }
  run_ = std::make_unique<DrivenRun>(run_config_.makeRun(keel_));
  ++run_serial_;
  break_places_.clear();
  samples_published_ = run_->history().size();
  commands_logged_ = run_->drive().commandsTaken().size();
  next_clock_s_ = 0.0;
  updateSnapshot();
}

void RunDriver::prepareKeel()
{
  RunConfig config = this->config();
  if (run_)
    clock_offset_s_ += run_->world().timeS();
  run_.reset();
  packing_time_s_ = 0.0;
  next_clock_s_ = 0.0;
  updateSnapshot();
  const PunchSpec& spec = config.keel();
  if (!keel_file_.empty())
  {
    listener_.onLog(false, "the keel of packing.file " + config.packingFile() + " (" +
                               std::to_string(keel_file_.blockCount()) + " blocks)");
    keel_ = describeKeel(spec, keel_file_.blocks, keel_file_.slabs);  // as ridge_dem takes it: checked at start, at rest
    keel_.settled = true;
  }
  else
  {
    listener_.onLog(false, "packing " + std::to_string(keelBlockCount(spec)) + " blocks (seed " +
                               std::to_string(spec.seed) + ")...");
    keel_ = packKeel(spec, [this](double t) {
      packing_time_s_ = t;
      if (t >= next_clock_s_)
      {
        listener_.onClock(clockS());
        updateSnapshot();
        next_clock_s_ = t + options_.clock_interval_s;
      }
      if (work_)
        serveQueue();  // every command is refused while packing, at once
      return !stopping();
    });
  }
  clock_offset_s_ += packing_time_s_;
  packing_time_s_ = 0.0;
  makeRun();  // bonds formed: the ready keel as it will start
  std::ostringstream ready;
  ready << "keel ready: " << keel_.blockCount() << " blocks, thickness " << keel_.thickness_m << " m, porosity "
        << keel_.porosity << ", " << run_->bondsFormed() << " bonds";
  listener_.onLog(false, ready.str());
  publishRunInfo();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = nextPhase(phase_, PhaseEvent::KeelReady).phase;
    message_ = "keel ready";
  }
  if (options_.autostart)
    start(DriverCommand{});
}

// run_info: the seed, the keel and the resolved config of the run to come (or under way).
void RunDriver::publishRunInfo()
{
  std::ostringstream yaml;
  yaml << "seed: " << run_config_.keel().seed << "\nscenario: " << run_config_.name() << "\nkeel: {blocks: "
       << keel_.blockCount() << ", thickness_m: " << keel_.thickness_m << ", porosity: " << keel_.porosity
       << "}\nconfig_file: " << options_.config_file << "\nconfig:\n";
  YAML::Emitter emitter;
  emitter << run_config_.toYaml();
  std::istringstream lines(emitter.c_str());
  for (std::string line; std::getline(lines, line);)
    yaml << "  " << line << "\n";
  listener_.onRunInfo(yaml.str());
}

// The run of a checkpoint, taken over as it was saved: its phase (a running run runs on at once,
// a paused one waits for ~pause false), run id, clock and samples.
void RunDriver::adoptCheckpoint(NodeCheckpoint& checkpoint)
{
  const NodeRunState& s = checkpoint.state;
  keel_ = checkpoint.keel;
  run_config_ = checkpoint.runConfig();
  run_ = std::move(checkpoint.run);
  ++run_serial_;
  clock_offset_s_ = s.clock_offset_s;
  next_clock_s_ = s.next_clock_s;
  break_places_ = s.break_places;
  samples_published_ = run_->history().size();
  pace_wall_ = WallClock::now();
  pace_sim_s_ = run_->world().timeS();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = s.phase;  // as saved: the phase machine has no event for a restart
    run_id_ = s.run_id;
    message_ = "resumed from " + options_.checkpoint_file;
  }
  updateSnapshot();
  std::ostringstream line;
  line << "resumed " << run_config_.name() << " run " << s.run_id << " (" << phaseName(s.phase) << ") from "
       << options_.checkpoint_file << " at step " << run_->world().stepCount() << ", t = " << run_->world().timeS()
       << " s, d = " << run_->displacementM() << " m";
  listener_.onLog(false, line.str());
  publishRunInfo();
  commands_logged_ = 0;
  if (s.run_active)
  {
    run_active_ = true;
    openVtkSeries(false);
    listener_.onRunStarted(s.run_id);
    logCommands();  // the log holds the run's commands from its start, those before the save too
  }
  else
    commands_logged_ = run_->drive().commandsTaken().size();
}

// Saves the run between two steps to the checkpoint file.
DriverReply RunDriver::saveCheckpoint()
{
  std::string reason;
  if (options_.checkpoint_file.empty())
    return replyOf(false, "refused: no file to save to: start the node with the parameter ~checkpoint "
                          "(_checkpoint:=FILE)");
  if (!apply(PhaseEvent::SaveCheckpoint, &reason))
    return replyOf(false, reason);
  NodeRunState state;
  RunConfig config;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state.phase = phase_;
    state.run_id = run_id_;
    config = config_;
  }
  state.run_active = run_active_;
  state.clock_offset_s = clock_offset_s_;
  state.next_clock_s = next_clock_s_;
  state.run_velocity_mps = run_config_.velocityMps();
  state.run_travel_m = run_config_.travelM();
  state.break_places = break_places_;
  try
  {
    writeCheckpointFile(options_.checkpoint_file, nodeCheckpointPayload(config, keel_, *run_, state));
  }
  catch (const std::exception& e)
  {
    return replyOf(false, std::string("not saved: ") + e.what());
  }
  std::ostringstream message;
  const double displacement_m = run_->displacementM() + 0.0;  // 0, not -0, at rest
  message << "saved run " << state.run_id << " (" << phaseName(state.phase) << ") at step "
          << run_->world().stepCount() << ", t = " << run_->world().timeS() << " s, d = " << displacement_m
          << " m, to " << options_.checkpoint_file;
  return replyOf(true, message.str());
}

// The end of a run (done, stopped or failed): its result for the listener (the bag closes, the
// goal is answered).
void RunDriver::endRun(bool replaced)
{
  if (!run_active_)
    return;
  run_active_ = false;
  RunOutcome outcome;
  outcome.replaced = replaced;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    outcome.run_id = run_id_;
    outcome.phase = phase_;
    outcome.message = message_;
  }
  outcome.goal = run_goal_;
  run_goal_ = 0;
  if (run_)
  {
    outcome.peak_force_n = run_->peakForceN();
    outcome.displacement_at_peak_m = run_->displacementAtPeakM();
    if (run_config_.classifiesFailure())
      outcome.failure_mode = failureModeName(classifyFailure(run_->history(), run_->bondsFormed()));
    outcome.bonds_broken = static_cast<uint32_t>(run_->world().bondCounts().broken);
  }
  updateSnapshot();
  listener_.onRunEnded(outcome);
}

void RunDriver::openVtkSeries(bool fresh)
{
  vtk_.reset();
  vtk_times_s_.clear();
  next_vtk_s_ = 0.0;
  if (options_.vtk_dir.empty())
    return;
  const std::string dir = options_.vtk_dir + "/run" + std::to_string(run_id_);
  try
  {
    vtk_ = std::make_unique<VtkSeries>(dir);
    if (fresh)
      vtk_->clear();
  }
  catch (const std::exception& e)
  {
    listener_.onLog(true, "~vtk_dir: " + std::string(e.what()) + "; run " + std::to_string(run_id_) +
                              " goes on without its VTK series");
    vtk_.reset();
    return;
  }
  if (!fresh)  // the sets the process before wrote, at the times the interval rule gave them
    for (const DrivenSample& sample : run_->history())
      if (sample.time_s >= next_vtk_s_ - 1e-12)
      {
        vtk_times_s_.push_back(sample.time_s);
        next_vtk_s_ = sample.time_s + options_.vtk_interval_s;
      }
}

void RunDriver::writeVtkSample(const DrivenSample& sample)
{
  if (!vtk_ || sample.time_s < next_vtk_s_ - 1e-12)
    return;
  try
  {
    vtk_->write(vtk_times_s_.size(), run_->world());
    vtk_times_s_.push_back(sample.time_s);
    vtk_->writeCollection(vtk_times_s_);
    next_vtk_s_ = sample.time_s + options_.vtk_interval_s;
  }
  catch (const std::exception& e)  // a full disk: the run goes on, its series stops here
  {
    listener_.onLog(true, "~vtk_dir: " + std::string(e.what()) + "; run " + std::to_string(run_id_) +
                              "'s VTK series stops at t = " + shortestNumber(sample.time_s) + " s");
    vtk_.reset();
  }
}

void RunDriver::takeDriveCommand()
{
  std::optional<double> velocity;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(velocity, drive_pending_);
    work_ = !queue_.empty();
  }
  if (!velocity)
    return;
  if (const auto refused = run_->command(*velocity))
  {
    uint64_t count = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count = ++commands_refused_;
    }
    if (!refusal_logged_)
      listener_.onLog(true, "~drive/command refused (logged once a run; " + std::to_string(count) +
                                " so far): " + *refused);
    refusal_logged_ = true;
    return;
  }
  logCommands();
}

void RunDriver::logCommands()
{
  const std::vector<VelocityCommand>& taken = run_->drive().commandsTaken();
  for (; commands_logged_ < taken.size(); ++commands_logged_)
    listener_.onCommandTaken(run_id_, taken[commands_logged_]);
}

bool RunDriver::stepOnce()
{
  if (work_)
  {
    takeDriveCommand();
    if (!stepping_)
      serveQueue(false);
    std::lock_guard<std::mutex> lock(mutex_);
    if (stepping_ ? phase_ != Phase::Paused : phase_ != Phase::Running)
      return false;  // paused or stopped by a command just served
  }
  try
  {
    run_->step();
  }
  catch (const InstabilityError& e)
  {
    listener_.onLog(true, e.what());
    if (apply(PhaseEvent::Unstable))
      setPhase(Phase::Failed, e.what());
    endRun();
    return false;
  }
  logCommands();  // a replayed command file's, taken in the step
  const World& world = run_->world();
  if (world.brokenBonds().size() != break_places_.size())
    appendBreakPlaces(world, break_places_);  // where they broke: before the blocks move on
  const double t = world.timeS();
  if (t >= next_clock_s_)
  {
    listener_.onClock(clockS());
    next_clock_s_ = t + options_.clock_interval_s;
  }
  Phase phase = Phase::Running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase = phase_;
  }
  const std::vector<DrivenSample>& history = run_->history();
  for (; samples_published_ < history.size(); ++samples_published_)
  {
    listener_.onSample(*run_, history[samples_published_],
                       samples_published_ > 0 ? &history[samples_published_ - 1] : nullptr, clockS(), run_id_,
                       run_->finished() ? Phase::Done : phase);
    if (samples_published_ + 1 == history.size())  // the world is at this sample's state
      writeVtkSample(history[samples_published_]);
  }
  if (run_->finished())
  {
    if (apply(PhaseEvent::Finished))
    {
      std::lock_guard<std::mutex> lock(mutex_);
      message_ = run_->drive().travelledM() >= run_->drive().travelM() - 1e-12 ? "reached the final displacement"
                                                                               : "the command file ended";
    }
    endRun();
    return false;
  }
  return true;
}

// Holds the run to the real-time factor: when the simulation is ahead of the wall clock times the
// factor, wait (at most a slice, so that commands are served).
void RunDriver::pace()
{
  const double factor = real_time_factor_;
  const double ahead_s = run_->world().timeS() - pace_sim_s_ - factor * secondsBetween(pace_wall_, WallClock::now());
  if (ahead_s <= 0.0)
    return;
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(std::min(kSliceS, ahead_s / factor)),
                 [this] { return !queue_.empty() || shutdown_ || markers_due_ || drive_pending_.has_value(); });
}

// Steps the run for about a slice of wall time, paced to the real-time factor.
void RunDriver::advance()
{
  const auto start = WallClock::now();
  const double factor = real_time_factor_;
  if (pace_reset_.exchange(false))
  {
    pace_wall_ = start;  // a new pace counts from now
    pace_sim_s_ = run_->world().timeS();
  }
  if (factor > 0.0 &&
      pace_sim_s_ + factor * secondsBetween(pace_wall_, start) > run_->world().timeS() + 0.5 * factor)
  {
    pace_wall_ = start;  // slower than the factor by half a second: no burst to catch up later
    pace_sim_s_ = run_->world().timeS();
  }
  while (secondsBetween(start, WallClock::now()) < kSliceS && !stopping())
  {
    if (factor > 0.0 && run_->world().timeS() >= pace_sim_s_ + factor * secondsBetween(pace_wall_, WallClock::now()))
    {
      pace();
      break;
    }
    if (!stepOnce())
      break;
    std::lock_guard<std::mutex> lock(mutex_);
    if (phase_ != Phase::Running)
      break;  // paused meanwhile
  }
}

// ~step: exactly the steps asked for (or as many as reach duration_s), unpaced, on a paused run
// (a new one, held at its start, on a ready keel), which then holds paused. Commands that come meanwhile are served between slices (a stop ends
// the steps early); a drive command of the request is taken before the first step.
DriverReply RunDriver::stepLockstep(const DriverCommand& c)
{
  if (stepping_)
    return replyOf(false, "refused: another ~step is under way");
  Phase phase_before = Phase::Packing;
  PhaseTransition transition;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_before = phase_;
    transition = nextPhase(phase_, PhaseEvent::Step);
  }
  if (!transition.accepted)
    return replyOf(false, transition.reason);  // with the run's state, as every other answer
  const bool by_steps = c.steps > 0;
  if (by_steps == (c.duration_s != 0.0))
    return replyOf(false, "refused: give one of steps (in [1, " + std::to_string(kMaxLockstepSteps) +
                              "]) and duration_s (> 0 s), the other 0");
  const double dt = run_->world().timeStepS();
  const double max_duration_s = static_cast<double>(kMaxLockstepSteps) * dt;
  uint64_t steps = c.steps;
  if (by_steps && steps > kMaxLockstepSteps)
    return replyOf(false, "refused: steps: " + std::to_string(steps) + " is outside the allowed range [1, " +
                              std::to_string(kMaxLockstepSteps) + "]");
  if (!by_steps)
  {
    if (auto e = outsideRange("duration_s", c.duration_s, Range{ 0.0, max_duration_s, true, false, false }))
      return replyOf(false, "refused: " + *e + " (" + std::to_string(kMaxLockstepSteps) + " steps of " +
                                std::to_string(dt) + " s)");
    // As many steps as reach the duration: the last may pass it by less than a step.
    steps = static_cast<uint64_t>(std::ceil(c.duration_s / dt - 1e-9));
    steps = std::max<uint64_t>(steps, 1);
  }
  if (c.drive_velocity_mps)
  {
    // Checked before anything changes: a refused request starts no run.
    std::optional<std::string> refused;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const DriveSettings& drive = (phase_before == Phase::Paused ? run_config_ : config_).keel().drive;
      // The mode first (a command of 0 is in range), then the value by the request's field name.
      refused = checkDriveCommand(drive, 0.0);
      if (!refused)
        refused = outsideRange("command_velocity_mps", *c.drive_velocity_mps,
                               Range::closed(-drive.max_command_speed_mps, drive.max_command_speed_mps));
    }
    if (refused)
      return replyOf(false, "refused: " + *refused);
  }
  if (phase_before != Phase::Paused)
  {
    // A ready keel (or a run that ended): a new run of the config's velocity and travel, held
    // at its start, as start_punch would start it.
    const DriverReply started = start(DriverCommand{}, true);
    if (!started.success)
      return started;
  }
  if (c.drive_velocity_mps)
  {
    run_->command(*c.drive_velocity_mps);  // checked above
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drive_pending_.reset();  // the request's command is the one in force, not a topic's before it
    }
    logCommands();
  }
  stepping_ = true;
  uint64_t taken = 0;
  auto slice_start = WallClock::now();
  while (taken < steps && !stopping())
  {
    if (!stepOnce())
      break;
    ++taken;
    if (secondsBetween(slice_start, WallClock::now()) >= kSliceS)
    {
      serveQueue(false);  // other commands, between slices (a ~step waits for this one's end)
      updateSnapshot();
      if (markers_due_.exchange(false))
        listener_.onMarkers(run_.get(), run_serial_, break_places_, clockS());
      slice_start = WallClock::now();
      std::lock_guard<std::mutex> lock(mutex_);
      if (phase_ != Phase::Paused)
        break;
    }
  }
  stepping_ = false;
  updateSnapshot();
  Phase phase = Phase::Paused;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase = phase_;
  }
  std::ostringstream m;
  m << "took " << taken << " of " << steps << " steps; t = " << run_->world().timeS() << " s, phase "
    << phaseName(phase);
  return replyOf(phase == Phase::Paused || (phase == Phase::Done && taken > 0), m.str());
}
}  // namespace ice_ridge_dem::node

#include "sim_node.h"

#include <cmath>
#include <sstream>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.h"
#include "ice_ridge_dem/BondState.h"
#include "ice_ridge_dem/engine/checkpoint_file.h"
#include "ice_ridge_dem/IndenterForce.h"
#include "ice_ridge_dem/SimStatus.h"

namespace ice_ridge_dem::node
{
namespace
{
std_msgs::Header headerOfStamp(const ros::Time& stamp, const std::string& frame)
{
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = frame;
  return header;
}

double secondsBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

bool SimNode::apply(PhaseEvent event, std::string* reason)
{
  const PhaseTransition t = nextPhase(phase_, event);
  if (t.accepted)
    phase_ = t.phase;
  else if (reason)
    *reason = t.reason;
  return t.accepted;
}

SimNode::SimNode(ros::NodeHandle& nh, const NodeOptions& options, const PunchConfig& config,
                 std::vector<ParticleSpec> keel_file, std::unique_ptr<NodeCheckpoint> resume,
                 std::optional<StructureConfig> structure)
  : options_(options)
  , world_frame_(options.frame_prefix + "world")
  , indenter_frame_(options.frame_prefix + "indenter")
  , section_frame_(options.frame_prefix + "section")
  , structure_frame_(options.frame_prefix + "structure")
  , structure_config_(std::move(structure))
  , keel_file_(std::move(keel_file))
  , config_(resume ? resume->config : config)
  , resume_(std::move(resume))
{
  ros::NodeHandle root;
  force_pub_ = nh.advertise<IndenterForce>("indenter/force", 100);
  wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("indenter/wrench", 100);
  if (isStructure())  // a structure config: its load, and no indenter topics' messages
  {
    structure_force_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("structure/force", 100);
    structure_load_pub_ = nh.advertise<IndenterForce>("structure/load", 100);
  }
  bonds_pub_ = nh.advertise<BondState>("bonds/state", 100);
  // Latched: markers are sent only when the world changed, and a late subscriber still sees it.
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  section_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("section/markers", 1, true);
  status_pub_ = nh.advertise<SimStatus>("status", 10);
  run_info_pub_ = nh.advertise<std_msgs::String>("run_info", 1, true);
  if (options_.publish_clock)
    clock_pub_ = root.advertise<rosgraph_msgs::Clock>("/clock", 10);
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  static_tf_->sendTransform(sectionTransform(options_.section, ros::Time(0), world_frame_, section_frame_));
  services_.push_back(nh.advertiseService("set_bond_params", &SimNode::setBondParams, this));
  services_.push_back(nh.advertiseService("get_bond_params", &SimNode::getBondParams, this));
  services_.push_back(nh.advertiseService("start_punch", &SimNode::startPunch, this));
  services_.push_back(nh.advertiseService("stop_punch", &SimNode::stopPunch, this));
  services_.push_back(nh.advertiseService("reset", &SimNode::reset, this));
  services_.push_back(nh.advertiseService("pause", &SimNode::pause, this));
  services_.push_back(nh.advertiseService("save_checkpoint", &SimNode::saveCheckpoint, this));
  punch_action_ = std::make_unique<actionlib::SimpleActionServer<PunchAction>>(nh, "punch", false);
  punch_action_->registerGoalCallback([this] { onPunchGoal(); });
  punch_action_->registerPreemptCallback([this] { onPunchPreempt(); });
  punch_action_->start();
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(root, nh);
  diagnostics_->setHardwareID("ridge_sim_node");
  diagnostics_->add("simulation", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    EngineSnapshot snapshot;
    Phase phase = Phase::Packing;
    std::string message;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      snapshot = snapshot_;
      phase = phase_;
      message = message_;
    }
    fillDiagnostics(status, snapshot, phase, message, status_rtf_, options_.real_time_factor, wall_s_per_step_);
  });
  // dynamic_reconfigure on the node's name: first the config's values, then the callback.
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<RidgeSimConfig>>(reconfigure_mutex_, nh);
  reconfigure_->updateConfig(reconfigureValues());
  reconfigure_->setCallback([this](RidgeSimConfig& c, uint32_t level) { reconfigure(c, level); });
  std::vector<std::string> service_names{ nh.resolveName("set_parameters") };
  for (const ros::ServiceServer& s : services_)
    service_names.push_back(s.getService());
  master_watch_ = std::make_unique<MasterWatch>(nh, service_names, options_.master_check_period_s);
  status_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / options_.status_rate_hz),
                                     [this](const ros::WallTimerEvent&) { onStatusTimer(); });
  marker_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / options_.marker_rate_hz), [this](const ros::WallTimerEvent&) {
    markers_due_ = true;
    wake_.notify_all();
  });
  engine_ = std::thread([this] { engineLoop(); });
}

SimNode::~SimNode()
{
  stop();
}

void SimNode::stop()
{
  status_timer_.stop();
  marker_timer_.stop();
  shutdown_ = true;
  wake_.notify_all();
  if (engine_.joinable())
    engine_.join();
  bag_.close();  // a clean shutdown (SIGINT included) leaves a complete bag
}

const World* SimNode::runWorld() const
{
  return run_ ? &run_->world() : structure_run_ ? &structure_run_->world() : nullptr;
}

double SimNode::runDisplacementM() const
{
  return run_ ? run_->displacementM() : structure_run_ ? structure_run_->displacementM() : 0.0;
}

double SimNode::runForceN() const
{
  return run_ ? run_->forceN() : structure_run_ ? structure_run_->horizontalForceN() : 0.0;
}

std::size_t SimNode::runBondsFormed() const
{
  return run_ ? run_->bondsFormed() : structure_run_ ? structure_run_->bondsFormed() : 0;
}

bool SimNode::runFinished() const
{
  return run_ ? run_->finished() : structure_run_ ? structure_run_->finished() : true;
}

void SimNode::stepRun()
{
  if (run_)
    run_->step();
  else if (structure_run_)
    structure_run_->step();
}

StructureSpec SimNode::structureSpecFor(const PunchSpec& spec) const
{
  StructureSpec s = structure_config_->spec;
  s.keel = spec;
  s.velocity_mps = spec.indenter_velocity_mps;  // start_punch's velocity and travel are the structure's
  s.travel_m = spec.final_displacement_m;
  s.steady_from_m = std::min(s.steady_from_m, s.travel_m);
  return s;
}

void SimNode::makeRun(const PunchSpec& spec)
{
  run_.reset();
  structure_run_.reset();
  if (isStructure())
    structure_run_ = std::make_unique<StructureRun>(structureSpecFor(spec), keel_);
  else
    run_ = std::make_unique<PunchRun>(spec, keel_);
}

std::optional<std::string> SimNode::checkMotion(double velocity_mps, double travel_m, const PunchGeometry& geometry,
                                                const PunchMotionNames& names) const
{
  if (isStructure())
  {
    StructureSpec s = structure_config_->spec;
    s.keel.geometry = geometry;
    return checkStructureMotion(velocity_mps, travel_m, s, names);
  }
  return checkPunchMotion(velocity_mps, travel_m, geometry, names);
}

bool SimNode::stopping() const
{
  return shutdown_ || !ros::ok();
}

void SimNode::openBag()
{
  bag_.close();
  if (!options_.record)
    return;
  uint32_t run_id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_id = run_id_;
  }
  const std::string path = bagPath(options_.bag_dir, session_, run_id);
  if (const std::string error = bag_.open(path); !error.empty())
  {
    ROS_ERROR("ridge_sim: cannot record run %u to %s: %s", run_id, path.c_str(), error.c_str());
    return;
  }
  bag_.writeAndSync(run_info_pub_.getTopic(), ros::Time(clockS()), run_info_);
  ROS_INFO("ridge_sim: recording run %u to %s", run_id, path.c_str());
}

double SimNode::clockS() const
{
  const World* world = runWorld();
  return clock_offset_s_ + (world ? world->timeS() : packing_time_s_);
}

void SimNode::updateSnapshot()
{
  EngineSnapshot s;
  s.clock_s = clockS();
  if (const World* w = runWorld())
  {
    const World& world = *w;
    s.sim_time_s = world.timeS();
    s.step = world.stepCount();
    s.time_step_s = world.timeStepS();
    s.particle_count = static_cast<uint32_t>(world.particles().size());
    s.bond_count = static_cast<uint32_t>(world.pairBonds().size() + world.wallBonds().size());
    s.displacement_m = runDisplacementM();
    s.force_n = std::isfinite(runForceN()) ? runForceN() : 0.0;
    s.bonds_broken = static_cast<uint32_t>(world.bondCounts().broken);
  }
  else
    s.sim_time_s = packing_time_s_;
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_ = s;
}

void SimNode::prepareKeel()
{
  PunchSpec spec;
  std::string keel_path;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    spec = config_.spec;
    keel_path = config_.packing_file;
  }
  // The clock runs on through the packing (its time is simulated time too), so that /clock and
  // the status keep coming; the packing stops within a step when the node shuts down.
  if (const World* world = runWorld())
    clock_offset_s_ += world->timeS();
  run_.reset();
  structure_run_.reset();
  packing_time_s_ = 0.0;
  next_clock_s_ = 0.0;
  updateSnapshot();
  if (!keel_file_.empty())
  {
    ROS_INFO("ridge_sim: the keel of packing.file %s (%zu blocks)", keel_path.c_str(), keel_file_.size());
    keel_ = describeKeel(spec, keel_file_);  // as ridge_dem punch takes it: checked at start, at rest
    keel_.settled = true;
  }
  else
  {
    ROS_INFO("ridge_sim: packing %d blocks (seed %lu)...", keelBlockCount(spec), static_cast<unsigned long>(spec.seed));
    keel_ = packKeel(spec, [this](double t) {
      packing_time_s_ = t;
      if (t >= next_clock_s_)
      {
        publishClock(clockS());
        updateSnapshot();
        next_clock_s_ = t + options_.clock_interval_s;
      }
      return !stopping();
    });
  }
  clock_offset_s_ += packing_time_s_;
  packing_time_s_ = 0.0;
  run_spec_ = spec;
  makeRun(spec);  // bonds formed: the ready keel as it will start
  ++run_serial_;
  break_places_.clear();
  updateSnapshot();
  ROS_INFO("ridge_sim: keel ready: %zu blocks, thickness %.2f m, porosity %.3f, %zu bonds", keel_.blocks.size(),
           keel_.thickness_m, keel_.porosity, runBondsFormed());

  publishRunInfo(spec);

  std::lock_guard<std::mutex> lock(mutex_);
  apply(PhaseEvent::KeelReady);
  message_ = "keel ready";
  if (options_.autostart && apply(PhaseEvent::Start))
  {
    start_requested_ = true;
    ++run_id_;
  }
}

// run_info: the seed, the keel and the resolved config of the run to come (latched, and the first
// message of every bag).
void SimNode::publishRunInfo(const PunchSpec& spec)
{
  PunchConfig resolved;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    resolved = config_;
  }
  resolved.spec = spec;
  std_msgs::String info;
  std::ostringstream yaml;
  yaml << "seed: " << spec.seed << "\nkeel: {blocks: " << keel_.blocks.size() << ", thickness_m: " << keel_.thickness_m
       << ", porosity: " << keel_.porosity << "}\nconfig_file: " << options_.config_file << "\nconfig:\n";
  YAML::Emitter emitter;
  if (isStructure())
  {
    StructureConfig structure = *structure_config_;
    structure.spec = structureSpecFor(spec);
    structure.packing_file = resolved.packing_file;
    emitter << structureConfigToYaml(structure);
  }
  else
    emitter << punchConfigToYaml(resolved);
  std::istringstream lines(emitter.c_str());
  for (std::string line; std::getline(lines, line);)
    yaml << "  " << line << "\n";
  info.data = yaml.str();
  run_info_pub_.publish(info);
  run_info_ = info;
}

// The run of a checkpoint, taken over as it was saved: its phase (a running punch runs on at
// once, a paused one waits for ~pause false), run id, clock and force samples; a bag of its own
// when recording.
void SimNode::adoptCheckpoint(NodeCheckpoint& checkpoint)
{
  const NodeRunState& s = checkpoint.state;
  keel_ = checkpoint.keel;
  run_spec_ = checkpoint.runSpec();
  run_ = std::move(checkpoint.run);
  ++run_serial_;
  clock_offset_s_ = s.clock_offset_s;
  next_sample_s_ = s.next_sample_s;
  next_clock_s_ = s.next_clock_s;
  peak_since_sample_ = s.peak_since_sample_n;
  broken_at_last_message_ = s.broken_at_last_message;
  break_places_ = s.break_places;
  pace_wall_ = WallClock::now();
  pace_sim_s_ = run_->world().timeS();
  updateSnapshot();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = s.phase;  // as saved: the phase machine has no event for a restart
    run_id_ = s.run_id;
    message_ = "resumed from " + options_.checkpoint_file;
    status_clock_s_ = snapshot_.clock_s;
  }
  ROS_INFO("ridge_sim: resumed run %u (%s) from %s at step %llu, t = %.6g s, d = %.6g m", s.run_id,
           phaseName(s.phase), options_.checkpoint_file.c_str(),
           static_cast<unsigned long long>(run_->world().stepCount()), run_->world().timeS(), run_->displacementM());
  publishRunInfo(run_spec_);
  if (s.run_active)
  {
    openBag();
    run_active_ = true;
  }
}

// Saves the run between two steps (engine thread) to ~checkpoint and answers the waiting
// ~save_checkpoint call. A command that came meanwhile (start, new bonds, reset) is served first.
void SimNode::writeCheckpoint()
{
  NodeRunState state;
  PunchConfig config;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (start_requested_ || rebond_requested_ || reset_requested_)
    {
      checkpoint_requested_ = true;  // on the next turn, of the run the command makes
      return;
    }
    state.phase = phase_;
    state.run_id = run_id_;
    config = config_;
  }
  state.run_active = run_active_;
  state.clock_offset_s = clock_offset_s_;
  state.next_sample_s = next_sample_s_;
  state.next_clock_s = next_clock_s_;
  state.peak_since_sample_n = peak_since_sample_;
  state.broken_at_last_message = broken_at_last_message_;
  state.run_velocity_mps = run_spec_.indenter_velocity_mps;
  state.run_final_displacement_m = run_spec_.final_displacement_m;
  state.break_places = break_places_;
  bool ok = false;
  std::ostringstream message;
  try
  {
    writeCheckpointFile(options_.checkpoint_file, nodeCheckpointPayload(config, keel_, *run_, state));
    ok = true;
    const double displacement_m = run_->displacementM() + 0.0;  // 0, not -0, at rest
    message << "saved run " << state.run_id << " (" << phaseName(state.phase) << ") at step "
            << run_->world().stepCount() << ", t = " << run_->world().timeS() << " s, d = " << displacement_m
            << " m, to " << options_.checkpoint_file;
  }
  catch (const std::exception& e)
  {
    message << "not saved: " << e.what();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    checkpoint_ok_ = ok;
    checkpoint_message_ = message.str();
    ++checkpoints_answered_;
  }
  checkpoint_done_.notify_all();
}

void SimNode::engineLoop()
{
  try
  {
    if (resume_)
      adoptCheckpoint(*resume_);
    else
      prepareKeel();
    resume_.reset();
    while (!stopping())
      serveCommands();
  }
  catch (const PackingCancelled&)
  {
    // shutting down
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("ridge_sim: stopped on an internal error: %s", e.what());
    failed_ = true;
    ros::requestShutdown();
  }
}

// One turn of the engine loop: takes the pending commands, steps for a slice when running, and
// otherwise waits for a command or for the marker timer.
void SimNode::serveCommands()
{
  bool reset_now = false, start_now = false, rebond_now = false, running = false, paused = false;
  bool checkpoint_now = false;
  PunchSpec spec;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(reset_now, reset_requested_);
    std::swap(start_now, start_requested_);
    std::swap(rebond_now, rebond_requested_);
    if (!reset_now)  // after a reset, the new keel is saved on the next turn
      std::swap(checkpoint_now, checkpoint_requested_);
    running = phase_ == Phase::Running;
    paused = phase_ == Phase::Paused;
    spec = config_.spec;
  }
  if (reset_now)
  {
    if (run_active_)
      finishRun();
    prepareKeel();
    return;
  }
  if (start_now || rebond_now)
  {
    clock_offset_s_ += runWorld() ? runWorld()->timeS() : 0.0;
    run_spec_ = spec;
    makeRun(spec);
    ++run_serial_;
    break_places_.clear();
    publishRunInfo(spec);
    if (start_now)
    {
      if (run_active_)
        finishRun();  // a new action goal stopped the run before
      openBag();
      run_active_ = true;
    }
    next_sample_s_ = spec.output_interval_s;
    next_clock_s_ = 0.0;
    peak_since_sample_ = 0.0;
    broken_at_last_message_ = 0;
    pace_wall_ = WallClock::now();
    pace_sim_s_ = 0.0;
  }
  if (checkpoint_now)
    writeCheckpoint();
  if (running)
    advance();
  else
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Waits for a command, the marker timer or shutdown (the timeout only bounds the wait for a
    // ROS shutdown, which does not notify).
    wake_.wait_for(lock, std::chrono::milliseconds(100), [this] {
      return start_requested_ || reset_requested_ || rebond_requested_ || checkpoint_requested_ ||
             phase_ == Phase::Running || shutdown_ || markers_due_;
    });
    pace_wall_ = WallClock::now();  // a pause earns no credit for a later burst
    pace_sim_s_ = runWorld() ? runWorld()->timeS() : 0.0;
  }
  updateSnapshot();
  if (run_active_ && !running && !paused && !start_now)  // the run has ended: done, stopped or failed
    finishRun();
  if (markers_due_.exchange(false))
    publishMarkers();
}

// The end of a run (engine thread): the bag ends with the final status, and the run's action goal
// gets its result: succeeded when done, preempted when cancelled, aborted otherwise.
void SimNode::finishRun()
{
  run_active_ = false;
  publishStatus(0.0);
  bag_.close();
  PunchResult result;
  bool ours = false;
  Phase phase = Phase::Stopped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ours = action_run_id_ != 0 && action_run_id_ == run_id_;
    result.run_id = run_id_;
    phase = phase_;
    result.message = message_;
    action_run_id_ = ours ? 0 : action_run_id_;
  }
  if (!ours || !punch_action_->isActive())
    return;
  result.phase = phaseName(phase);
  if (run_)
  {
    result.peak_force_n = run_->peakForceN();
    result.displacement_at_peak_m = run_->displacementAtPeakM();
    result.failure_mode = failureModeName(classifyFailure(run_->history(), run_->bondsFormed()));
    result.bonds_broken = run_->world().bondCounts().broken;
  }
  else if (structure_run_)
  {
    result.peak_force_n = structure_run_->peakHorizontalForceN();
    result.displacement_at_peak_m = structure_run_->displacementAtPeakM();
    result.bonds_broken = structure_run_->world().bondCounts().broken;
  }
  if (phase == Phase::Done)
    punch_action_->setSucceeded(result, result.message);
  else if (punch_action_->isPreemptRequested())
    punch_action_->setPreempted(result, result.message);
  else
    punch_action_->setAborted(result, result.message);
}

// ~punch goal (a spinner thread, the action server's lock held): a new goal stops a punch that
// runs for the previous one, then starts as ~start_punch does; refused goals are aborted with the
// reason.
void SimNode::onPunchGoal()
{
  const auto goal = punch_action_->acceptNewGoal();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (action_run_id_ != 0 && action_run_id_ == run_id_ && apply(PhaseEvent::Stop))
      message_ = "stopped by a new ~punch goal";
  }
  StartPunch::Request req;
  req.velocity_mps = goal->velocity_mps;
  req.final_displacement_m = goal->final_displacement_m;
  StartPunch::Response res;
  startPunchLocked(req, res);
  if (!res.success)
  {
    PunchResult result;
    result.message = res.message;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result.phase = phaseName(phase_);
      result.run_id = run_id_;
    }
    punch_action_->setAborted(result, res.message);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    action_run_id_ = res.run_id;
  }
  syncReconfigure();
}

// ~punch cancel: stops the run; the engine sends the result (preempted) when it has stopped.
void SimNode::onPunchPreempt()
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (action_run_id_ != 0 && action_run_id_ == run_id_ && apply(PhaseEvent::Stop))
  {
    message_ = "stopped: the ~punch goal was cancelled";
    wake_.notify_all();
  }
}

// Holds the run to ~real_time_factor: the simulation is ahead of the wall clock times the factor,
// so wait (at most a slice, so that commands are served).
void SimNode::pace()
{
  const double factor = options_.real_time_factor;
  const double ahead_s = runWorld()->timeS() - pace_sim_s_ - factor * secondsBetween(pace_wall_, WallClock::now());
  if (ahead_s <= 0.0)
    return;
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(std::min(0.02, ahead_s / factor)),
                 [this] { return phase_ != Phase::Running || shutdown_ || markers_due_ || checkpoint_requested_; });
}

// Steps the run for about 20 ms of wall time, publishing force samples at their simulation times.
void SimNode::advance()
{
  const auto start = WallClock::now();
  const double interval = run_spec_.output_interval_s;
  const double factor = options_.real_time_factor;
  if (factor > 0.0 &&
      pace_sim_s_ + factor * secondsBetween(pace_wall_, start) > runWorld()->timeS() + 0.5 * factor)
  {
    pace_wall_ = start;  // slower than the factor by half a second: no burst to catch up later
    pace_sim_s_ = runWorld()->timeS();
  }
  try
  {
    while (secondsBetween(start, WallClock::now()) < 0.02)
    {
      if (factor > 0.0 &&
          runWorld()->timeS() >= pace_sim_s_ + factor * secondsBetween(pace_wall_, WallClock::now()))
      {
        pace();
        break;
      }
      stepRun();
      const World& world = *runWorld();
      if (world.brokenBonds().size() != break_places_.size())
        appendBreakPlaces(world, break_places_);  // where they broke: before the blocks move on
      peak_since_sample_ = std::max(peak_since_sample_, runForceN());
      const double t = world.timeS();
      if (t >= next_clock_s_)
      {
        publishClock(clockS());
        next_clock_s_ = t + options_.clock_interval_s;
      }
      if (t >= next_sample_s_ || runFinished())
      {
        publishSample(peak_since_sample_);
        peak_since_sample_ = 0.0;
        next_sample_s_ += interval;
      }
      if (runFinished())
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (apply(PhaseEvent::Finished))
          message_ = "reached the final displacement";
        break;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (phase_ != Phase::Running || shutdown_ || checkpoint_requested_)
        break;  // paused or stopped meanwhile, or a checkpoint to save
    }
  }
  catch (const InstabilityError& e)
  {
    ROS_ERROR("ridge_sim: %s", e.what());
    std::lock_guard<std::mutex> lock(mutex_);
    if (apply(PhaseEvent::Unstable))
      message_ = e.what();
  }
}

void SimNode::publishSample(double peak_since_last)
{
  const ros::Time stamp(clockS());
  uint32_t run_id = 0;
  Phase phase = Phase::Running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_id = run_id_;
    phase = phase_;
  }
  if (structure_run_)
  {
    // The structure's load, bonds and frame; the indenter's topics stay the punch's.
    const std::optional<geometry_msgs::WrenchStamped> wrench =
        structureWrenchMessage(*structure_run_, headerOfStamp(stamp, structure_frame_));
    const std::optional<IndenterForce> load =
        structureLoadMessage(*structure_run_, stamp, structure_frame_, run_id, phase, peak_since_last);
    if (!wrench || !load)
      return;  // NaN is never published
    structure_force_pub_.publish(*wrench);
    bag_.write(structure_force_pub_.getTopic(), stamp, *wrench);
    structure_load_pub_.publish(*load);
    bag_.write(structure_load_pub_.getTopic(), stamp, *load);
    const BondState bonds = bondStateMessage(structure_run_->world(), stamp, broken_at_last_message_);
    broken_at_last_message_ = bonds.broken;
    bonds_pub_.publish(bonds);
    bag_.write(bonds_pub_.getTopic(), stamp, bonds);
    tf_->sendTransform(structureTransform(*structure_run_, stamp, world_frame_, structure_frame_));
    return;
  }
  const std::optional<IndenterForce> force =
      forceMessage(*run_, stamp, indenter_frame_, run_id, phase, peak_since_last);
  if (!force)
    return;  // NaN is never published (the stability guard stops such runs)
  force_pub_.publish(*force);
  bag_.write(force_pub_.getTopic(), stamp, *force);
  if (const auto wrench = wrenchMessage(*run_, force->header))
    wrench_pub_.publish(*wrench);
  const BondState bonds = bondStateMessage(run_->world(), stamp, broken_at_last_message_);
  broken_at_last_message_ = bonds.broken;
  bonds_pub_.publish(bonds);
  bag_.write(bonds_pub_.getTopic(), stamp, bonds);
  tf_->sendTransform(indenterTransform(*run_, stamp, world_frame_, indenter_frame_));
}

// /clock from the engine thread and the status timer: never backwards.
void SimNode::publishClock(double clock_s)
{
  if (!options_.publish_clock)
    return;
  std::lock_guard<std::mutex> lock(clock_mutex_);
  if (clock_s < last_clock_s_)
    return;
  last_clock_s_ = clock_s;
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(clock_s);
  clock_pub_.publish(clock);
}

// The status timer (wall time, in a spinner thread): status and /clock in every phase, packing
// included.
void SimNode::onStatusTimer()
{
  double clock_s = 0.0, real_time_factor = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = WallClock::now();
    const double wall_s = secondsBetween(status_wall_, now);
    clock_s = snapshot_.clock_s;
    real_time_factor = wall_s > 0.0 ? (clock_s - status_clock_s_) / wall_s : 0.0;
    const uint64_t steps = snapshot_.step >= status_step_ ? snapshot_.step - status_step_ : 0;
    wall_s_per_step_ = steps > 0 ? wall_s / static_cast<double>(steps) : 0.0;
    status_step_ = snapshot_.step;
    status_clock_s_ = clock_s;
    status_wall_ = now;
  }
  publishStatus(real_time_factor);
  publishClock(clock_s);
  status_rtf_ = real_time_factor;
  diagnostics_->update();  // at most once per ~diagnostic_period (1 s)
  if (punch_action_->isActive())
  {
    PunchFeedback feedback;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      feedback.displacement_m = snapshot_.displacement_m;
      feedback.force_n = snapshot_.force_n;
      feedback.bonds_broken = snapshot_.bonds_broken;
    }
    feedback.real_time_factor = std::isfinite(real_time_factor) ? real_time_factor : 0.0;
    punch_action_->publishFeedback(feedback);
  }
}

void SimNode::publishStatus(double real_time_factor)
{
  SimStatus s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = statusMessage(snapshot_, phase_, message_, run_id_, real_time_factor, options_.real_time_factor);
  }
  status_pub_.publish(s);
  bag_.writeAndSync(status_pub_.getTopic(), s.header.stamp, s);  // at most a status interval lost to a crash
}

// Markers only when the world changed since the last array sent (none after done, none while
// paused) and at most options_.marker_max_bytes_per_s.
void SimNode::publishMarkers()
{
  const auto now = WallClock::now();
  const World* world = runWorld();
  if (!world || now < next_markers_)
    return;
  const std::pair<uint64_t, uint64_t> shown{ run_serial_, world->stepCount() };
  const ros::Time stamp(clockS());
  double bytes = 0.0;
  // Each topic on its own: a subscriber that comes while paused gets the world as it is now.
  const auto send = [&](ros::Publisher& pub, std::pair<uint64_t, uint64_t>& last, const auto& make) {
    if (pub.getNumSubscribers() == 0 || last == shown)
      return;
    const visualization_msgs::MarkerArray markers = make();
    pub.publish(markers);
    last = shown;
    bytes += ros::serialization::serializationLength(markers);
  };
  if (now >= next_full_markers_)
  {
    const double sent = bytes;
    send(markers_pub_, markers_shown_, [&] { return worldMarkers(*world, break_places_, stamp, world_frame_); });
    if (bytes > sent)
      next_full_markers_ = now + std::chrono::duration_cast<WallClock::duration>(
                                     std::chrono::duration<double>(1.0 / options_.full_marker_rate_hz));
  }
  send(section_markers_pub_, section_shown_,
       [&] { return sectionMarkers(*world, break_places_, options_.section, stamp, world_frame_); });
  next_markers_ = now + std::chrono::duration_cast<WallClock::duration>(
                            std::chrono::duration<double>(bytes / options_.marker_max_bytes_per_s));
}

bool SimNode::setBondParams(SetBondParams::Request& req, SetBondParams::Response& res)
{
  setBondParamsLocked(req, res);
  if (res.success)
    syncReconfigure();  // dynparam shows the new values
  return true;
}

void SimNode::setBondParamsLocked(SetBondParams::Request& req, SetBondParams::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const BondParams p = bondParamsFromRequest(req, config_.spec.bond);
  res.success = false;
  if (!apply(PhaseEvent::ChangeBonds, &res.message))
    return;
  if (const auto error = checkBondParams(p))
  {
    res.message = "refused: " + *error + "; nothing changed";
    return;
  }
  config_.spec.bond = p;
  rebond_requested_ = true;
  res.success = true;
  res.message = "bond parameters set; the keel is bonded anew for the next punch";
  wake_.notify_all();
  return;
}

RidgeSimConfig SimNode::reconfigureValues() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  RidgeSimConfig c;
  const BondParams& b = config_.spec.bond;
  c.normal_stiffness_npm3 = b.normal_stiffness_npm3;
  c.shear_factor = b.shear_factor;
  c.strength_pa = b.strength_pa;
  c.disk_scale = b.disk_scale;
  c.dissipation_distance_m = b.dissipation_distance_m;
  c.indenter_velocity_mps = config_.spec.indenter_velocity_mps;
  c.final_displacement_m = config_.spec.final_displacement_m;
  return c;
}

void SimNode::syncReconfigure()
{
  if (reconfigure_)
    reconfigure_->updateConfig(reconfigureValues());  // never under mutex_: the server's callback takes it
}

// dynamic_reconfigure: the rules of ~set_bond_params and ~start_punch (phase, ranges); a refused
// change is logged, put in the status message, and the server's values snap back.
void SimNode::reconfigure(RidgeSimConfig& requested, uint32_t)
{
  const RidgeSimConfig current = reconfigureValues();
  std::lock_guard<std::mutex> lock(mutex_);
  BondParams p = config_.spec.bond;
  p.normal_stiffness_npm3 = requested.normal_stiffness_npm3;
  p.shear_factor = requested.shear_factor;
  p.strength_pa = requested.strength_pa;
  p.disk_scale = requested.disk_scale;
  p.dissipation_distance_m = requested.dissipation_distance_m;
  const BondParams& b = config_.spec.bond;
  const bool bonds_changed = p.normal_stiffness_npm3 != b.normal_stiffness_npm3 || p.shear_factor != b.shear_factor ||
                             p.strength_pa != b.strength_pa || p.disk_scale != b.disk_scale ||
                             p.dissipation_distance_m != b.dissipation_distance_m;
  const bool motion_changed = requested.indenter_velocity_mps != config_.spec.indenter_velocity_mps ||
                              requested.final_displacement_m != config_.spec.final_displacement_m;
  if (!bonds_changed && !motion_changed)
    return;
  std::string why;
  if (const PhaseTransition t = nextPhase(phase_, PhaseEvent::ChangeBonds); !t.accepted)
    why = t.reason;
  else if (const auto error = bonds_changed ? checkBondParams(p) : std::nullopt)
    why = "refused: " + *error + "; nothing changed";
  else if (const auto motion = checkMotion(requested.indenter_velocity_mps, requested.final_displacement_m,
                                                config_.spec.geometry,
                                                { "indenter_velocity_mps", "final_displacement_m" }))
    why = "refused: " + *motion + "; nothing changed";
  if (!why.empty())
  {
    ROS_WARN("ridge_sim: dynamic_reconfigure: %s", why.c_str());
    message_ = "dynamic_reconfigure " + why;
    requested = current;  // the server sends back the values in force
    return;
  }
  config_.spec.bond = p;
  config_.spec.indenter_velocity_mps = requested.indenter_velocity_mps;
  config_.spec.final_displacement_m = requested.final_displacement_m;
  if (bonds_changed)
    rebond_requested_ = true;
  message_ = "dynamic_reconfigure: parameters set for the next punch";
  wake_.notify_all();
}

bool SimNode::getBondParams(GetBondParams::Request&, GetBondParams::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res = bondParamsResponse(config_.spec.bond);
  return true;
}

bool SimNode::startPunch(StartPunch::Request& req, StartPunch::Response& res)
{
  startPunchLocked(req, res);
  if (res.success)
    syncReconfigure();  // the run's velocity and travel
  return true;
}

void SimNode::startPunchLocked(StartPunch::Request& req, StartPunch::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  res.run_id = run_id_;
  if (const PhaseTransition t = nextPhase(phase_, PhaseEvent::Start); !t.accepted)
  {
    res.message = t.reason;
    return;
  }
  const double velocity = req.velocity_mps == 0.0 ? config_.spec.indenter_velocity_mps : req.velocity_mps;
  const double travel = req.final_displacement_m == 0.0 ? config_.spec.final_displacement_m : req.final_displacement_m;
  if (const auto error = checkMotion(velocity, travel, config_.spec.geometry))
  {
    res.message = "refused: " + *error + " (0 keeps the config's value)";
    return;
  }
  apply(PhaseEvent::Start);
  config_.spec.indenter_velocity_mps = velocity;
  config_.spec.final_displacement_m = travel;
  start_requested_ = true;
  message_ = "running";
  res.run_id = ++run_id_;
  res.success = true;
  res.message = std::string(runWord()) + " " + std::to_string(res.run_id) + " started at " + std::to_string(velocity) + " m/s to " +
                std::to_string(travel) + " m";
  wake_.notify_all();
  return;
}

bool SimNode::stopPunch(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = apply(PhaseEvent::Stop, &res.message);
  if (res.success)
  {
    message_ = "stopped by ~stop_punch";
    res.message = std::string(runWord()) + " " + std::to_string(run_id_) + " stopped";
    wake_.notify_all();
  }
  return true;
}

bool SimNode::reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  if (start_requested_ && phase_ != Phase::Packing)
  {
    res.message = "a punch is starting; try again in a moment";
    return true;
  }
  if (!apply(PhaseEvent::Reset, &res.message))
    return true;
  reset_requested_ = true;
  message_ = "packing a new keel";
  res.success = true;
  res.message = "packing a new keel from the config (seed " + std::to_string(config_.spec.seed) + ")";
  wake_.notify_all();
  return true;
}

bool SimNode::pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = apply(req.data ? PhaseEvent::Pause : PhaseEvent::Resume, &res.message);
  if (res.success)
    res.message = req.data ? "paused" : "resumed";
  wake_.notify_all();
  return true;
}

// The engine thread saves the run between two steps; the call waits for its answer (milliseconds
// for the quick keel), never holding the engine.
bool SimNode::saveCheckpoint(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::unique_lock<std::mutex> lock(mutex_);
  res.success = false;
  if (isStructure())
  {
    res.message = "refused: checkpoints are of punch runs only; this node serves a structure config";
    return true;
  }
  if (options_.checkpoint_file.empty())
  {
    res.message = "refused: no file to save to: start the node with the parameter ~checkpoint (_checkpoint:=FILE)";
    return true;
  }
  if (const PhaseTransition t = nextPhase(phase_, PhaseEvent::SaveCheckpoint); !t.accepted)
  {
    res.message = t.reason;
    return true;
  }
  const uint64_t answered = checkpoints_answered_;
  checkpoint_requested_ = true;
  wake_.notify_all();
  const auto done = [&] { return checkpoints_answered_ != answered; };
  if (!checkpoint_done_.wait_for(lock, std::chrono::seconds(60), done))
  {
    if (checkpoint_requested_)  // the engine never came to it (a packing, a stuck step): withdrawn
    {
      checkpoint_requested_ = false;
      res.message = "not saved: the engine did not come to it within 60 s";
      return true;
    }
    checkpoint_done_.wait(lock, done);  // being written
  }
  res.success = checkpoint_ok_;
  res.message = checkpoint_message_;
  return true;
}
}  // namespace ice_ridge_dem::node

#include "sim_node.h"

#include <cmath>
#include <sstream>

#include <rosgraph_msgs/Clock.h>
#include <visualization_msgs/MarkerArray.h>

#include "ice_ridge_dem/config/command_file.h"
#include "markers.h"
#include "names.h"

namespace ice_ridge_dem::node
{
namespace
{
using WallClock = std::chrono::steady_clock;

double secondsBetween(WallClock::time_point a, WallClock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

WallClock::duration wallSeconds(double s)
{
  return std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(s));
}

/// The timeout of a service's wait for the engine: long enough for any command but a long ~step.
constexpr std::chrono::seconds kCommandTimeout{ 60 };
constexpr std::chrono::seconds kStepTimeout{ 3600 };
}  // namespace

SimNode::SimNode(ros::NodeHandle& nh, const NodeOptions& options, const RunConfig& config,
                 KeelFile keel_file, std::unique_ptr<NodeCheckpoint> resume)
  : options_(options)
  , topics_(bodyTopics((resume ? resume->config : config).scenario()))
  , world_frame_(options.frame_prefix + names::kWorldFrame)
  , body_frame_(options.frame_prefix + topics_.frame)
  , section_frame_(options.frame_prefix + names::kSectionFrame)
{
  ros::NodeHandle root;
  load_pub_ = nh.advertise<IndenterForce>(topics_.load_topic, 100);
  wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>(topics_.wrench_topic, 100);
  bonds_pub_ = nh.advertise<BondState>(names::kBondState, 100);
  // Latched: markers are sent only when the world changed, and a late subscriber still sees it.
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>(names::kMarkers, 1, true);
  section_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>(names::kSectionMarkers, 1, true);
  status_pub_ = nh.advertise<SimStatus>(names::kStatus, 10);
  run_info_pub_ = nh.advertise<std_msgs::String>(names::kRunInfo, 1, true);
  if (options_.publish_clock)
    clock_pub_ = root.advertise<rosgraph_msgs::Clock>(names::kClock, 10);
  tf_pub_ = root.advertise<tf2_msgs::TFMessage>(
      "/tf", 100, [this](const ros::SingleSubscriberPublisher& s) { onTfSubscriber(s); });
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  section_tf_ = sectionTransform(options_.section, ros::Time(0), world_frame_, section_frame_);
  static_tf_->sendTransform(section_tf_);

  DriverOptions driver;
  driver.real_time_factor = options_.real_time_factor;
  driver.clock_interval_s = options_.clock_interval_s;
  driver.autostart = options_.autostart;
  driver.checkpoint_file = options_.checkpoint_file;
  driver.config_file = options_.config_file;
  driver.vtk_dir = options_.vtk_dir;
  driver.vtk_interval_s = options_.vtk_interval_s;
  driver_ = std::make_unique<RunDriver>(driver, config, std::move(keel_file), std::move(resume), *this);

  // The commands come in after the driver exists, and its thread starts last.
  drive_sub_ = nh.subscribe(names::kDriveCommand, 10, &SimNode::onDriveCommand, this,
                            ros::TransportHints().tcpNoDelay());
  services_.push_back(nh.advertiseService(names::kSetBondParams, &SimNode::setBondParams, this));
  services_.push_back(nh.advertiseService(names::kGetBondParams, &SimNode::getBondParams, this));
  services_.push_back(nh.advertiseService(names::kStartPunch, &SimNode::startPunch, this));
  services_.push_back(nh.advertiseService(names::kStopPunch, &SimNode::stopPunch, this));
  services_.push_back(nh.advertiseService(names::kReset, &SimNode::reset, this));
  services_.push_back(nh.advertiseService(names::kPause, &SimNode::pause, this));
  services_.push_back(nh.advertiseService(names::kSaveCheckpoint, &SimNode::saveCheckpoint, this));
  services_.push_back(nh.advertiseService(names::kStep, &SimNode::step, this));
  services_.push_back(nh.advertiseService(names::kGetPhysicsProperties, &SimNode::getPhysicsProperties, this));
  punch_action_ = std::make_unique<actionlib::ActionServer<PunchAction>>(
      nh, names::kPunchAction, [this](GoalHandle g) { onGoal(g); }, [this](GoalHandle g) { onCancel(g); }, false);
  punch_action_->start();
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(root, nh);
  diagnostics_->setHardwareID("ridge_sim_node");
  diagnostics_->add("simulation", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    const RunDriver::Status s = driver_->status();
    fillDiagnostics(status, s.snapshot, s.phase, s.message, status_rtf_, driver_->realTimeFactor(), wall_s_per_step_);
    status.add("drive_commands_refused", s.commands_refused);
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
  marker_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / options_.marker_rate_hz),
                                     [this](const ros::WallTimerEvent&) { driver_->markersDue(); });
  goal_timer_ = nh.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) { pumpGoals(); });
  driver_->start();
}

SimNode::~SimNode()
{
  stop();
}

void SimNode::stop()
{
  stopped_ = true;
  status_timer_.stop();
  marker_timer_.stop();
  driver_->stop();
  goal_timer_.stop();
  pumpGoals();   // the goals of runs the stop ended get their results
  bag_.close();  // a clean shutdown (SIGINT included) leaves a complete bag
  if (command_log_)
  {
    std::fclose(command_log_);
    command_log_ = nullptr;
  }
}

// ----------------------------------------------------------------------------------------------
// The engine thread's news.

void SimNode::onClock(double clock_s)
{
  publishClock(clock_s);
  if (options_.publish_clock)
  {
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(clock_s);
    bag_.write(names::kClock, clock.clock, clock);  // a bag played back with --clock needs none; rviz's does
  }
}

void SimNode::onRunInfo(const std::string& yaml)
{
  std_msgs::String info;
  info.data = yaml;
  run_info_pub_.publish(info);
  std::lock_guard<std::mutex> lock(run_info_mutex_);
  run_info_ = info;
}

void SimNode::onRunStarted(uint32_t run_id)
{
  openBag(run_id);
  if (options_.command_log.empty())
    return;
  if (command_log_)
    std::fclose(command_log_);
  command_log_ = std::fopen(options_.command_log.c_str(), "w");
  if (!command_log_)
  {
    ROS_ERROR("ridge_sim: ~command_log: cannot write %s; run %u's commands are not logged", options_.command_log.c_str(),
              run_id);
    return;
  }
  std::fprintf(command_log_, "%s\n", kCommandCsvHeader);
  std::fflush(command_log_);
}

void SimNode::onSample(const DrivenRun& run, const DrivenSample& sample, const DrivenSample* previous,
                       double clock_s, uint32_t run_id, Phase phase)
{
  const ros::Time stamp(clock_s);
  const std::optional<IndenterForce> load = loadMessage(sample, stamp, body_frame_, run_id, phase);
  if (!load)
    return;  // NaN is never published (the stability guard stops such runs)
  load_pub_.publish(*load);
  bag_.write(load_pub_.getTopic(), stamp, *load);
  if (const auto wrench = bodyWrenchMessage(run, load->header, topics_.wrench_sign))
  {
    wrench_pub_.publish(*wrench);
    bag_.write(wrench_pub_.getTopic(), stamp, *wrench);
  }
  const BondState bonds = bondStateMessage(run.world(), stamp, previous ? previous->bonds.broken : 0);
  bonds_pub_.publish(bonds);
  bag_.write(bonds_pub_.getTopic(), stamp, bonds);
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(bodyTransform(run.bodyPositionM(), stamp, world_frame_, body_frame_));
  if (broadcastBodyTf(tf, clock_s))
    bag_.write("/tf", stamp, tf);
}

bool SimNode::broadcastBodyTf(const tf2_msgs::TFMessage& tf, double stamp_s)
{
  std::lock_guard<std::mutex> lock(tf_mutex_);
  if (!(stamp_s > last_tf_stamp_s_))
    return false;
  tf_pub_.publish(tf);
  last_tf_stamp_s_ = stamp_s;
  return true;
}

void SimNode::onCommandTaken(uint32_t, const VelocityCommand& command)
{
  if (!command_log_)
    return;
  std::fputs(commandCsvRow(command).c_str(), command_log_);
  std::fflush(command_log_);
}

void SimNode::onRunEnded(const RunOutcome& outcome)
{
  publishStatus(driver_->status(), 0.0);  // the bag ends with the final status
  bag_.close();
  if (command_log_)
  {
    std::fclose(command_log_);
    command_log_ = nullptr;
  }
  if (outcome.goal == 0)
    return;
  std::lock_guard<std::mutex> lock(goals_mutex_);
  outcomes_.push_back(outcome);
}

void SimNode::onFailed(const std::string& why)
{
  ROS_FATAL("ridge_sim: %s", why.c_str());
  ros::requestShutdown();  // main then stops the node and exits 1 (failed())
}

void SimNode::onLog(bool warning, const std::string& line)
{
  if (warning)
    ROS_WARN("ridge_sim: %s", line.c_str());
  else
    ROS_INFO("ridge_sim: %s", line.c_str());
}

// Markers only when the world changed since the last array sent (none after done, none while
// paused) and at most options_.marker_max_bytes_per_s.
void SimNode::onMarkers(const DrivenRun* run, uint64_t serial, const std::vector<BondPlace>& broken, double clock_s)
{
  const auto now = WallClock::now();
  if (!run || now < next_markers_)
    return;
  const World& world = run->world();
  const std::pair<uint64_t, uint64_t> shown{ serial, world.stepCount() };
  const ros::Time stamp(clock_s);
  double bytes = 0.0;
  // Each topic on its own: a subscriber that comes while paused gets the world as it is now. A
  // bag records the section (latched, as it is published), with a subscriber or without.
  const auto send = [&](ros::Publisher& pub, std::pair<uint64_t, uint64_t>& last, const auto& make, bool bagged) {
    const bool record = bagged && bag_.isOpen();
    if ((pub.getNumSubscribers() == 0 && !record) || last == shown)
      return;
    const visualization_msgs::MarkerArray markers = make();
    pub.publish(markers);
    if (record)
      bag_.write(pub.getTopic(), stamp, markers, BagRecorder::Latching::Yes);
    last = shown;
    bytes += ros::serialization::serializationLength(markers);
  };
  if (now >= next_full_markers_)
  {
    const double sent = bytes;
    send(markers_pub_, markers_shown_, [&] { return worldMarkers(world, broken, stamp, world_frame_); }, false);
    if (bytes > sent)
      next_full_markers_ = now + wallSeconds(1.0 / options_.full_marker_rate_hz);
  }
  send(section_markers_pub_, section_shown_,
       [&] { return sectionMarkers(world, broken, options_.section, stamp, world_frame_); }, true);
  next_markers_ = now + wallSeconds(bytes / options_.marker_max_bytes_per_s);
}

void SimNode::openBag(uint32_t run_id)
{
  bag_.close();
  if (!options_.record)
    return;
  const std::string path = bagPath(options_.bag_dir, session_, run_id);
  if (const std::string error = bag_.open(path); !error.empty())
  {
    ROS_ERROR("ridge_sim: cannot record run %u to %s: %s", run_id, path.c_str(), error.c_str());
    return;
  }
  std_msgs::String info;
  {
    std::lock_guard<std::mutex> lock(run_info_mutex_);
    info = run_info_;
  }
  // What rviz needs of a bag played back: the latched run_info and /tf_static first, then the
  // samples' /tf, /clock and the section markers as they come; a new bag shows the section again.
  const ros::Time stamp(driver_->status().snapshot.clock_s);
  bag_.write(run_info_pub_.getTopic(), stamp, info, BagRecorder::Latching::Yes);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(section_tf_);
  bag_.writeAndSync("/tf_static", stamp, statics, BagRecorder::Latching::Yes);
  section_shown_ = { ~0ull, ~0ull };
  ROS_INFO("ridge_sim: recording run %u to %s", run_id, path.c_str());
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

// ----------------------------------------------------------------------------------------------
// The status timer (wall time, a spinner thread): status, /clock, tf and the diagnostics in
// every phase, packing included (wall timers: simulated time stands still while idle), and the
// goals' feedback.

void SimNode::onStatusTimer()
{
  const RunDriver::Status status = driver_->status();
  const EngineSnapshot& snapshot = status.snapshot;
  const auto now = WallClock::now();
  const double wall_s = secondsBetween(status_wall_, now);
  const double real_time_factor = wall_s > 0.0 ? (snapshot.clock_s - status_clock_s_) / wall_s : 0.0;
  const uint64_t steps = snapshot.step >= status_step_ ? snapshot.step - status_step_ : 0;
  wall_s_per_step_ = steps > 0 ? wall_s / static_cast<double>(steps) : 0.0;
  status_step_ = snapshot.step;
  status_clock_s_ = snapshot.clock_s;
  status_wall_ = now;
  status_rtf_ = real_time_factor;
  publishStatus(status, real_time_factor);
  publishClock(snapshot.clock_s);
  // A body standing still (not running): its tf once as the phase begins, at a stamp later than
  // any sent (a ~step's samples, paused meanwhile, may be ahead of this snapshot: then they said it).
  const std::pair<Phase, uint32_t> idle{ status.phase, status.run_id };
  if (status.phase != Phase::Running && idle != idle_tf_sent_)
    if (const auto tf = idleTransform(snapshot); tf && broadcastBodyTf(*tf, snapshot.clock_s))
      idle_tf_sent_ = idle;
  if (status.phase == Phase::Running)
    idle_tf_sent_ = { Phase::Running, status.run_id };
  diagnostics_->force_update();  // under use_sim_time the updater's own period stands still while idle
  std::vector<GoalHandle> active;
  {
    std::lock_guard<std::mutex> lock(goals_mutex_);
    for (auto& [tag, goal] : goals_)
      if (goal.started && goal.run_id == status.run_id)
        active.push_back(goal.handle);
  }
  PunchFeedback feedback;
  feedback.displacement_m = snapshot.displacement_m;
  feedback.force_n = snapshot.force_n;
  feedback.bonds_broken = snapshot.bonds_broken;
  feedback.real_time_factor = std::isfinite(real_time_factor) ? real_time_factor : 0.0;
  for (GoalHandle& g : active)
    g.publishFeedback(feedback);
}

std::optional<tf2_msgs::TFMessage> SimNode::idleTransform(const EngineSnapshot& snapshot) const
{
  if (!snapshot.has_body)
    return std::nullopt;
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(bodyTransform(snapshot.body_position_m, ros::Time(snapshot.clock_s), world_frame_,
                                        body_frame_));
  return tf;
}

void SimNode::onTfSubscriber(const ros::SingleSubscriberPublisher& subscriber)
{
  if (!driver_)
    return;
  const RunDriver::Status status = driver_->status();
  if (status.phase != Phase::Running)  // running: the samples' tf comes anyway
    if (const auto tf = idleTransform(status.snapshot))
      subscriber.publish(*tf);
}

void SimNode::publishStatus(const RunDriver::Status& status, double real_time_factor)
{
  const SimStatus s = statusMessage(status.snapshot, status.phase, status.message, status.run_id, real_time_factor,
                                    driver_->realTimeFactor());
  status_pub_.publish(s);
  bag_.writeAndSync(status_pub_.getTopic(), s.header.stamp, s);  // at most a status interval lost to a crash
}

// ----------------------------------------------------------------------------------------------
// Services and the drive command.

bool SimNode::setBondParams(SetBondParams::Request& req, SetBondParams::Response& res)
{
  DriverCommand c;
  c.kind = DriverCommand::Kind::SetParams;
  c.bonds = withBondFields(req, driver_->status().bonds);
  c.invalid = checkBondParams(*c.bonds).value_or("");
  const DriverReply reply = driver_->call(c, kCommandTimeout);
  res.success = reply.success;
  res.message = reply.message;
  if (res.success)
    syncReconfigure();  // dynparam shows the new values
  return true;
}

bool SimNode::getBondParams(GetBondParams::Request&, GetBondParams::Response& res)
{
  setBondFields(res, driver_->status().bonds);
  return true;
}

bool SimNode::startPunch(StartPunch::Request& req, StartPunch::Response& res)
{
  DriverCommand c;
  c.kind = DriverCommand::Kind::Start;
  c.velocity_mps = req.velocity_mps;
  c.travel_m = req.final_displacement_m;
  const DriverReply reply = driver_->call(c, kCommandTimeout);
  res.success = reply.success;
  res.message = reply.message;
  res.run_id = reply.run_id;
  if (res.success)
    syncReconfigure();  // the run's velocity and travel
  return true;
}

template <typename Response>
bool SimNode::answer(DriverCommand::Kind kind, Response& res)
{
  DriverCommand c;
  c.kind = kind;
  const DriverReply reply = driver_->call(c, kCommandTimeout);
  res.success = reply.success;
  res.message = reply.message;
  return true;
}

bool SimNode::stopPunch(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return answer(DriverCommand::Kind::Stop, res);
}

bool SimNode::reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return answer(DriverCommand::Kind::Reset, res);
}

bool SimNode::pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  return answer(req.data ? DriverCommand::Kind::Pause : DriverCommand::Kind::Resume, res);
}

bool SimNode::saveCheckpoint(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return answer(DriverCommand::Kind::SaveCheckpoint, res);
}

bool SimNode::step(Step::Request& req, Step::Response& res)
{
  DriverCommand c;
  c.kind = DriverCommand::Kind::Step;
  c.steps = req.steps;
  c.duration_s = req.duration_s;
  if (req.with_command)
    c.drive_velocity_mps = req.command_velocity_mps;
  const DriverReply reply = driver_->call(c, kStepTimeout);
  res.success = reply.success;
  res.message = reply.message;
  res.sim_time_s = reply.sim_time_s;
  res.force_n = reply.force_n;
  res.displacement_m = reply.displacement_m;
  res.step = reply.step;
  return true;
}

bool SimNode::getPhysicsProperties(GetPhysicsProperties::Request&, GetPhysicsProperties::Response& res)
{
  const RunDriver::Status s = driver_->status();
  res.time_step_s = s.snapshot.time_step_s;
  res.target_real_time_factor = driver_->realTimeFactor();
  res.real_time_factor = std::isfinite(status_rtf_) ? status_rtf_ : 0.0;
  res.paused = s.phase == Phase::Paused;
  res.phase = phaseName(s.phase);
  res.gravity_mps2.x = s.snapshot.gravity_mps2.x();
  res.gravity_mps2.y = s.snapshot.gravity_mps2.y();
  res.gravity_mps2.z = s.snapshot.gravity_mps2.z();
  res.has_water = s.snapshot.water.has_value();
  if (s.snapshot.water)
  {
    res.water_level_m = s.snapshot.water->level_m;
    res.water_density_kgpm3 = s.snapshot.water->density_kgpm3;
    res.water_drag_coefficient = s.snapshot.water->drag_coefficient;
  }
  res.drive_mode = driveModeName(s.snapshot.drive_mode);
  return true;
}

void SimNode::onDriveCommand(const std_msgs::Float64& command)
{
  driver_->driveCommand(command.data);
}

// ----------------------------------------------------------------------------------------------
// dynamic_reconfigure: the rules of ~set_bond_params and ~start_punch (phase, ranges); a refused
// change is logged, put in the status message, and the server's values snap back.

RidgeSimConfig SimNode::reconfigureValues() const
{
  const RunDriver::Status s = driver_->status();
  RidgeSimConfig c;
  setBondFields(c, s.bonds);
  c.indenter_velocity_mps = s.velocity_mps;
  c.final_displacement_m = s.travel_m;
  c.real_time_factor = driver_->realTimeFactor();
  return c;
}

void SimNode::syncReconfigure()
{
  if (!reconfigure_)
    return;
  // Read and sent under the server's lock, so that a set_parameters call meanwhile is not undone.
  boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
  reconfigure_->updateConfig(reconfigureValues());
}

void SimNode::reconfigure(RidgeSimConfig& requested, uint32_t)
{
  RidgeSimConfig current = reconfigureValues();
  // The pace, in any phase: at once.
  if (requested.real_time_factor != current.real_time_factor)
  {
    if (const auto error = checkRealTimeFactor(requested.real_time_factor, "real_time_factor"))
    {
      ROS_WARN("ridge_sim: dynamic_reconfigure: refused: %s; nothing changed", error->c_str());
      driver_->setMessage("dynamic_reconfigure refused: " + *error);  // as a refused bond change
      requested.real_time_factor = current.real_time_factor;
    }
    else
    {
      driver_->setRealTimeFactor(requested.real_time_factor);
      current.real_time_factor = requested.real_time_factor;
      ROS_INFO("ridge_sim: dynamic_reconfigure: real_time_factor %g", requested.real_time_factor);
      driver_->setMessage("dynamic_reconfigure: real_time_factor " + shortestNumber(requested.real_time_factor));
    }
  }
  const RunDriver::Status status = driver_->status();
  const BondParams p = withBondFields(requested, status.bonds);
  const bool bonds_changed = bondFieldsDiffer(p, status.bonds);
  const bool motion_changed =
      requested.indenter_velocity_mps != status.velocity_mps || requested.final_displacement_m != status.travel_m;
  if (!bonds_changed && !motion_changed)
    return;
  DriverCommand c;
  c.kind = DriverCommand::Kind::SetParams;
  if (bonds_changed)
  {
    c.bonds = p;
    c.invalid = checkBondParams(p).value_or("");
  }
  c.set_motion = true;
  c.velocity_mps = requested.indenter_velocity_mps;
  c.travel_m = requested.final_displacement_m;
  c.motion_names = { "indenter_velocity_mps", "final_displacement_m" };
  c.report_as = "dynamic_reconfigure";
  const DriverReply reply = driver_->call(c, kCommandTimeout);
  if (!reply.success)
  {
    ROS_WARN("ridge_sim: dynamic_reconfigure: %s", reply.message.c_str());
    requested = current;  // the server sends back the values in force
  }
}

// ----------------------------------------------------------------------------------------------
// The ~punch action: one goal runs at a time; a new goal stops the run of the one before, which
// is then preempted with that run's result, and starts its own.

void SimNode::onGoal(GoalHandle handle)
{
  if (stopped_)
  {
    PunchResult result;
    result.message = "rejected: the node is shutting down";
    handle.setRejected(result, result.message);
    return;
  }
  const auto goal = handle.getGoal();
  handle.setAccepted("accepted");
  DriverCommand c;
  c.kind = DriverCommand::Kind::Start;
  c.velocity_mps = goal->velocity_mps;
  c.travel_m = goal->final_displacement_m;
  c.replace = true;
  std::lock_guard<std::mutex> lock(goals_mutex_);
  c.goal = next_goal_++;
  Goal entry;
  entry.handle = handle;
  entry.start = driver_->submit(c);
  goals_.emplace(c.goal, std::move(entry));
}

void SimNode::onCancel(GoalHandle handle)
{
  std::lock_guard<std::mutex> lock(goals_mutex_);
  for (auto& [tag, goal] : goals_)
    if (goal.handle == handle)
    {
      goal.cancel_requested = true;
      if (goal.started)
      {
        DriverCommand c;
        c.kind = DriverCommand::Kind::Stop;
        c.goal = tag;
        c.reason = "stopped: the ~punch goal was cancelled";
        driver_->submit(c);  // its run's end answers the goal
      }
    }
}

void SimNode::pumpGoals()
{
  // Collected under the lock, answered outside it: actionlib takes its own lock in these calls.
  std::vector<std::pair<GoalHandle, PunchResult>> aborted, succeeded, cancelled;
  bool started = false;
  {
    std::lock_guard<std::mutex> lock(goals_mutex_);
    for (auto it = goals_.begin(); it != goals_.end();)
    {
      Goal& goal = it->second;
      if (!goal.started && goal.start.valid() &&
          goal.start.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      {
        DriverReply reply;
        try
        {
          reply = goal.start.get();
        }
        catch (const std::exception& e)
        {
          reply.message = std::string("not started: ") + e.what();
        }
        if (!reply.success)
        {
          PunchResult result;
          result.message = reply.message;
          result.phase = phaseName(driver_->status().phase);
          aborted.emplace_back(goal.handle, result);
          it = goals_.erase(it);
          continue;
        }
        goal.started = started = true;
        goal.run_id = reply.run_id;
        if (goal.cancel_requested)
        {
          DriverCommand c;
          c.kind = DriverCommand::Kind::Stop;
          c.goal = it->first;
          c.reason = "stopped: the ~punch goal was cancelled";
          driver_->submit(c);
        }
      }
      ++it;
    }
    for (const RunOutcome& o : outcomes_)
    {
      const auto it = goals_.find(o.goal);
      if (it == goals_.end())
        continue;
      PunchResult result;
      result.run_id = o.run_id;
      result.phase = phaseName(o.phase);
      result.message = o.message;
      result.peak_force_n = o.peak_force_n;
      result.displacement_at_peak_m = o.displacement_at_peak_m;
      result.failure_mode = o.failure_mode;
      result.bonds_broken = o.bonds_broken;
      if (o.phase == Phase::Done)
        succeeded.emplace_back(it->second.handle, result);
      else if (it->second.cancel_requested || o.replaced)
        cancelled.emplace_back(it->second.handle, result);
      else
        aborted.emplace_back(it->second.handle, result);
      goals_.erase(it);
    }
    outcomes_.clear();
  }
  for (auto& [handle, result] : aborted)
    handle.setAborted(result, result.message);
  for (auto& [handle, result] : succeeded)
    handle.setSucceeded(result, result.message);
  for (auto& [handle, result] : cancelled)
    handle.setCanceled(result, result.message);
  if (started)
    syncReconfigure();  // the goal's velocity and travel are the next run's now
}
}  // namespace ice_ridge_dem::node

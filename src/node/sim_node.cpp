#include "sim_node.h"

#include <chrono>
#include <ctime>
#include <cmath>
#include <sstream>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.h"
#include "ice_ridge_dem/BondState.h"
#include "ice_ridge_dem/IndenterForce.h"
#include "ice_ridge_dem/SimStatus.h"

namespace ice_ridge_dem::node
{
namespace
{
using WallClock = std::chrono::steady_clock;

double secondsSince(WallClock::time_point t)
{
  return std::chrono::duration<double>(WallClock::now() - t).count();
}
}  // namespace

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

SimNode::SimNode(ros::NodeHandle& nh, const NodeOptions& options, const PunchConfig& config)
  : options_(options), config_(config)
{
  ros::NodeHandle root;
  force_pub_ = nh.advertise<IndenterForce>("indenter/force", 100);
  wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("indenter/wrench", 100);
  bonds_pub_ = nh.advertise<BondState>("bonds/state", 100);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2);
  status_pub_ = nh.advertise<SimStatus>("status", 10);
  run_info_pub_ = nh.advertise<std_msgs::String>("run_info", 1, true);
  clock_pub_ = root.advertise<rosgraph_msgs::Clock>("/clock", 10);
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  services_.push_back(nh.advertiseService("set_bond_params", &SimNode::setBondParams, this));
  services_.push_back(nh.advertiseService("get_bond_params", &SimNode::getBondParams, this));
  services_.push_back(nh.advertiseService("start_punch", &SimNode::startPunch, this));
  services_.push_back(nh.advertiseService("stop_punch", &SimNode::stopPunch, this));
  services_.push_back(nh.advertiseService("reset", &SimNode::reset, this));
  services_.push_back(nh.advertiseService("pause", &SimNode::pause, this));
  engine_ = std::thread([this] { engineLoop(); });
}

SimNode::~SimNode()
{
  shutdown_ = true;
  if (engine_.joinable())
    engine_.join();
  closeBag();  // a clean shutdown (SIGINT included) leaves a complete bag
}

void SimNode::openBag()
{
  closeBag();
  if (!options_.record)
    return;
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  uint32_t run_id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_id = run_id_;
  }
  const std::string path = options_.bag_dir + "/ridge_sim_run" + std::to_string(run_id) + "_" + stamp + ".bag";
  try
  {
    bag_ = std::make_unique<rosbag::Bag>(path, rosbag::bagmode::Write);
    record(run_info_pub_, run_info_, simStamp());
    ROS_INFO("ridge_sim: recording run %u to %s", run_id, path.c_str());
  }
  catch (const rosbag::BagException& e)
  {
    ROS_ERROR("ridge_sim: cannot record to %s: %s", path.c_str(), e.what());
    bag_.reset();
  }
}

void SimNode::closeBag()
{
  if (bag_)
    bag_->close();
  bag_.reset();
}

template <typename Message>
void SimNode::record(const ros::Publisher& publisher, const Message& message, const ros::Time& stamp)
{
  if (bag_)
    bag_->write(publisher.getTopic(), std::max(stamp, ros::TIME_MIN), message);
}

ros::Time SimNode::simStamp() const
{
  return ros::Time(clock_offset_s_ + (run_ ? run_->world().timeS() : 0.0));
}

void SimNode::prepareKeel()
{
  PunchSpec spec;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    spec = config_.spec;
  }
  ROS_INFO("ridge_sim: packing %d blocks (seed %lu)...", keelBlockCount(spec), static_cast<unsigned long>(spec.seed));
  keel_ = packKeel(spec);
  if (run_)
    clock_offset_s_ += run_->world().timeS();
  run_ = std::make_unique<PunchRun>(spec, keel_);  // bonds formed: the ready keel as it will start
  ROS_INFO("ridge_sim: keel ready: %zu blocks, thickness %.2f m, porosity %.3f, %zu bonds", keel_.blocks.size(),
           keel_.thickness_m, keel_.porosity, run_->bondsFormed());

  publishRunInfo(spec);

  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = Phase::Ready;
  message_ = "keel ready";
  if (options_.autostart)
  {
    start_requested_ = true;
    ++run_id_;
    phase_ = Phase::Running;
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
  emitter << punchConfigToYaml(resolved);
  std::istringstream lines(emitter.c_str());
  for (std::string line; std::getline(lines, line);)
    yaml << "  " << line << "\n";
  info.data = yaml.str();
  run_info_pub_.publish(info);
  run_info_ = info;
}

void SimNode::engineLoop()
{
  prepareKeel();
  auto last_markers = WallClock::now(), last_status = WallClock::now();
  double sim_at_status = 0.0;
  while (!shutdown_ && ros::ok())
  {
    bool reset_now = false, start_now = false, rebond_now = false, running = false, paused = false;
    PunchSpec spec;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::swap(reset_now, reset_requested_);
      std::swap(start_now, start_requested_);
      std::swap(rebond_now, rebond_requested_);
      stop_requested_ = false;
      running = phase_ == Phase::Running;
      paused = phase_ == Phase::Paused;
      spec = config_.spec;
    }
    if (reset_now)
    {
      prepareKeel();
      continue;
    }
    if (start_now || rebond_now)
    {
      clock_offset_s_ += run_ ? run_->world().timeS() : 0.0;
      run_ = std::make_unique<PunchRun>(spec, keel_);
      publishRunInfo(spec);
      if (start_now)
        openBag();
      next_sample_s_ = spec.output_interval_s;
      next_clock_s_ = 0.0;
      peak_since_sample_ = 0.0;
      broken_at_last_message_ = 0;
    }
    if (running)
      advance();
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (bag_ && !running && !paused && !start_now)  // the run has ended: done, stopped or failed
    {
      publishStatus(0.0);  // the bag ends with the final phase
      closeBag();
    }

    if (secondsSince(last_markers) >= 1.0 / options_.marker_rate_hz)
    {
      publishMarkers();
      last_markers = WallClock::now();
    }
    const double since_status = secondsSince(last_status);
    if (since_status >= 1.0 / options_.status_rate_hz)
    {
      const double sim_now = simStamp().toSec();
      publishStatus((sim_now - sim_at_status) / since_status);
      publishClock();
      sim_at_status = sim_now;
      last_status = WallClock::now();
    }
  }
}

// Steps the run for about 20 ms of wall time, publishing force samples at their simulation times.
void SimNode::advance()
{
  const auto start = WallClock::now();
  const double interval = run_ ? config_.spec.output_interval_s : 0.0;
  try
  {
    while (secondsSince(start) < 0.02)
    {
      run_->step();
      peak_since_sample_ = std::max(peak_since_sample_, run_->forceN());
      const double t = run_->world().timeS();
      if (t >= next_clock_s_)
      {
        publishClock();
        next_clock_s_ = t + options_.clock_interval_s;
      }
      if (t >= next_sample_s_ || run_->finished())
      {
        publishSample(peak_since_sample_);
        peak_since_sample_ = 0.0;
        next_sample_s_ += interval;
      }
      if (run_->finished())
      {
        std::lock_guard<std::mutex> lock(mutex_);
        phase_ = Phase::Done;
        message_ = "reached the final displacement";
        break;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (phase_ != Phase::Running)
        break;  // paused or stopped meanwhile
    }
  }
  catch (const InstabilityError& e)
  {
    ROS_ERROR("ridge_sim: %s", e.what());
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = Phase::Failed;
    message_ = e.what();
  }
}

void SimNode::publishSample(double peak_since_last)
{
  const World& world = run_->world();
  const double force = run_->forceN();
  if (!std::isfinite(force) || !std::isfinite(peak_since_last))
    return;  // NaN is never published (the stability guard stops such runs)
  const ros::Time stamp = simStamp();
  const BondCounts counts = world.bondCounts();
  IndenterForce msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "indenter";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg.run_id = run_id_;
    msg.phase = phaseName(phase_);
  }
  msg.displacement_m = run_->displacementM();
  msg.velocity_mps = -world.walls()[run_->indenterWall()].motion.velocityAt(world.timeS()).z();
  msg.force_n = force;
  msg.peak_force_n = std::max(peak_since_last, force);
  msg.bonds_broken = counts.broken;
  force_pub_.publish(msg);
  record(force_pub_, msg, stamp);

  geometry_msgs::WrenchStamped wrench;
  wrench.header = msg.header;
  const Vec3& f = world.wallForceN(run_->indenterWall());
  const Vec3& tq = world.wallTorqueNm(run_->indenterWall());
  wrench.wrench.force.x = f.x();
  wrench.wrench.force.y = f.y();
  wrench.wrench.force.z = f.z();
  wrench.wrench.torque.x = tq.x();
  wrench.wrench.torque.y = tq.y();
  wrench.wrench.torque.z = tq.z();
  wrench_pub_.publish(wrench);

  BondState bonds;
  bonds.header.stamp = stamp;
  bonds.intact = counts.intact;
  bonds.softening = counts.softening;
  bonds.broken = counts.broken;
  bonds.broken_since_last = counts.broken - broken_at_last_message_;
  broken_at_last_message_ = counts.broken;
  double max_damage = 0.0;
  for (const BondTable* table : { &world.pairBonds(), &world.wallBonds() })
    for (double d : table->damage)
      max_damage = std::max(max_damage, d);
  bonds.max_utilisation = max_damage;
  bonds_pub_.publish(bonds);
  record(bonds_pub_, bonds, stamp);

  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = "world";
  tf.child_frame_id = "indenter";
  const Vec3 offset = world.wallOffsetM(run_->indenterWall());
  tf.transform.translation.x = offset.x();
  tf.transform.translation.y = offset.y();
  tf.transform.translation.z = offset.z();
  tf.transform.rotation.w = 1.0;
  tf_->sendTransform(tf);
}

void SimNode::publishClock()
{
  rosgraph_msgs::Clock clock;
  clock.clock = simStamp();
  clock_pub_.publish(clock);
}

void SimNode::publishStatus(double real_time_factor)
{
  SimStatus s;
  s.header.stamp = simStamp();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.phase = phaseName(phase_);
    s.message = message_;
    s.run_id = run_id_;
  }
  if (run_)
  {
    const World& world = run_->world();
    s.sim_time_s = world.timeS();
    s.step = world.stepCount();
    s.time_step_s = world.timeStepS();
    s.particle_count = world.particles().size();
    s.bond_count = world.pairBonds().size() + world.wallBonds().size();
  }
  s.real_time_factor = std::isfinite(real_time_factor) ? real_time_factor : 0.0;
  status_pub_.publish(s);
  record(status_pub_, s, s.header.stamp);
}

void SimNode::publishMarkers()
{
  if (run_ && markers_pub_.getNumSubscribers() > 0)
    markers_pub_.publish(worldMarkers(run_->world(), simStamp(), "world"));
}

bool SimNode::setBondParams(SetBondParams::Request& req, SetBondParams::Response& res)
{
  BondParams p;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    p = config_.spec.bond;
  }
  p.normal_stiffness_npm3 = req.normal_stiffness_npm3;
  p.shear_factor = req.shear_factor;
  p.strength_pa = req.strength_pa;
  p.disk_scale = req.disk_scale;
  p.dissipation_distance_m = req.dissipation_distance_m;
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  if (phase_ == Phase::Running || phase_ == Phase::Paused)
    res.message = "refused: a punch is running (phase " + std::string(phaseName(phase_)) + "); call ~stop_punch first";
  else if (phase_ == Phase::Packing)
    res.message = "refused: the keel is being packed; try again when the phase is ready";
  else if (const auto error = checkBondParams(p))
    res.message = "refused: " + *error + "; nothing changed";
  else
  {
    config_.spec.bond = p;
    rebond_requested_ = true;
    res.success = true;
    res.message = "bond parameters set; the keel is bonded anew for the next punch";
  }
  return true;
}

bool SimNode::getBondParams(GetBondParams::Request&, GetBondParams::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const BondParams& p = config_.spec.bond;
  res.normal_stiffness_npm3 = p.normal_stiffness_npm3;
  res.shear_factor = p.shear_factor;
  res.strength_pa = p.strength_pa;
  res.disk_scale = p.disk_scale;
  res.dissipation_distance_m = p.dissipation_distance_m;
  return true;
}

bool SimNode::startPunch(StartPunch::Request& req, StartPunch::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  res.run_id = run_id_;
  const PunchGeometry& g = config_.spec.geometry;
  const double max_travel = g.keel_thickness_m + g.layer_thickness_m;
  if (phase_ == Phase::Running || phase_ == Phase::Paused || phase_ == Phase::Packing)
  {
    res.message = "refused: the phase is " + std::string(phaseName(phase_)) +
                  (phase_ == Phase::Packing ? "; wait until it is ready" : "; a punch is already running");
    return true;
  }
  const double velocity = req.velocity_mps == 0.0 ? config_.spec.indenter_velocity_mps : req.velocity_mps;
  const double travel = req.final_displacement_m == 0.0 ? config_.spec.final_displacement_m : req.final_displacement_m;
  if (!(velocity > 0.0 && velocity <= 1.0))
  {
    res.message = "refused: velocity_mps: " + std::to_string(req.velocity_mps) +
                  " is outside the allowed range (0, 1] (0 keeps the config's value)";
    return true;
  }
  if (!(travel > 0.0 && travel <= max_travel))
  {
    res.message = "refused: final_displacement_m: " + std::to_string(req.final_displacement_m) +
                  " is outside the allowed range (0, " + std::to_string(max_travel) + "] (0 keeps the config's value)";
    return true;
  }
  config_.spec.indenter_velocity_mps = velocity;
  config_.spec.final_displacement_m = travel;
  start_requested_ = true;
  phase_ = Phase::Running;
  message_ = "running";
  res.run_id = ++run_id_;
  res.success = true;
  res.message = "punch run " + std::to_string(res.run_id) + " started at " + std::to_string(velocity) + " m/s to " +
                std::to_string(travel) + " m";
  return true;
}

bool SimNode::stopPunch(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (phase_ != Phase::Running && phase_ != Phase::Paused)
  {
    res.success = false;
    res.message = "no punch is running (phase " + std::string(phaseName(phase_)) + ")";
    return true;
  }
  phase_ = Phase::Stopped;
  message_ = "stopped by ~stop_punch";
  res.success = true;
  res.message = "punch run " + std::to_string(run_id_) + " stopped";
  return true;
}

bool SimNode::reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (phase_ == Phase::Packing || start_requested_)
  {
    res.success = false;
    res.message = phase_ == Phase::Packing ? "already packing a keel" : "a punch is starting; try again in a moment";
    return true;
  }
  reset_requested_ = true;
  phase_ = Phase::Packing;
  message_ = "packing a new keel";
  res.success = true;
  res.message = "packing a new keel from the config (seed " + std::to_string(config_.spec.seed) + ")";
  return true;
}

bool SimNode::pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  if (req.data && phase_ == Phase::Running)
  {
    phase_ = Phase::Paused;
    res.success = true;
    res.message = "paused";
  }
  else if (!req.data && phase_ == Phase::Paused)
  {
    phase_ = Phase::Running;
    res.success = true;
    res.message = "resumed";
  }
  else
  {
    res.message = std::string(req.data ? "cannot pause" : "cannot resume") + ": the phase is " + phaseName(phase_);
  }
  return true;
}
}  // namespace ice_ridge_dem::node

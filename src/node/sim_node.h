#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include "ice_ridge_dem/GetBondParams.h"
#include "ice_ridge_dem/SetBondParams.h"
#include "ice_ridge_dem/StartPunch.h"
#include "ice_ridge_dem/config/punch_config.h"
#include "ice_ridge_dem/engine/punch.h"

namespace ice_ridge_dem::node
{
/// Phases of the node's state machine.
enum class Phase
{
  Packing,  ///< building the keel (at start and after reset)
  Ready,    ///< keel packed and bonded, waiting for start_punch
  Running,
  Paused,
  Done,     ///< reached the final displacement
  Stopped,  ///< stopped by stop_punch
  Failed,   ///< the run went unstable
};
const char* phaseName(Phase phase);

/// Options of the node, read from its private parameters.
struct NodeOptions
{
  std::string config_file;
  std::optional<long> seed;
  bool autostart = false;
  double marker_rate_hz = 10.0;
  double status_rate_hz = 1.0;
  double clock_interval_s = 0.01;  ///< simulation time between /clock messages
  bool record = false;             ///< one bag per run of the force, bond, status and run_info topics
  std::string bag_dir = ".";
};

/// ridge_sim_node: the punch-through test served live. The engine runs in its own thread; the
/// service callbacks only check the request and hand a command to it under a short lock.
class SimNode
{
public:
  SimNode(ros::NodeHandle& private_nh, const NodeOptions& options, const PunchConfig& config);
  ~SimNode();

private:
  void engineLoop();
  void prepareKeel();
  void publishRunInfo(const PunchSpec& spec);
  void advance();
  void publishSample(double peak_since_last);
  void publishStatus(double real_time_factor);
  void publishClock();
  void publishMarkers();
  ros::Time simStamp() const;
  void openBag();
  void closeBag();
  template <typename Message>
  void record(const ros::Publisher& publisher, const Message& message, const ros::Time& stamp);

  bool setBondParams(SetBondParams::Request& req, SetBondParams::Response& res);
  bool getBondParams(GetBondParams::Request& req, GetBondParams::Response& res);
  bool startPunch(StartPunch::Request& req, StartPunch::Response& res);
  bool stopPunch(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool reset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);

  NodeOptions options_;
  PunchConfig config_;  ///< guarded by mutex_ (bond params change between runs)

  std::mutex mutex_;    ///< guards phase_, config_, the pending commands and message_
  Phase phase_ = Phase::Packing;
  std::string message_;
  bool start_requested_ = false, stop_requested_ = false, reset_requested_ = false, rebond_requested_ = false;
  uint32_t run_id_ = 0;

  // Engine-thread state.
  Keel keel_;
  std::unique_ptr<PunchRun> run_;
  double clock_offset_s_ = 0.0;  ///< keeps /clock monotonic across resets
  double next_sample_s_ = 0.0, next_clock_s_ = 0.0;
  double peak_since_sample_ = 0.0;
  std::size_t broken_at_last_message_ = 0;

  ros::Publisher force_pub_, wrench_pub_, bonds_pub_, markers_pub_, status_pub_, run_info_pub_, clock_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<rosbag::Bag> bag_;  ///< engine thread only
  std_msgs::String run_info_;
  std::vector<ros::ServiceServer> services_;
  std::atomic<bool> shutdown_{ false };
  std::thread engine_;
};
}  // namespace ice_ridge_dem::node

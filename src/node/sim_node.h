#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <actionlib/server/action_server.h>
#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "bag_recorder.h"
#include "conversions.h"
#include "ice_ridge_dem/GetBondParams.h"
#include "ice_ridge_dem/GetPhysicsProperties.h"
#include "ice_ridge_dem/PunchAction.h"
#include "ice_ridge_dem/RidgeSimConfig.h"
#include "ice_ridge_dem/SetBondParams.h"
#include "ice_ridge_dem/StartPunch.h"
#include "ice_ridge_dem/Step.h"
#include "master_watch.h"
#include "node_options.h"
#include "run_driver.h"

namespace ice_ridge_dem::node
{
/// ridge_sim_node's ROS layer: publishers, the drive-command subscriber, services, the ~punch
/// action, dynamic_reconfigure and diagnostics over a RunDriver (the engine thread, run_driver.h).
/// Service callbacks check what they can, hand a command to the driver and answer with its reply;
/// the driver's news (samples, clock, run ends, markers) arrive through RunListener and are
/// published here. The run is one type for either scenario: only the topic names and frame
/// of its driven body differ (BodyTopics).
class SimNode : public RunListener
{
public:
  /// `keel_file`: the blocks of the config's packing.file (empty: packed from the config and
  /// seed). `resume`: a run read from options.checkpoint_file, to go on with instead of packing.
  SimNode(ros::NodeHandle& private_nh, const NodeOptions& options, const RunConfig& config,
          KeelFile keel_file = {}, std::unique_ptr<NodeCheckpoint> resume = nullptr);
  ~SimNode() override;

  /// Stops the engine (at the end of its step, or of the packing's current step) and closes the
  /// bag. Called on SIGINT before roscpp unregisters from the master; idempotent.
  void stop();
  /// True when the engine thread stopped on an error (the node then shuts down; main exits 1).
  bool failed() const { return driver_->failed(); }

private:
  using GoalHandle = actionlib::ServerGoalHandle<PunchAction>;
  /// A ~punch goal: its start's answer to come, then its run until that ends.
  struct Goal
  {
    GoalHandle handle;
    std::future<DriverReply> start;
    uint32_t run_id = 0;
    bool started = false;
    bool cancel_requested = false;
  };

  // RunListener: the engine thread's news.
  void onClock(double clock_s) override;
  void onRunInfo(const std::string& yaml) override;
  void onRunStarted(uint32_t run_id) override;
  void onSample(const DrivenRun& run, const DrivenSample& sample, const DrivenSample* previous, double clock_s,
                uint32_t run_id, Phase phase) override;
  void onCommandTaken(uint32_t run_id, const VelocityCommand& command) override;
  void onRunEnded(const RunOutcome& outcome) override;
  void onMarkers(const DrivenRun* run, uint64_t serial, const std::vector<BondPlace>& broken,
                 double clock_s) override;
  void onLog(bool warning, const std::string& line) override;
  void onFailed(const std::string& why) override;

  // Services, topics, the action and dynamic_reconfigure (spinner threads).
  bool setBondParams(SetBondParams::Request& req, SetBondParams::Response& res);
  bool getBondParams(GetBondParams::Request& req, GetBondParams::Response& res);
  bool startPunch(StartPunch::Request& req, StartPunch::Response& res);
  /// Answers a service of no arguments with the driver's reply to a command of `kind`.
  template <typename Response>
  bool answer(DriverCommand::Kind kind, Response& res);
  bool stopPunch(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool reset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool saveCheckpoint(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool step(Step::Request& req, Step::Response& res);
  bool getPhysicsProperties(GetPhysicsProperties::Request& req, GetPhysicsProperties::Response& res);
  void onDriveCommand(const std_msgs::Float64& command);
  void onGoal(GoalHandle goal);
  void onCancel(GoalHandle goal);
  /// Answers the goals whose start or run has ended (a wall timer: actionlib is called only here
  /// and from its own callbacks, never from the engine thread).
  void pumpGoals();
  RidgeSimConfig reconfigureValues() const;
  void syncReconfigure();
  void reconfigure(RidgeSimConfig& requested, uint32_t level);

  void onStatusTimer();
  /// The driven body's transform in `snapshot` (nothing before the first keel).
  std::optional<tf2_msgs::TFMessage> idleTransform(const EngineSnapshot& snapshot) const;
  /// /tf: sent with every sample while a run steps; when it stands still (ready, paused, done,
  /// ...), once on entering the phase and to every new subscriber, never twice at one stamp to
  /// the same listener (tf2 warns of repeated data).
  void onTfSubscriber(const ros::SingleSubscriberPublisher& subscriber);
  void publishStatus(const RunDriver::Status& status, double real_time_factor);
  void publishClock(double clock_s);
  void openBag(uint32_t run_id);
  /// Broadcasts the body's tf at `stamp_s` if that is later than the last one's (the engine's
  /// samples and the status timer's idle pose both send it): tf2 drops a second pose at one stamp
  /// and warns of a stamp that goes back. True when sent.
  bool broadcastBodyTf(const tf2_msgs::TFMessage& tf, double stamp_s);

  const NodeOptions options_;
  const BodyTopics topics_;
  const std::string world_frame_, body_frame_, section_frame_;
  const std::string session_ = newSession();  ///< makes bag names unique across node starts

  ros::Publisher load_pub_, wrench_pub_, bonds_pub_, markers_pub_, section_markers_pub_, status_pub_, run_info_pub_,
      clock_pub_, tf_pub_;
  ros::Subscriber drive_sub_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;
  geometry_msgs::TransformStamped section_tf_;  ///< /tf_static, also the first message of every bag
  std::pair<Phase, uint32_t> idle_tf_sent_{ Phase::Packing, ~0u };  ///< status timer only
  std::mutex tf_mutex_;
  double last_tf_stamp_s_ = -1.0;  ///< the last body /tf broadcast (samples and idle), under tf_mutex_
  BagRecorder bag_;
  std::mutex run_info_mutex_;
  std_msgs::String run_info_;
  std::FILE* command_log_ = nullptr;  ///< engine thread

  std::mutex clock_mutex_;
  double last_clock_s_ = -1.0;  ///< the last /clock sent

  /// The run and step each marker topic last showed: markers are sent only when the world changed.
  std::pair<uint64_t, uint64_t> markers_shown_{ ~0ull, ~0ull }, section_shown_{ ~0ull, ~0ull };
  std::chrono::steady_clock::time_point next_markers_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point next_full_markers_ = std::chrono::steady_clock::now();

  std::mutex goals_mutex_;
  std::map<uint64_t, Goal> goals_;      ///< by the tag the driver returns in its RunOutcome
  std::deque<RunOutcome> outcomes_;     ///< of goals' runs, for pumpGoals
  uint64_t next_goal_ = 1;
  std::atomic<bool> stopped_{ false };  ///< stop() was called: new goals are rejected

  // Status timer only.
  double status_clock_s_ = 0.0, status_rtf_ = 0.0, wall_s_per_step_ = 0.0;
  uint64_t status_step_ = 0;
  std::chrono::steady_clock::time_point status_wall_ = std::chrono::steady_clock::now();

  std::vector<ros::ServiceServer> services_;
  ros::WallTimer status_timer_, marker_timer_, goal_timer_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<RidgeSimConfig>> reconfigure_;
  std::unique_ptr<actionlib::ActionServer<PunchAction>> punch_action_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<MasterWatch> master_watch_;
  std::unique_ptr<RunDriver> driver_;  ///< last: its thread stops first
};
}  // namespace ice_ridge_dem::node

// ridge_sim_node: the punch-through simulation served live over ROS.
#include <ros/package.h>
#include <ros/ros.h>
#include <ros/service_manager.h>

#include <atomic>
#include <csignal>
#include <filesystem>

#include "ice_ridge_dem/config/keel_file.h"
#include "ice_ridge_dem/config/run_config.h"
#include "ice_ridge_dem/config/yaml_reader.h"
#include "sim_node.h"

namespace ice_ridge_dem::node
{
namespace
{
/// A ~checkpoint file that exists and cannot be gone on from; the message names it.
class ResumeError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// What the node starts from: its config, packing.file's blocks, and the run of a checkpoint.
struct NodeStart
{
  ice_ridge_dem::RunConfig config;
  ice_ridge_dem::KeelFile keel_file;
  std::unique_ptr<NodeCheckpoint> resume;
};

/// Reads the config (a punch or a structure config, with ~set and ~seed applied), a ~checkpoint
/// that exists, and the packing.file of the config in force (the checkpoint's when resuming) as
/// ridge_dem reads it. Throws ConfigError or ResumeError.
NodeStart readStart(const NodeOptions& options)
{
  std::vector<std::string> overrides = options.overrides;
  if (options.seed)
    overrides.push_back("run.seed=" + std::to_string(*options.seed));
  NodeStart start;
  start.config = ice_ridge_dem::loadRunFile(options.config_file, overrides);
  if (std::error_code ec; !options.checkpoint_file.empty() && std::filesystem::exists(options.checkpoint_file, ec))
  {
    try
    {
      start.resume = std::make_unique<NodeCheckpoint>(readNodeCheckpoint(options.checkpoint_file));
    }
    catch (const std::exception& e)  // StateError, or ConfigError of the config it holds
    {
      throw ResumeError("~checkpoint: " + options.checkpoint_file + ": cannot go on from it: " + e.what());
    }
  }
  const ice_ridge_dem::RunConfig& in_force = start.resume ? start.resume->config : start.config;
  start.keel_file = readConfiguredKeel(in_force.keel(), in_force.packingFile(),
                                       start.resume ? options.checkpoint_file + " (its config)" : options.config_file);
  return start;
}

// SIGINT (Ctrl-C, roslaunch) and SIGTERM (kill): as roscpp's own handler, a request to shut down,
// and a flag that lets main stop the engine at once, before roscpp unregisters the node's topics
// and services from the master one call at a time (0.2-0.9 s on a loaded machine).
std::atomic<bool> g_interrupted{ false };
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

void onInterrupt(int)
{
  g_interrupted = true;
  ros::requestShutdown();
}

// As gazebo_ros and stage_ros do: a node that publishes /clock sets /use_sim_time when no one has,
// so that this node (roscpp reads the parameter when its first NodeHandle starts: actionlib's
// stamps) and every node and tool started after it keep the simulated time its messages carry.
// A /use_sim_time set false is kept, with a warning: the stamps then disagree with wall time.
void adoptSimulatedTime()
{
  bool publish_clock = true;
  ros::param::get("~publish_clock", publish_clock);  // a bad value is refused later, with the others
  if (!publish_clock)
    return;
  bool sim_time = false;
  if (!ros::param::get("/use_sim_time", sim_time))
    ros::param::set("/use_sim_time", true);
  else if (!sim_time)
    ROS_WARN("ridge_sim: /use_sim_time is false, yet this node's messages are stamped with simulated time (from 0 s) "
             "and it publishes /clock: tools will see them 1.8e9 s old; set it true, or ~publish_clock false");
}
}  // namespace
}  // namespace ice_ridge_dem::node

// Debian 12's rosconsole (1.14.3) against its log4cxx (1.0): one call of roscpp's ~get_loggers
// (rosconsole list, rqt_logger_level) leaves log4cxx's logger repository freed, and the node then
// dies at its next new log line (measured: a SIGSEGV in log4cxx::LogManager::getLoggerLS, in
// roscpp's own onConnectionDropped, seconds after one call; ros/rosconsole#62 reports the same of
// set_logger_level). The node withdraws both services, so that those tools are told the service is
// not available instead of killing the simulation; log levels are set at start with
// ROSCONSOLE_CONFIG_FILE (docs/node.md).
static void withdrawLoggerServices()
{
  for (const char* service : { "/get_loggers", "/set_logger_level" })
    ros::ServiceManager::instance()->unadvertiseService(ros::this_node::getName() + service);
}

int main(int argc, char** argv)
{
  using namespace ice_ridge_dem::node;
  ros::init(argc, argv, "ridge_sim", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  adoptSimulatedTime();
  ros::NodeHandle nh("~");
  withdrawLoggerServices();
  try
  {
    const NodeOptions options =
        readNodeOptions(nh, ros::package::getPath("ice_ridge_dem") + "/config/punch_quick.yaml");
    NodeStart start = readStart(options);
    SimNode node(nh, options, start.config, std::move(start.keel_file), std::move(start.resume));
    // Four threads: a long ~step or a service waiting for the engine holds one, and the timers
    // (status, markers, the action's answers) must still come.
    ros::AsyncSpinner spinner(4);
    spinner.start();
    while (ros::ok() && !g_interrupted)
      ros::WallDuration(0.01).sleep();
    node.stop();
    ros::waitForShutdown();
    return node.failed() ? 1 : 0;
  }
  catch (const ice_ridge_dem::ConfigError& e)  // bad input: one line, exit 2
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 2;
  }
  catch (const OptionError& e)
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 2;
  }
  catch (const ResumeError& e)
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 2;
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 1;
  }
}

// ridge_sim_node: the punch-through simulation served live over ROS.
#include <ros/package.h>
#include <ros/ros.h>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "sim_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ridge_sim");
  ros::NodeHandle nh("~");
  ice_ridge_dem::node::NodeOptions options;
  nh.param<std::string>("config", options.config_file, ros::package::getPath("ice_ridge_dem") + "/config/punch_quick.yaml");
  nh.param("autostart", options.autostart, false);
  nh.param("marker_rate_hz", options.marker_rate_hz, 10.0);
  nh.param("record", options.record, false);
  nh.param<std::string>("bag_dir", options.bag_dir, ".");
  int seed = -1;
  nh.param("seed", seed, -1);
  std::vector<std::string> overrides;
  if (seed >= 0)
    overrides.push_back("run.seed=" + std::to_string(seed));
  try
  {
    const ice_ridge_dem::PunchConfig config = ice_ridge_dem::loadPunchFile(options.config_file, overrides);
    ice_ridge_dem::node::SimNode node(nh, options, config);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const ice_ridge_dem::ConfigError& e)
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 2;
  }
  return 0;
}

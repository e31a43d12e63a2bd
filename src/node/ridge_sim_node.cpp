// ridge_sim_node: the punch-through simulation served live over ROS.
#include <ros/package.h>
#include <ros/ros.h>

#include "ice_ridge_dem/config/yaml_reader.h"
#include "sim_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ridge_sim");
  ros::NodeHandle nh("~");
  try
  {
    const ice_ridge_dem::node::NodeOptions options = ice_ridge_dem::node::readNodeOptions(
        nh, ros::package::getPath("ice_ridge_dem") + "/config/punch_quick.yaml");
    std::vector<std::string> overrides;
    if (options.seed)
      overrides.push_back("run.seed=" + std::to_string(*options.seed));
    const ice_ridge_dem::PunchConfig config = ice_ridge_dem::loadPunchFile(options.config_file, overrides);
    ice_ridge_dem::node::SimNode node(nh, options, config);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
    return node.failed() ? 1 : 0;
  }
  catch (const ice_ridge_dem::ConfigError& e)
  {
    ROS_FATAL("ridge_sim: %s", e.what());
    return 2;
  }
  catch (const ice_ridge_dem::node::OptionError& e)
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

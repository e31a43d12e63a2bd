<?xml version="1.0"?>
<package format="2">
  <name>ice_ridge_dem</name>
  <version>0.1.0</version>
  <description>
    Cohesive 3D discrete element simulation of sea-ice ridge keel punch-through tests
    (Hertz-Mindlin contacts, rolling friction, buoyancy and freeze bonds), as a ROS-free
    engine library, a headless CLI (ridge_dem) and a ROS 1 node (ridge_sim_node).
  </description>
  <maintainer email="dev@ice-ridge-dem.invalid">ice_ridge_dem developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_srvs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <!-- What the README's commands, the scripts and the launch file run (scripts/lib.bash installs
       the Debian packages; rviz only for rviz:=true, installed by scripts/rviz_screenshot). -->
  <exec_depend>rosbash</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <exec_depend>rosmaster</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>

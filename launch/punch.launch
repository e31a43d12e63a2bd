<launch>
  <!-- The punch-through test served live: roslaunch ice_ridge_dem punch.launch [rviz:=true] [record:=true] -->
  <arg name="config" default="$(find ice_ridge_dem)/config/punch_quick.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="autostart" default="false"/>
  <arg name="seed" default="-1"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="ice_ridge_dem" type="ridge_sim_node" name="ridge_sim" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find ice_ridge_dem)/config/ridge_sim.rviz"/>
  <node if="$(arg record)" pkg="rosbag" type="record" name="ridge_sim_record"
        args="-o $(arg bag_dir)/ridge_sim /ridge_sim/indenter/force /ridge_sim/bonds/state /ridge_sim/status /ridge_sim/run_info"/>
</launch>

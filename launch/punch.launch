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
    <param name="record" value="$(arg record)"/>
    <param name="bag_dir" value="$(arg bag_dir)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find ice_ridge_dem)/config/ridge_sim.rviz"/>
  <!-- record:=true: the node writes one bag per punch run (bag_dir/ridge_sim_<start>_run<N>.bag, unique across node starts) of the
       force, bond, status and run_info topics. -->
</launch>

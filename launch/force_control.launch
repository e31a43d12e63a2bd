<launch>
  <!-- A load-controlled punch: ridge_sim_node in drive mode command, paced at real time, and
       scripts/force_controller holding the indenter's load at setpoint_n with a PI law.
       roslaunch ice_ridge_dem force_control.launch setpoint_n:=300000 [config:=...] [rviz:=true] -->
  <arg name="config" default="$(find ice_ridge_dem)/config/punch_paper.yaml" doc="punch config (its drive.mode is set to command)"/>
  <arg name="setpoint_n" default="300000" doc="the load to hold, N"/>
  <arg name="real_time_factor" default="1.0" doc="0: as fast as possible; r &gt; 0: at most r s simulated per s of wall time"/>
  <arg name="kp_mps_per_n" default="2e-8" doc="proportional gain, m/s per N"/>
  <arg name="ki_mps_per_ns" default="1e-8" doc="integral gain, m/s per N s"/>
  <arg name="max_speed_mps" default="0.05" doc="the fastest command, m/s"/>
  <arg name="command_timeout_s" default="0.5" doc="the node's watchdog: no command for this long (simulated time) holds the indenter"/>
  <arg name="rviz" default="false" doc="start rviz with config/ridge_sim.rviz"/>
  <arg name="record" default="false" doc="one bag per run"/>
  <arg name="bag_dir" default="$(env HOME)/.ros" doc="where the bags go"/>
  <arg name="command_log" default="" doc="a file: the node's log of the commands it took (a command file ridge_dem replays)"/>
  <arg name="controller_log" default="" doc="a file: the controller's log of the commands it sent"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="ice_ridge_dem" type="ridge_sim_node" name="ridge_sim" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <rosparam param="set" subst_value="true">[drive.mode=command, drive.command_timeout_s=$(arg command_timeout_s)]</rosparam>
    <param name="autostart" value="true"/>
    <param name="real_time_factor" type="double" value="$(arg real_time_factor)"/>
    <param name="record" value="$(arg record)"/>
    <param name="bag_dir" value="$(arg bag_dir)"/>
    <param name="command_log" value="$(arg command_log)"/>
  </node>
  <node pkg="ice_ridge_dem" type="force_controller" name="force_controller" output="screen" required="true">
    <param name="sim" value="/ridge_sim"/>
    <param name="setpoint_n" type="double" value="$(arg setpoint_n)"/>
    <param name="kp_mps_per_n" type="double" value="$(arg kp_mps_per_n)"/>
    <param name="ki_mps_per_ns" type="double" value="$(arg ki_mps_per_ns)"/>
    <param name="max_speed_mps" type="double" value="$(arg max_speed_mps)"/>
    <param name="log" value="$(arg controller_log)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find ice_ridge_dem)/config/ridge_sim.rviz -f section"/>
</launch>

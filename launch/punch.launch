<launch>
  <!-- The punch-through test served live: roslaunch ice_ridge_dem punch.launch [rviz:=true] [record:=true] -->
  <arg name="config" default="$(find ice_ridge_dem)/config/punch_quick.yaml" doc="punch config (config/punch_paper.yaml: the paper's keel)"/>
  <arg name="rviz" default="false" doc="start rviz with config/ridge_sim.rviz (apt-get install rviz)"/>
  <arg name="record" default="false" doc="one bag per punch run of the force, bond, status and run_info topics"/>
  <arg name="bag_dir" default="$(env HOME)/.ros" doc="where the bags go: bag_dir/ridge_sim_START_runN.bag"/>
  <arg name="autostart" default="false" doc="start the punch as soon as the keel is ready"/>
  <arg name="seed" default="-1" doc="keel seed; -1 keeps the config's run.seed"/>
  <arg name="real_time_factor" default="0.0" doc="0: as fast as possible; r &gt; 0: at most r s simulated per s of wall time"/>
  <arg name="frame_prefix" default="" doc="prefix of the tf frames world and indenter (two simulations side by side)"/>
  <arg name="publish_clock" default="true" doc="false when another node owns /clock"/>
  <arg name="section_plane" default="xz" doc="the section view's plane through the indenter axis: xz or yz"/>
  <arg name="section_width_m" default="1.0" doc="the section view's slab width, m, (0, 100]"/>
  <arg name="checkpoint" default="" doc="a file: ~save_checkpoint saves the run there, and the node goes on from it at start when it exists"/>
  <arg name="vtk_dir" default="" doc="a directory: each run's ParaView series in vtk_dir/runN/run.pvd, as ridge_dem --vtk"/>
  <arg name="vtk_interval_s" default="0.0" doc="simulated time between VTK sets, s (0: every force sample)"/>

  <param name="use_sim_time" value="true"/>
  <node pkg="ice_ridge_dem" type="ridge_sim_node" name="ridge_sim" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="record" value="$(arg record)"/>
    <param name="bag_dir" value="$(arg bag_dir)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="frame_prefix" value="$(arg frame_prefix)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="checkpoint" value="$(arg checkpoint)"/>
    <param name="section_plane" value="$(arg section_plane)"/>
    <param name="section_width_m" value="$(arg section_width_m)"/>
    <param name="vtk_dir" value="$(arg vtk_dir)"/>
    <param name="vtk_interval_s" value="$(arg vtk_interval_s)"/>
  </node>
  <!-- The fixed frame follows ~frame_prefix: rviz -f overrides the config file's. -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find ice_ridge_dem)/config/ridge_sim.rviz -f $(arg frame_prefix)section"/>
  <!-- record:=true: the node writes one bag per punch run (bag_dir/ridge_sim_<start>_run<N>.bag, unique across
       node starts) of the force, bond, status and run_info topics. -->
</launch>

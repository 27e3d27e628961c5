<!-- The whole closed loop in one world: simulator (/clock, odometry, tf), person, RGB-D camera, HPE +
     PoseErrNet, mapping + planner + trajectory server in one manager, the metrics node and the run
     recorder. It only includes the component launch files.
       roslaunch active_hpe world.launch world:=large_scale mode:=active lockstep:=true rviz:=true
     Wrappers with each world's scenario: open.launch, large_scale.launch, dense.launch.
     lockstep:=true makes sim time wait at every camera frame until hpe_node has handled it
     (/sim/frame_ack), so the loop behaves the same however slow the machine is. -->
<launch>
  <arg name="world" default="open" doc="open | large_scale | dense"/>
  <arg name="world_dir" default="$(find active_hpe)/config/worlds/$(arg world)"
       doc="folder with world.yaml + world.bt (scripts/generate_world --out DIR for other seeds)"/>
  <arg name="scenario" default="$(find active_hpe)/config/scenarios/open_challenging_pose.yaml"/>
  <arg name="mode" default="active" doc="active | front | side | back"/>
  <arg name="seed" default="0" doc="seed of the camera's depth noise (with depth_noise:=true)"/>
  <arg name="depth_noise" default="false"/>
  <arg name="prior_map" default="true"
       doc="true: the world's OctoMap (world.bt) fills what the depth camera has not seen; false: depth only"/>
  <arg name="lockstep" default="true"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="ack_timeout" default="2.0" doc="wall s the simulator waits for a frame's acknowledgement"/>
  <arg name="rviz" default="false" doc="rviz with config/active_hpe.rviz (headless: scripts/record_rviz)"/>
  <arg name="record" default="false" doc="true: the run recorder writes its files into output_dir"/>
  <arg name="output_dir" default="$(env PWD)/output/$(arg world)_$(arg mode)"/>
  <arg name="duration" default="0" doc="s of sim time, then the launch ends (0: runs until stopped)"/>
  <arg name="world_file" value="$(arg world_dir)/world.yaml"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find active_hpe)/launch/sim.launch">
    <arg name="world_file" value="$(arg world_file)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="ack_timeout" value="$(arg ack_timeout)"/>
  </include>
  <include file="$(find active_hpe)/launch/human.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="world" value="$(arg world_file)"/>
  </include>
  <include file="$(find active_hpe)/launch/camera.launch">
    <arg name="world_description" value="$(arg world_file)"/>
    <arg name="depth_noise" value="$(arg depth_noise)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <!-- frame_ack: the acknowledgement that releases the simulator's clock in lockstep. -->
  <include file="$(find active_hpe)/launch/hpe.launch">
    <arg name="frame_ack" value="$(arg lockstep)"/>
  </include>

  <include file="$(find active_hpe)/launch/mapping.launch">
    <arg name="prior_map" value="$(arg world_dir)/world.bt" if="$(arg prior_map)"/>
  </include>
  <include file="$(find active_hpe)/launch/planner.launch">
    <arg name="mode" value="$(arg mode)"/>
  </include>
  <!-- From depth alone: trajectories stop before unobserved space and keep 5 cm more clearance (the map
       holds only the trunks' visible surfaces, at cell accuracy), and the depth stream is the D435's
       depth imager (87 x 58 deg at 424 x 240), wider than the colour camera. -->
  <param name="/planner/observed_space/enabled" value="true" unless="$(arg prior_map)"/>
  <!-- A goal the front end cannot reach through observed space near the drone made it search the unknown
       space beyond until its node budget ran out: 150-230 ms of CPU (0.5-2 s of wall time on the shared
       machine, with the trajectory server's heartbeat silent meanwhile); what it does find there is cut
       at the first unobserved point anyway. The budget counts nodes created (those failures expanded 7-8,000
       of 20,000); successful searches expanded at most 1,852 (p99 155) in the large-scale forest. -->
  <param name="/planner/front_end/max_nodes" value="5000" unless="$(arg prior_map)"/>
  <param name="/planner/optimizer/min_clearance" value="0.45" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_width" value="424" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_height" value="240" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_fx" value="223.4" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_fy" value="223.4" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_cx" value="211.5" unless="$(arg prior_map)"/>
  <param name="/camera_sim_node/depth_cy" value="119.5" unless="$(arg prior_map)"/>

  <node pkg="active_hpe" type="metrics_node" name="metrics_node" output="screen">
    <remap from="~ground_truth" to="/camera/gt_keypoints"/>
    <remap from="~estimate" to="/hpe/keypoints"/>
    <remap from="~metrics" to="/metrics/pose"/>
  </node>
  <node pkg="active_hpe" type="run_recorder_node" name="run_recorder_node" output="screen" required="true">
    <param name="world_file" value="$(arg world_file)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="output_dir" value="$(arg output_dir)" if="$(arg record)"/>
    <param name="mode" value="$(arg mode)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find active_hpe)/config/active_hpe.rviz"/>
</launch>

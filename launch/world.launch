<!-- The whole closed loop in one world: simulator (/clock, odometry, tf), person, RGB-D camera, HPE +
     PoseErrNet, mapping + planner + trajectory server in one manager, the metrics node and the run
     recorder. It only includes the component launch files.
       roslaunch active_hpe world.launch world:=large_scale mode:=active lockstep:=true rviz:=true
     Wrappers with each world's scenario: open.launch, large_scale.launch, dense.launch.
     lockstep:=true (config/lockstep.yaml) makes sim time wait at every camera frame until the camera,
     hpe_node, mapping and the planner have handled it (/sim/frame_ack) and every odometry step for its
     position command, so the loop gives the same result however slow or loaded the machine is. -->
<launch>
  <arg name="world" default="open" doc="open | large_scale | dense"/>
  <arg name="world_dir" default="$(find active_hpe)/config/worlds/$(arg world)"
       doc="folder with world.yaml + world.bt (scripts/generate_world --out DIR for other seeds)"/>
  <arg name="scenario" default="$(find active_hpe)/config/scenarios/open_challenging_pose.yaml"/>
  <arg name="mode" default="active" doc="active | front | side | back"/>
  <arg name="seed" default="0" doc="seed of the camera's depth noise (with depth_noise:=true)"/>
  <arg name="depth_noise" default="false"/>
  <arg name="prior_map" default="false"
       doc="false: the map from depth alone (config/online_map.yaml); true: the world's OctoMap (world.bt) as the map's start, as at a mapped site"/>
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
  <include file="$(find active_hpe)/launch/hpe.launch"/>

  <include file="$(find active_hpe)/launch/mapping.launch">
    <arg name="prior_map" value="$(arg world_dir)/world.bt" if="$(arg prior_map)"/>
  </include>
  <include file="$(find active_hpe)/launch/planner.launch">
    <arg name="mode" value="$(arg mode)"/>
  </include>
  <!-- From depth alone (the default, as a vehicle flies): the online profile wins over the nodes' own files. -->
  <rosparam command="load" file="$(find active_hpe)/config/online_map.yaml" unless="$(arg prior_map)"/>
  <rosparam command="load" file="$(find active_hpe)/config/lockstep.yaml" if="$(arg lockstep)"/>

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

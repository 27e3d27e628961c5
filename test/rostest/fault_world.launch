<!-- The fault rostests' system: the closed loop of launch/world.launch in the open world (lockstep, prior
     map), built from the same component launch files, with the fault injector (fault_injector.py)
     between three streams and their readers, and the checker (fault_check.py).
     The publishers of odometry, depth and the perception field are remapped to /fault/raw/* (only
     theirs: a nodelet chains a remap of its manager with its own, so a remap around the readers would
     move them too), and the injector relays the streams back to the usual topics. hpe_node is respawned
     when it dies instead of ending the launch. -->
<launch>
  <arg name="test_name"/>
  <arg name="faults" doc="the injector's schedule, a YAML list (active_hpe.reliability.faults)"/>
  <arg name="duration" default="16.0" doc="s of sim time to check"/>
  <arg name="world_dir" value="$(find active_hpe)/config/worlds/open"/>
  <arg name="world_file" value="$(arg world_dir)/world.yaml"/>

  <param name="/use_sim_time" value="true"/>
  <group>
    <remap from="/sim/odom" to="/fault/raw/odom"/>
    <!-- ack_timeout 0.3 s: while hpe_node is down, sim time goes on at up to 3 frames per wall second. -->
    <include file="$(find active_hpe)/launch/sim.launch">
      <arg name="world_file" value="$(arg world_file)"/>
      <arg name="lockstep" value="true"/>
      <arg name="ack_timeout" value="0.3"/>
    </include>
  </group>
  <include file="$(find active_hpe)/launch/human.launch">
    <arg name="scenario" value="$(find active_hpe)/config/scenarios/open_challenging_pose.yaml"/>
    <arg name="world" value="$(arg world_file)"/>
  </include>
  <group>
    <remap from="/camera/depth/image_raw" to="/fault/raw/depth"/>
    <include file="$(find active_hpe)/launch/camera.launch">
      <arg name="world_description" value="$(arg world_file)"/>
    </include>
  </group>
  <group>
    <remap from="/hpe/perception_field" to="/fault/raw/perception_field"/>
    <include file="$(find active_hpe)/launch/hpe.launch">
      <arg name="frame_ack" value="true"/>
      <arg name="respawn" value="true"/>
    </include>
  </group>
  <include file="$(find active_hpe)/launch/mapping.launch">
    <arg name="prior_map" value="$(arg world_dir)/world.bt"/>
  </include>
  <include file="$(find active_hpe)/launch/planner.launch">
    <arg name="mode" value="active"/>
  </include>
  <node pkg="active_hpe" type="metrics_node" name="metrics_node">
    <remap from="~ground_truth" to="/camera/gt_keypoints"/>
    <remap from="~estimate" to="/hpe/keypoints"/>
    <remap from="~metrics" to="/metrics/pose"/>
  </node>
  <node pkg="active_hpe" type="run_recorder_node" name="run_recorder_node">
    <param name="world_file" value="$(arg world_file)"/>
  </node>

  <node pkg="active_hpe" type="fault_injector.py" name="fault_injector" output="screen">
    <rosparam param="faults" subst_value="true">$(arg faults)</rosparam>
    <remap from="~depth_in" to="/fault/raw/depth"/>
    <remap from="~field_in" to="/fault/raw/perception_field"/>
    <remap from="~odom_in" to="/fault/raw/odom"/>
    <rosparam param="simulator_remaps">[[/sim/odom, /fault/raw/odom]]</rosparam>
  </node>

  <test test-name="$(arg test_name)" pkg="active_hpe" type="fault_check.py" time-limit="720">
    <param name="duration" value="$(arg duration)"/>
    <param name="world_file" value="$(arg world_file)"/>
    <rosparam param="nodes">[/sim_manager, /active_hpe_manager, /human_sim_node, /camera_sim_node, /hpe_node,
                             /metrics_node, /run_recorder_node, /fault_injector]</rosparam>
    <rosparam param="nodelets">[[/sim_manager, /quadrotor_sim], [/active_hpe_manager, /mapping],
                                [/active_hpe_manager, /planner], [/active_hpe_manager, /traj_server]]</rosparam>
  </test>
</launch>

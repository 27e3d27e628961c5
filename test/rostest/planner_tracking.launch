<!-- The flying stack on a static map with the simulated person walking the large-scale forest's path:
     simulator (/clock, odometry, tf), human_sim_node (no renderer), an empty depth stream so the
     mapping nodelet moves its window over the prior map, mapping + planner + trajectory server in one
     manager, and a checker. -->
<launch>
  <arg name="mode"/>
  <arg name="world" default="large_scale"/>
  <arg name="duration" default="25.0"/>
  <arg name="kill_planner" default="false"/>
  <arg name="test_name" default="planner_tracks_$(arg mode)"/>
  <arg name="synthetic_field" default="false" doc="true: a stand-in hpe_node whose field prefers the side view"/>
  <arg name="world_dir" value="$(find active_hpe)/config/worlds/$(arg world)"/>

  <param name="/use_sim_time" value="true"/>
  <include file="$(find active_hpe)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
  <node pkg="active_hpe" type="human_sim_node" name="human_sim_node">
    <param name="scenario" value="$(find active_hpe)/test/rostest/planner_walk.yaml"/>
    <param name="world" value="$(arg world_dir)/world.yaml"/>
  </node>
  <node pkg="active_hpe" type="empty_depth_stream.py" name="empty_depth_stream"/>
  <node if="$(arg synthetic_field)" pkg="active_hpe" type="synthetic_field.py" name="synthetic_field"/>
  <include file="$(find active_hpe)/launch/mapping.launch">
    <arg name="prior_map" value="$(arg world_dir)/world.bt"/>
  </include>
  <include file="$(find active_hpe)/launch/planner.launch">
    <arg name="mode" value="$(arg mode)"/>
  </include>
  <test test-name="$(arg test_name)" pkg="active_hpe" type="planner_tracking_check.py" time-limit="240">
    <param name="mode" value="$(arg mode)"/>
    <param name="expected_view" value="side" if="$(arg synthetic_field)"/>
    <param name="expected_view" value="$(arg mode)" unless="$(arg synthetic_field)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="kill_planner" value="$(arg kill_planner)"/>
    <param name="world" value="$(arg world_dir)/world.yaml"/>
    <rosparam command="load" file="$(find active_hpe)/config/planner.yaml" ns="planner"/>
  </test>
</launch>

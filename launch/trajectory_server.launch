<!-- The trajectory server nodelet in a manager (the planner and mapping nodelets join the same one). -->
<launch>
  <arg name="manager" default="active_hpe_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="bspline_topic" default="/planning/bspline"/>
  <arg name="heartbeat_topic" default="/planning/heartbeat"/>
  <arg name="position_cmd_topic" default="/sim/position_cmd"/>
  <arg name="odom_topic" default="/sim/odom" doc="the odometry commands answer (command_on_odometry)"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="traj_server" args="load active_hpe/TrajServerNodelet $(arg manager) --no-bond" output="screen">
    <rosparam command="load" file="$(find active_hpe)/config/trajectory_server.yaml"/>
    <remap from="~bspline" to="$(arg bspline_topic)"/>
    <remap from="~heartbeat" to="$(arg heartbeat_topic)"/>
    <remap from="~position_cmd" to="$(arg position_cmd_topic)"/>
    <remap from="~odom" to="$(arg odom_topic)"/>
  </node>
</launch>

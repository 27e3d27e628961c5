<!-- PlannerNodelet + TrajServerNodelet, in the manager that also holds MappingNodelet (the planner
     reads its map by pointer). Topics: in /sim/odom, /human/state, /hpe/perception_field;
     out /planning/bspline, /planning/heartbeat -> trajectory server -> /sim/position_cmd. -->
<launch>
  <arg name="manager" default="active_hpe_manager"/>
  <arg name="start_manager" default="false" doc="true: start the manager here (no mapping launch)"/>
  <arg name="mode" default="active"/>
  <arg name="config" default="$(find active_hpe)/config/planner.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="planner" args="load active_hpe/PlannerNodelet $(arg manager) --no-bond"
        output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <remap from="~odom" to="/sim/odom"/>
    <remap from="~subject" to="/human/state"/>
    <remap from="~perception_field" to="/hpe/perception_field"/>
    <remap from="~bspline" to="/planning/bspline"/>
    <remap from="~heartbeat" to="/planning/heartbeat"/>
  </node>
  <include file="$(find active_hpe)/launch/trajectory_server.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>
</launch>

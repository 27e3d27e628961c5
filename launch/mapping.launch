<launch>
  <!-- MappingNodelet: depth + tf -> occupancy grid and ESDF. Run it in the same manager as the
       planner (the planner reads the map by pointer through MapRegistry, key ~map_name). -->
  <arg name="manager" default="active_hpe_manager" doc="nodelet manager to load into"/>
  <arg name="start_manager" default="true" doc="false: the manager is started by another launch file"/>
  <arg name="depth_topic" default="/camera/depth/image_raw"/>
  <arg name="camera_info_topic" default="/camera/depth/camera_info"/>
  <arg name="prior_map" default="" doc="optional .bt prior map"/>
  <arg name="config" default="$(find active_hpe)/config/mapping.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="mapping" args="load active_hpe/MappingNodelet $(arg manager) --no-bond"
        output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="prior_map" value="$(arg prior_map)"/>
    <remap from="depth" to="$(arg depth_topic)"/>
    <remap from="camera_info" to="$(arg camera_info_topic)"/>
  </node>
</launch>

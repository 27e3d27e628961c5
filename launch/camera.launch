<launch>
  <!-- The simulated RGB-D camera: /camera/color/*, /camera/depth/*, /camera/gt_keypoints (see the
       node's docstring). Needs tf world -> camera and /clock (the quadrotor simulator gives both). -->
  <arg name="world_description" default="" doc="world.yaml of scripts/generate_world; empty: bare ground"/>
  <arg name="depth_encoding" default="32FC1" doc="32FC1 (m) or 16UC1 (mm)"/>
  <arg name="depth_noise" default="false"/>
  <arg name="render_person" default="true"/>
  <arg name="seed" default="0" doc="seed of the depth noise (with depth_noise:=true)"/>
  <node pkg="active_hpe" type="camera_sim_node" name="camera_sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find active_hpe)/config/camera.yaml"/>
    <param name="world_description" value="$(arg world_description)"/>
    <param name="depth_encoding" value="$(arg depth_encoding)"/>
    <param name="depth_noise" value="$(arg depth_noise)"/>
    <param name="render_person" value="$(arg render_person)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>

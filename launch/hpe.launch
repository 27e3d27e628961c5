<launch>
  <!-- hpe_node: /camera/color/image_raw -> /hpe/keypoints, /hpe/perception_field, /hpe/diagnostics, /hpe/overlay. -->
  <arg name="model_path" default="$(find active_hpe)/models/poseerrnet.onnx"/>
  <arg name="config" default="$(find active_hpe)/config/hpe.yaml"/>
  <arg name="backend" default="blazepose"/>
  <arg name="output" default="screen"/>
  <arg name="frame_ack" default="false" doc="true: acknowledge every handled frame on /sim/frame_ack (the simulator's lockstep)"/>
  <arg name="respawn" default="false" doc="true: roslaunch restarts the node when it dies (the fault tests); false: its death ends the launch"/>
  <node pkg="active_hpe" type="hpe_node" name="hpe_node" output="$(arg output)" required="$(eval not respawn)"
        respawn="$(arg respawn)" respawn_delay="2">
    <rosparam command="load" file="$(arg config)"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="frame_ack" value="$(arg frame_ack)"/>
  </node>
</launch>

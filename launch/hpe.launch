<launch>
  <!-- hpe_node: /camera/color/image_raw -> /hpe/keypoints, /hpe/perception_field, /hpe/diagnostics, /hpe/overlay. -->
  <arg name="model_path" default="$(find active_hpe)/models/poseerrnet.onnx"/>
  <arg name="config" default="$(find active_hpe)/config/hpe.yaml"/>
  <arg name="backend" default="blazepose"/>
  <arg name="output" default="screen"/>
  <node pkg="active_hpe" type="hpe_node" name="hpe_node" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="backend" value="$(arg backend)"/>
  </node>
</launch>

<launch>
  <!-- The simulated person: HumanState, tf world -> human and the ground-truth skeleton markers. -->
  <arg name="scenario" default="$(find active_hpe)/config/scenarios/forest_walk.yaml"/>
  <arg name="world" default="" doc="world description YAML (scripts/generate_world); overrides the scenario's"/>
  <arg name="rate" default="30.0"/>
  <node pkg="active_hpe" type="human_sim_node" name="human_sim_node" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
  </node>
</launch>

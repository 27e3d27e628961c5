<!-- One <library> per module nodelet library. -->
<class_libraries>
  <library path="lib/libactive_hpe_sim_nodelet">
    <class name="active_hpe/QuadrotorSimNodelet" type="active_hpe::sim::QuadrotorSimNodelet" base_class_type="nodelet::Nodelet">
      <description>SO(3) quadrotor + gimbal simulator: PositionCommand in, Odometry, tf and /clock out.</description>
    </class>
  </library>
  <library path="lib/libactive_hpe_control_nodelet">
    <class name="active_hpe/TrajServerNodelet" type="active_hpe::control::TrajServerNodelet" base_class_type="nodelet::Nodelet">
      <description>B-spline trajectories -> PositionCommand at a fixed rate, with a heartbeat watchdog.</description>
    </class>
  </library>
  <library path="lib/libactive_hpe_mapping_nodelet">
    <class name="active_hpe/MappingNodelet" type="active_hpe::mapping::MappingNodelet" base_class_type="nodelet::Nodelet">
      <description>Depth + tf -> occupancy grid and ESDF, shared in-process with the planner (MapRegistry).</description>
    </class>
  </library>
  <library path="lib/libactive_hpe_planning_nodelet">
    <class name="active_hpe/PlannerNodelet" type="active_hpe::planning::PlannerNodelet" base_class_type="nodelet::Nodelet">
      <description>Perception-aware tracking planner: viewpoint selection, kinodynamic A*, B-spline optimisation with J_pose.</description>
    </class>
  </library>
</class_libraries>

# PlannerNodelet (src/planning): perception-aware tracking planner. Every key is optional (the
# library's defaults); a value that makes no sense, or a key it does not know (a misspelling), stops
# the nodelet at start, naming it.
map_name: local_map          # the MappingNodelet's map_name (MapRegistry, same manager)
frame_id: world
mode: active                 # active | front | side | back (also at run time: ~set_mode)
replan_rate: 15.0            # Hz (the paper's navigation rate)
safety_check_rate: 20.0      # Hz: the executing trajectory against the latest map
replan_latency: 0.05         # s: a new trajectory starts this far ahead of now
max_tracking_error: 1.0      # m: replan from odometry when farther from the trajectory
frame_ack: false             # true (config/lockstep.yaml): plan every camera frame once its field and map are in, and acknowledge it
map_node: /mapping           # with frame_ack: the mapping nodelet whose acknowledgement says the map has the frame

max_velocity: 2.5            # m/s, path speed
max_acceleration: 3.0        # m/s^2
optimizer:
  lambda_p: 2.0              # weight of J_pose (active mode only)
  subject_weight: 20.0       # weight of the keep-out around the subject (every mode)
  visibility_weight: 2.0     # weight of the subject's line of sight along the trajectory (every mode; 0: off)
  safety_margin: 0.7         # m: rho of the collision penalty
  min_clearance: 0.4         # m of ESDF: a trajectory closer than this to an obstacle is refused
retiming:                    # time re-allocation along the path (src/planning path_retiming.h)
  normal_acceleration_share: 0.8  # of max_acceleration that turning may take; the rest speeds up / brakes
  limit_margin: 0.9          # the speed profile aims at this fraction of both limits
observed_space:              # commit only to what the depth camera has observed (observed_space.h)
  enabled: false             # true: every trajectory can stop before unobserved space; world.launch sets
                             #   it with prior_map:=false (the map from depth alone)
  body_radius: 0.3           # m: the tube around the path that must have been observed
  stop_margin: 0.2           # m between the planned stop and the first unobserved point
field:                       # the preferred band of viewing distances from the subject's pelvis
  min_distance: 3.5
  max_distance: 5.0
pesdf:
  lambda: 0.5                # P = lambda * perception + (1 - lambda) * ESDF
  rho: 1.0                   # m
viewpoints:
  look_at_height: 1.0        # m above the ground: the pelvis, where the hemisphere is centred
  collision_margin: 0.8      # m of ESDF at a viewpoint
  min_height: 1.0
  max_height: 3.5
  switch_gain: 0.05          # a new view must be this much better to take over
  switch_gain_per_radian: 0.02  # and better by this much more per radian round the subject from the current view
visibility:                  # the line of sight to the subject along the trajectory (subject_visibility.h)
  margin: 0.5                # m: a line of sight closer than this to an obstacle costs
  spacing: 0.3               # m between its samples
  subject_clearance: 1.0     # m short of the subject where it ends (the person is in the map too)
prediction_time: 0.5         # s: the goal is placed where the subject will be
subject_keep_out: 2.0        # m, horizontal: the trajectory keeps off the subject's path until then (0: off)
heading_speed: 0.5           # m/s: the body faces its velocity plus this towards the subject (hovering: the
                             #   subject; flying: the way ahead, for the depth camera; the gimbal pans)
field_hold_time: 1.5         # s: an older field no longer guides; then the default view
default_view_angle_deg: 0.0  # from the subject's heading, without a field (front)
baseline_elevation_deg: 20.0 # fixed-view modes
odometry_timeout: 0.5        # s: older odometry -> EMERGENCY_STOP
subject_timeout: 1.0         # s: older subject -> HOVER, turned towards its last position
max_plan_failures: 5

# The profile of flight on the map from depth alone (world.launch prior_map:=false, the default): what
# the planner and the camera change when nothing but the depth camera tells where the trunks are.
# Loaded by launch/world.launch after every node's own file, so these values win.
planner:
  # Commit only to observed space: every trajectory can stop 0.2 m before the first point of its path
  # whose cross-section the camera has not seen free (src/planning/observed_space.h).
  observed_space:
    enabled: true
  # A goal the front end cannot reach through observed space made it search the unknown space beyond
  # until its budget ran out (150-230 ms of CPU at 20,000 nodes); what it finds there is cut at the first
  # unobserved point anyway. Successful searches created at most 1,852 nodes (p99 155) in the
  # large-scale forest.
  front_end:
    max_nodes: 5000
  # The map holds only the trunks' visible surfaces, at cell accuracy: 5 cm more clearance.
  optimizer:
    min_clearance: 0.45
# Pixels without a return clear free space up to max_range, as EGO-Planner's map treats a zero depth:
# in the open, nothing else ever observes the space at and above the camera's height, where the
# hemisphere's viewpoints are (a frame with too few returns, a blind sensor, clears nothing).
mapping:
  clear_no_return: true
# The depth stream of a D435's depth imager (87 x 58 deg at 424 x 240), fixed to the body and looking
# forward, where the planner turns the body to fly (the colour camera on the gimbal frames the person):
# a camera that only ever looks at the person never sees the space the drone backs or sidesteps into.
camera_sim_node:
  depth_frame_id: depth_camera
  depth_width: 424
  depth_height: 240
  depth_fx: 223.4
  depth_fy: 223.4
  depth_cx: 211.5
  depth_cy: 119.5

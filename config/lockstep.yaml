# The simulator's lockstep (world.launch lockstep:=true, the default): the closed loop gives the same
# result run after run, however fast or loaded the machine is. Loaded by launch/world.launch after
# every node's own file, so these values win.
#  - Sim time 0 is held until every acknowledger is ready; then each camera frame's time is held until
#    every acknowledger has acknowledged that frame on /sim/frame_ack.
#  - The camera renders the person's state of the frame's own time, hpe_node answers every frame with a
#    field, the mapping nodelet acknowledges once the map has the frame's depth image, and the planner
#    plans each frame once its field, map, odometry and subject are in, then acknowledges it.
#  - Every odometry step waits for the position command that answers it, which takes effect at that
#    step (the trajectory server commands on odometry instead of on its own timer).
quadrotor_sim:
  clock:
    lockstep: true
    # /human/state: the person's state of the frame's time has reached the simulator, whose gimbal aims
    # from it (the person's node publishes at exact multiples of its period, time 0 latched).
    acknowledgers: [/camera_sim_node, /hpe_node, /mapping, /planner, /human/state]
    await_commands: true
camera_sim_node:
  frame_ack: true
hpe_node:
  frame_ack: true
mapping:
  frame_ack: true
planner:
  frame_ack: true
  map_node: /mapping
traj_server:
  command_on_odometry: true

# camera_sim_node: a D435-like RGB-D camera (colour + depth) rendered on CPU at sim time.
# Every key is a private parameter of the node (active_hpe.render.camera_sim.CameraSimConfig);
# unknown keys are rejected at start.

# Intrinsics of the colour stream at 640x480 (a D435 colour camera: 69 x 42 deg). A wider lens leaves
# a person 4.5 m away too small for BlazePose.
width: 640
height: 480
fx: 615.0
fy: 615.0
cx: 319.5
cy: 239.5

# The depth stream's own intrinsics; depth_width 0: aligned to the colour image (same intrinsics).
# world.launch gives the D435's depth imager (87 x 58 deg, 424 x 240) with prior_map:=false, where the
# map comes from depth alone and must see beside the flight path.
depth_width: 0
depth_height: 0
depth_fx: 0.0
depth_fy: 0.0
depth_cx: 0.0
depth_cy: 0.0

rate: 15.0                      # Hz of sim time (the paper runs perception at 15 Hz)
frame_id: camera                # the optical frame (z forward, x right, y down) of the simulator's gimbal
depth_frame_id: ""              # the depth stream's optical frame; empty: frame_id (world.launch gives the
                                #   body-fixed depth_camera with prior_map:=false)
world_frame: world
world_description: ""           # world.yaml written by scripts/generate_world; empty: bare ground

# Depth stream: 32FC1 metres or 16UC1 millimetres (the D435's native format); 0 = no return.
depth_encoding: 32FC1
depth_min_range: 0.2            # m
depth_max_range: 10.0           # m
depth_noise: false              # Gaussian noise with sigma = depth_noise_coefficient * depth^2
depth_noise_coefficient: 0.0042 # 1/m: the D435's 0.08 px sub-pixel error, 50 mm baseline, 385 px focal length
seed: 0                         # of the depth noise

shadows: true                   # sun shadows (static scene once, the person every frame)
render_far: 100.0               # m the colour image sees (sky beyond)
tf_timeout: 0.05                # s to wait for the camera pose of a frame (sim or wall time, whichever ends first)
render_person: true             # draw the person of /human/state, publish /camera/gt_keypoints
person_timeout: 0.5             # s: an older person state is stale and not drawn

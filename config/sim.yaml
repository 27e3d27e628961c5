# QuadrotorSimNodelet parameters (src/sim/ros_params.cpp reads them; defaults in the library Configs).
# A key it does not know (a misspelling) stops it at start, naming the key.
tick_rate: 500.0          # wall Hz of the physics/clock loop
odom_rate: 100.0          # sim Hz of /sim/odom and tf world -> base_link -> camera, depth_camera
marker_rate: 10.0         # sim Hz of the drone and frustum markers
frustum_depth: 2.0        # m
subject_target_height: 1.0  # m above the person's root that the gimbal keeps centred
collision_radius: 0.25    # m
world_frame: world
body_frame: base_link
camera_frame: camera             # the gimbal's colour camera (optical frame)
depth_camera_frame: depth_camera # the body-fixed depth camera, looking forward (optical frame)
depth_mount_offset: [0.12, 0.0, 0.0]  # m in base_link
depth_mount_pitch: 0.0           # rad, positive down

clock:
  step: 0.0016666666666666668  # s: physics at 600 Hz (RK4), 40 steps per 15 Hz camera frame, so lockstep holds at exact frame times
  real_time_factor: 1.0   # <= 0: as fast as possible
  max_steps_per_tick: 200
  lockstep: false         # true: sim time holds at each camera frame until /sim/frame_ack
  camera_rate: 15.0       # Hz of the camera frames lockstep holds at
  # Lockstep: the nodes whose acknowledgement (/sim/frame_ack, frame_id = the node's name) every frame
  # waits for; time 0 waits for each to say it is ready (an acknowledgement stamped 0).
  acknowledgers: [/hpe_node]
  await_commands: false   # lockstep: every odometry step waits for the position command stamped with it
  ack_timeout: 1.0        # wall s a frame or a command is waited for
  startup_timeout: 120.0  # wall s time 0 is held for the acknowledgers to be ready

quadrotor:                # a 1 kg, 0.52 m quadrotor (kr_mav's so3 simulator defaults)
  mass: 0.98
  inertia_diagonal: [2.64e-3, 2.64e-3, 4.96e-3]
  arm_length: 0.26
  thrust_coefficient: 8.98132e-9
  moment_coefficient: 1.1695e-10
  motor_time_constant: 0.02
  min_rpm: 1200.0
  max_rpm: 35000.0
  drag_coefficient: 0.1
  gravity: 9.81

controller:
  position_gain: [5.0, 5.0, 6.0]
  velocity_gain: [4.0, 4.0, 4.5]
  attitude_gain: [400.0, 400.0, 100.0]
  angular_rate_gain: [32.0, 32.0, 16.0]
  max_tilt: 0.6
  max_acceleration: 15.0

gimbal:                   # pan-tilt, stabilised in world; it pans to keep the subject centred
  max_rate: 1.5           # rad/s of pitch
  max_pan_rate: 3.0       # rad/s of pan
  min_pitch: -0.5         # rad, up
  max_pitch: 1.4          # rad, down
  mount_offset: [0.1, 0.0, -0.05]
# camera_file: the frustum marker's intrinsics (width, height, fx, fy, cx, cy) come from the camera
#   simulator's config/camera.yaml (sim.launch sets it).

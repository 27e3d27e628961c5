# TrajServerNodelet (src/control): B-spline -> PositionCommand. A key it does not know stops it at start.
heartbeat_timeout: 0.5   # s without a planner heartbeat before holding position
max_yaw_rate: 2.0        # rad/s
command_rate: 100.0      # Hz of sim time
command_on_odometry: false  # true: one command per odometry message, stamped with it (the simulator's lockstep)
frame_id: world

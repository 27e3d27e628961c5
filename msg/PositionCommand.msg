# A full-state setpoint for the position controller (quadrotor_msgs/PositionCommand's layout).
Header header                        # frame_id: world
geometry_msgs/Point position         # m
geometry_msgs/Vector3 velocity       # m/s
geometry_msgs/Vector3 acceleration   # m/s^2, feed-forward
float64 yaw                          # rad
float64 yaw_dot                      # rad/s
float64 gimbal_pitch                 # rad, positive down; NaN: the gimbal keeps the subject centred itself
int64 trajectory_id                  # the Bspline being followed, 0 when holding
uint8 TRAJECTORY_STATUS_EMPTY=0      # nothing received yet
uint8 TRAJECTORY_STATUS_READY=1      # following a trajectory
uint8 TRAJECTORY_STATUS_COMPLETED=2  # past the end: holding its last point
uint8 TRAJECTORY_STATUS_HOLD=3       # the planner went silent: holding position
uint8 trajectory_status

# A uniform B-spline trajectory for the trajectory server (EGO-Planner's layout, with gimbal pitch).
Header header                        # frame_id: world
int64 trajectory_id                  # increases with every new trajectory of one planner
time start_time                      # the time at which the spline's parameter is knots[order]
int32 order                          # degree p of the position spline (3 = cubic)
float64[] knots                      # uniform knot vector, n + p + 2 entries for n + 1 control points (s)
geometry_msgs/Point[] pos_pts        # position control points in world (m)
float64 yaw_dt                       # knot span of the yaw and pitch splines (s), same degree
float64[] yaw_pts                    # yaw control points (rad), empty: keep the current yaw
float64[] pitch_pts                  # gimbal pitch control points (rad, positive down), empty: gimbal tracks itself

# The 3-D perception guidance field: PoseErrNet's predicted HPE error for every view of a hemisphere
# around the subject, computed from one colour image.
#
# Grid: num_azimuth columns x num_elevation rows (default 24 x 3). Azimuth is camera-relative:
# column a is at azimuth a * azimuth_step, where azimuth 0 is the direction from the subject to the
# camera that took the image and positive azimuth turns counter-clockwise seen from above. Elevation
# is absolute (above the horizontal).
Header header                        # stamp of the source image; frame_id: world
bool valid                           # false: no person or no spine seen; errors empty, cells -1
uint32 num_azimuth                   # A
uint32 num_elevation                 # E
float32 azimuth_step                 # rad between columns (2 pi / A)
float32[] elevations                 # rad, E entries, ascending
float32[] errors                     # A * E predicted per-view errors in [0, 1]; cell (a, e) at e * A + a
int32 best_cell                      # index into errors of the lowest error, -1 if not valid
int32 second_best_cell               # index of the second lowest error, -1 if not valid
geometry_msgs/Pose camera_pose       # pose in world of the (optical) camera that took the image
geometry_msgs/Point subject_position # the subject's root in world when the image was taken

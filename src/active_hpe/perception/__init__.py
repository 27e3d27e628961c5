"""The HPE node's logic, ROS-free: image decoding, the perception pipeline (HPE -> normalisation ->
PoseErrNet -> the camera-relative field), the geometry of rays and the ground, temporal smoothing,
latency statistics, the video overlay and the picture of the field."""

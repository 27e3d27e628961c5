"""active_hpe: active human pose estimation from a drone (ROS-free Python core)."""

#!/usr/bin/env python3
"""Test helper: a depth camera that sees nothing (every pixel "no return") at 10 Hz of sim time, so the
mapping nodelet follows the camera with its window and fills it from the prior map alone."""

import numpy as np
import rospy
from sensor_msgs.msg import CameraInfo, Image


def main():
    rospy.init_node("empty_depth_stream")
    depth_pub = rospy.Publisher("/camera/depth/image_raw", Image, queue_size=2)
    info_pub = rospy.Publisher("/camera/depth/camera_info", CameraInfo, queue_size=2)
    width, height, f = 640, 480, 615.0
    image = Image(height=height, width=width, encoding="32FC1", is_bigendian=0, step=4 * width,
                  data=np.zeros((height, width), dtype=np.float32).tobytes())
    info = CameraInfo(width=width, height=height, K=[f, 0, 319.5, 0, f, 239.5, 0, 0, 1], distortion_model="plumb_bob",
                      D=[0.0] * 5, R=[1, 0, 0, 0, 1, 0, 0, 0, 1], P=[f, 0, 319.5, 0, 0, f, 239.5, 0, 0, 0, 1, 0])
    rate = rospy.Rate(10.0)
    while not rospy.is_shutdown():
        now = rospy.Time.now()
        if now.to_sec() > 0.1:
            # A little in the past: the simulator's tf for that time is there by then.
            image.header.stamp = info.header.stamp = now - rospy.Duration(0.02)
            image.header.frame_id = info.header.frame_id = "camera"
            depth_pub.publish(image)
            info_pub.publish(info)
        try:
            rate.sleep()
        except rospy.ROSTimeMovedBackwardsException:
            pass
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()

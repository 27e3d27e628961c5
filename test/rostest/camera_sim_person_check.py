#!/usr/bin/env python3
"""rostest: the person of /human/state appears in camera_sim_node's depth where its ground-truth
keypoints say, and the ground truth marks what the camera can see."""

import threading
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image

from active_hpe.msg import Keypoints2D

FRAMES = 10


class CameraSimPersonTest(unittest.TestCase):
    def test_person_in_depth_at_its_keypoints(self):
        lock = threading.Lock()
        depth, truth = {}, {}

        def store(table):
            def callback(msg):
                with lock:
                    table[msg.header.stamp] = msg
            return callback

        subscribers = [rospy.Subscriber("/camera/depth/image_raw", Image, store(depth), queue_size=20),
                       rospy.Subscriber("/camera/gt_keypoints", Keypoints2D, store(truth), queue_size=20)]
        pairs = []
        for _ in range(12000):               # at most ~120 s of wall time
            with lock:
                pairs = [(depth[s], truth[s]) for s in truth if s in depth and truth[s].person_detected]
            if len(pairs) >= FRAMES:
                break
            rospy.rostime.wallsleep(0.01)
        for subscriber in subscribers:
            subscriber.unregister()
        self.assertGreaterEqual(len(pairs), FRAMES, "too few frames with the person")

        for depth_msg, truth_msg in pairs:
            image = np.frombuffer(depth_msg.data, dtype=np.float32).reshape(depth_msg.height, depth_msg.width)
            xy = np.column_stack([truth_msg.x, truth_msg.y])
            visible = np.frombuffer(bytes(truth_msg.visibility), np.uint8) == Keypoints2D.VISIBILITY_VISIBLE
            self.assertGreaterEqual(visible.sum(), 5)
            # Above the horizon (the camera looks level) the bare world shows only sky: a depth of
            # about 4 m there is the person, drawn where its keypoints are.
            above = visible & (xy[:, 1] < 230)
            self.assertGreaterEqual(above.sum(), 3)
            for u, v in np.rint(xy[above]).astype(int):
                self.assertTrue(3.4 < image[v, u] < 4.6, f"depth {image[v, u]} at keypoint pixel ({u}, {v})")
            self.assertEqual(image[5, 5], 0.0)    # sky in the corner


if __name__ == "__main__":
    rospy.init_node("camera_sim_person_check")
    rostest.rosrun("active_hpe", "camera_sim_person_check", CameraSimPersonTest)

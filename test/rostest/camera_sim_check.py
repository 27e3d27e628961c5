#!/usr/bin/env python3
"""rostest: camera_sim_node publishes colour, depth and camera info at its rate on sim time, with
matching stamps, and the depth of the trunk it looks at is right (the pose came from tf)."""

import collections
import threading
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image

from active_hpe.msg import Keypoints2D

RATE = 15.0
WINDOW = 3.0                 # s of sim time counted
TOPICS = {"/camera/color/image_raw": Image, "/camera/color/camera_info": CameraInfo,
          "/camera/depth/image_raw": Image, "/camera/depth/camera_info": CameraInfo,
          "/camera/gt_keypoints": Keypoints2D}


class CameraSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.messages = collections.defaultdict(list)
        cls.subscribers = [rospy.Subscriber(topic, kind, cls.store, callback_args=topic, queue_size=50)
                           for topic, kind in TOPICS.items()]
        # Collect from the first colour frame until WINDOW s of sim time later (at most ~120 s of wall time).
        start = None
        for _ in range(12000):
            with cls.lock:
                colour = cls.messages["/camera/color/image_raw"]
                if colour and start is None:
                    start = colour[0].header.stamp.to_sec()
            if start is not None and rospy.get_time() > start + WINDOW + 0.5:
                break
            rospy.rostime.wallsleep(0.01)
        cls.start = start

    @classmethod
    def store(cls, msg, topic):
        with cls.lock:
            cls.messages[topic].append(msg)

    def in_window(self, topic):
        with self.lock:
            return [m for m in self.messages[topic] if self.start <= m.header.stamp.to_sec() < self.start + WINDOW]

    def test_frames_arrive_at_the_rate_on_sim_time(self):
        self.assertIsNotNone(self.start, "no colour image at all")
        stamps = [m.header.stamp.to_sec() for m in self.in_window("/camera/color/image_raw")]
        # Stamps are ticks of 1 / RATE; the slowed clock leaves time to render every one of them.
        ticks = np.array(stamps) * RATE
        np.testing.assert_allclose(ticks, np.rint(ticks), atol=1e-4)
        self.assertGreaterEqual(len(stamps), 0.8 * RATE * WINDOW)
        self.assertLessEqual(len(stamps), RATE * WINDOW + 1)
        self.assertTrue(np.all(np.diff(stamps) > 0))

    def test_no_frame_before_the_camera_has_a_pose(self):
        self.assertIsNotNone(self.start, "no colour image at all")
        self.assertGreaterEqual(self.start, 1.0 - 1e-6)   # tf starts at 1 s: earlier frames were skipped

    def test_every_topic_has_the_same_stamps_and_frame(self):
        colour = {m.header.stamp for m in self.in_window("/camera/color/image_raw")}
        self.assertTrue(colour)
        for topic in TOPICS:
            msgs = self.in_window(topic)
            self.assertEqual({m.header.stamp for m in msgs}, colour, topic)
            self.assertTrue(all(m.header.frame_id == "camera" for m in msgs), topic)

    def test_images_and_intrinsics(self):
        colour = self.in_window("/camera/color/image_raw")[-1]
        depth = self.in_window("/camera/depth/image_raw")[-1]
        info = self.in_window("/camera/depth/camera_info")[-1]
        self.assertEqual((colour.encoding, colour.width, colour.height, colour.step), ("rgb8", 640, 480, 1920))
        self.assertEqual((depth.encoding, depth.width, depth.height, depth.step), ("32FC1", 640, 480, 2560))
        self.assertEqual(list(info.K), [615.0, 0.0, 319.5, 0.0, 615.0, 239.5, 0.0, 0.0, 1.0])
        # The camera circles the trunk (radius 0.3 m, 2 m tall) at 4 m and 1.5 m height, looking at
        # its axis: 3.7 m at the centre, up to the row where its top edge projects, sky above.
        image = np.frombuffer(depth.data, dtype=np.float32).reshape(480, 640)
        self.assertAlmostEqual(float(image[240, 320]), 3.7, delta=0.005)
        fy, cy = info.K[4], info.K[5]
        top_row = cy - fy * (2.0 - 1.5) / 3.7
        trunk_rows = np.flatnonzero(np.abs(image[:, 320] - 3.7) < 0.01)
        self.assertLess(abs(trunk_rows.min() - top_row), 1.0)
        self.assertTrue(np.all(image[:int(top_row) - 1, 320] == 0.0))   # the sky: no return

    def test_ground_truth_says_no_person_without_one(self):
        self.assertTrue(all(not m.person_detected for m in self.in_window("/camera/gt_keypoints")))


if __name__ == "__main__":
    rospy.init_node("camera_sim_check")
    rostest.rosrun("active_hpe", "camera_sim_check", CameraSimTest)

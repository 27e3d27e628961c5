#!/usr/bin/env python3
"""rostest: the trajectory server nodelet follows a Bspline and holds when the heartbeat stops."""

import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Point
from std_msgs.msg import Empty

from active_hpe.msg import Bspline, PositionCommand

SPEED, DT, N = 1.0, 0.5, 12   # a cubic along x: x(t) = SPEED * (t + DT)


class TrajectoryServerTest(unittest.TestCase):
    def setUp(self):
        self.commands = []
        self.cmd_sub = rospy.Subscriber("/test/position_cmd", PositionCommand, self.commands.append)
        self.bspline_pub = rospy.Publisher("/test/bspline", Bspline, queue_size=1, latch=True)
        self.heartbeat_pub = rospy.Publisher("/test/heartbeat", Empty, queue_size=10)
        deadline = rospy.get_time() + 20.0
        while self.bspline_pub.get_num_connections() == 0 or self.heartbeat_pub.get_num_connections() == 0:
            self.assertLess(rospy.get_time(), deadline, "the trajectory server never subscribed")
            rospy.sleep(0.05)

    def test_follow_then_hold(self):
        start = rospy.Time.now() + rospy.Duration(0.2)
        msg = Bspline(trajectory_id=1, start_time=start, order=3)
        msg.header.frame_id = "world"
        msg.knots = [(i - 3) * DT for i in range(N + 4)]
        msg.pos_pts = [Point(SPEED * DT * i, 0.0, 2.0) for i in range(N)]
        self.heartbeat_pub.publish(Empty())
        self.bspline_pub.publish(msg)
        # 1.5 s with a live heartbeat at 10 Hz.
        for _ in range(15):
            self.heartbeat_pub.publish(Empty())
            rospy.sleep(0.1)
        following = [c for c in self.commands if c.trajectory_status == PositionCommand.TRAJECTORY_STATUS_READY]
        self.assertGreater(len(following), 50, "expected ~100 Hz of commands")
        for c in following:
            t = max(0.0, (c.header.stamp - start).to_sec())   # before its start the spline holds its first point
            self.assertAlmostEqual(c.position.x, SPEED * (t + DT), places=6)
            self.assertAlmostEqual(c.velocity.x, SPEED, places=6)
            self.assertAlmostEqual(c.position.z, 2.0, places=6)
        # Silence: within heartbeat_timeout (0.5 s) plus a margin the server holds still.
        silence = rospy.Time.now()
        rospy.sleep(1.2)
        held = [c for c in self.commands if c.header.stamp > silence + rospy.Duration(0.7)]
        self.assertTrue(held)
        self.assertTrue(all(c.trajectory_status == PositionCommand.TRAJECTORY_STATUS_HOLD for c in held))
        x = np.array([c.position.x for c in held])
        self.assertLess(np.ptp(x), 1e-9)
        self.assertTrue(all(c.velocity.x == 0.0 for c in held))


if __name__ == "__main__":
    rospy.init_node("trajectory_server_check")
    rostest.rosrun("active_hpe", "trajectory_server_check", TrajectoryServerTest)

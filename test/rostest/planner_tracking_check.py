#!/usr/bin/env python3
"""rostest: the drone tracks the walking person.

Over the run (after a warm-up): the drone never enters the inflated map around a trunk (true geometry
from the world file), stays within the viewing-distance band of the person for most of the time, and
holds the expected view angle from the person's heading: its fixed-view mode's, or in active mode the
view the perception field prefers. With ~kill_planner the planner nodelet is unloaded mid-run and the
trajectory server must hold within its deadline."""

import math
import unittest

import numpy as np
import rospy
import rostest
import yaml
from nav_msgs.msg import Odometry
from nodelet.srv import NodeletUnload

from active_hpe.msg import HumanState, PositionCommand

VIEW_ANGLE = {"front": 0.0, "side": math.pi / 2, "back": math.pi}  # from the heading
WARM_UP = 8.0            # s of sim time to take off and reach the view
DISTANCE_TOLERANCE = 1.0  # m around the band
ANGLE_TOLERANCE = math.radians(35.0)
CLEARANCE = 0.3          # m from a trunk surface: the mapping's inflation radius (never inside the inflated map)


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


class PlannerTrackingTest(unittest.TestCase):
    def setUp(self):
        self.mode = rospy.get_param("~mode")
        self.expected_view = rospy.get_param("~expected_view")
        self.duration = rospy.get_param("~duration")
        self.kill = rospy.get_param("~kill_planner")
        with open(rospy.get_param("~world")) as f:
            self.trunks = np.array(yaml.safe_load(f)["trunks"], dtype=float).reshape(-1, 4)
        field = rospy.get_param("~planner/field")
        self.band = (field["min_distance"], field["max_distance"])
        self.look_at = rospy.get_param("~planner/viewpoints/look_at_height")
        self.subject = None
        self.samples = []       # (t, distance to the pelvis, view-angle error, clearance)
        self.commands = []
        rospy.Subscriber("/human/state", HumanState, self.on_subject)
        rospy.Subscriber("/sim/odom", Odometry, self.on_odom)
        rospy.Subscriber("/sim/position_cmd", PositionCommand, self.commands.append)

    def on_subject(self, msg):
        self.subject = msg

    def on_odom(self, msg):
        if self.subject is None:
            return
        p = msg.pose.pose.position
        s = self.subject.root.position
        offset = np.array([p.x - s.x, p.y - s.y, p.z - (s.z + self.look_at)])
        view_error = wrap(math.atan2(offset[1], offset[0]) - (self.subject.heading + VIEW_ANGLE[self.expected_view]))
        to_axes = np.hypot(self.trunks[:, 0] - p.x, self.trunks[:, 1] - p.y) - self.trunks[:, 2]
        below_top = p.z < self.trunks[:, 3]
        clearance = float(np.min(np.where(below_top, to_axes, np.inf))) if len(self.trunks) else np.inf
        self.samples.append((msg.header.stamp.to_sec(), float(np.linalg.norm(offset)), view_error, clearance))

    def wait_sim(self, seconds):
        end = rospy.get_time() + seconds
        while rospy.get_time() < end and not rospy.is_shutdown():
            rospy.sleep(0.1)

    def test_tracking(self):
        deadline = rospy.get_time() + 60.0
        while (self.subject is None or not self.samples) and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        self.assertTrue(self.samples, "no odometry with a subject")
        start = self.samples[0][0]
        if self.kill:
            self.wait_sim(WARM_UP)
            unload = rospy.ServiceProxy("/active_hpe_manager/unload_nodelet", NodeletUnload)
            unload.wait_for_service(10.0)
            killed_at = rospy.Time.now()
            self.assertTrue(unload(name="/planner").success)
            self.wait_sim(2.0)
            after = [c for c in self.commands if c.header.stamp > killed_at + rospy.Duration(0.7)]
            self.assertTrue(after, "the trajectory server stopped commanding")
            self.assertTrue(all(c.trajectory_status == PositionCommand.TRAJECTORY_STATUS_HOLD for c in after),
                            "still following a trajectory 0.7 s after the planner died")
            held = np.array([[c.position.x, c.position.y, c.position.z] for c in after])
            self.assertLess(np.ptp(held, axis=0).max(), 1e-6)
            return
        self.wait_sim(WARM_UP + self.duration)
        tracked = np.array([s for s in self.samples if s[0] > start + WARM_UP])
        self.assertGreater(len(tracked), 100)
        clearance = tracked[:, 3].min()
        self.assertGreater(clearance, CLEARANCE, f"the drone came within {clearance:.2f} m of a trunk")
        in_band = np.mean((tracked[:, 1] > self.band[0] - DISTANCE_TOLERANCE) &
                          (tracked[:, 1] < self.band[1] + DISTANCE_TOLERANCE))
        holding = np.mean(np.abs(tracked[:, 2]) < ANGLE_TOLERANCE)
        rospy.loginfo("planner %s: %.0f %% in the distance band, %.0f %% at the view angle (error quartiles "
                      "%s deg), clearance %.2f m, median distance %.2f m", self.mode, 100 * in_band, 100 * holding,
                      np.round(np.degrees(np.percentile(tracked[:, 2], [25, 50, 75]))), clearance,
                      np.median(tracked[:, 1]))
        self.assertGreater(in_band, 0.8)
        self.assertGreater(holding, 0.7)


if __name__ == "__main__":
    rospy.init_node("planner_tracking_check")
    rostest.rosrun("active_hpe", "planner_tracking_check", PlannerTrackingTest)

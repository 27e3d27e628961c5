#!/usr/bin/env python3
"""Test helper: a stand-in for hpe_node that publishes, at 10 Hz of sim time, the PerceptionField a
PoseErrNet would give for a person best seen from their left side (world azimuth heading + 90 deg):
errors grow with the angle from that view, and the middle elevation row is slightly preferred. The map is camera-relative like the real one: it is
re-indexed from the drone's current bearing around the person."""

import math

import numpy as np
import rospy
from geometry_msgs.msg import Point, Pose
from nav_msgs.msg import Odometry

from active_hpe.hemisphere import HemisphereGrid
from active_hpe.msg import HumanState, PerceptionField

GRID = HemisphereGrid()
BEST_VIEW = math.pi / 2   # from the person's heading


class SyntheticField:
    def __init__(self):
        self.subject = None
        self.odom = None
        self.pub = rospy.Publisher("/hpe/perception_field", PerceptionField, queue_size=2)
        rospy.Subscriber("/human/state", HumanState, lambda m: setattr(self, "subject", m))
        rospy.Subscriber("/sim/odom", Odometry, lambda m: setattr(self, "odom", m))
        rospy.Timer(rospy.Duration(0.1), self.publish)

    def publish(self, _):
        if self.subject is None or self.odom is None:
            return
        s = self.subject.root.position
        c = self.odom.pose.pose.position
        bearing = math.atan2(c.y - s.y, c.x - s.x)
        world_azimuth = bearing + GRID.azimuths                       # of each camera-relative column
        off = np.abs((world_azimuth - (self.subject.heading + BEST_VIEW) + math.pi) % (2 * math.pi) - math.pi)
        # (A, E): the 20 deg row a little better than the others, as drone views of a standing person are.
        errors = (0.05 + 0.6 * off / math.pi)[:, None] + np.array([0.03, 0.0, 0.05])[None, :]
        flat = errors.T.reshape(-1)                                     # e * A + a
        order = np.argsort(flat, kind="stable")
        msg = PerceptionField(valid=True, num_azimuth=GRID.num_azimuth, num_elevation=GRID.num_elevation,
                              azimuth_step=GRID.azimuth_step, elevations=GRID.elevations.tolist(),
                              errors=flat.tolist(), best_cell=int(order[0]), second_best_cell=int(order[1]),
                              camera_pose=Pose(position=c), subject_position=Point(s.x, s.y, s.z))
        msg.camera_pose.orientation.w = 1.0
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "world"
        self.pub.publish(msg)


if __name__ == "__main__":
    rospy.init_node("synthetic_field")
    SyntheticField()
    rospy.spin()

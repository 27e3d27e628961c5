"""RosRunRecorder: fills a RunLog from the running system's topics (needs rospy and a master).

Subscribes /sim/odom (kept at ~odom_rate), /human/state, /camera/gt_keypoints, /metrics/pose,
/hpe/perception_field and /planner/diagnostics (its total_ms, front_end_ms, optimization_ms and
plan_status values). Shared by scripts/run_recorder_node and the system rostests."""

import threading

import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry

from ..msg import HumanState, Keypoints2D, PerceptionField, PoseMetrics
from .run_log import RunLog

PLANNER_STATUS_NAME = "planner"


def diagnostic_values(status):
    return {kv.key: kv.value for kv in status.values}


def _float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


class RosRunRecorder:
    def __init__(self, odom_rate=20.0, subject_rate=10.0):
        self.log = RunLog()
        self.lock = threading.Lock()
        self._period = {"drone": 1.0 / odom_rate, "subject": 1.0 / subject_rate}
        self._last = {"drone": -np.inf, "subject": -np.inf}
        self._odometry_span = None   # (first, last) stamp of /sim/odom
        self._subscribers = [
            rospy.Subscriber("/sim/odom", Odometry, self.on_odom, queue_size=20),
            rospy.Subscriber("/human/state", HumanState, self.on_subject, queue_size=10),
            rospy.Subscriber("/camera/gt_keypoints", Keypoints2D, self.on_ground_truth, queue_size=10),
            rospy.Subscriber("/metrics/pose", PoseMetrics, self.on_pose, queue_size=20),
            rospy.Subscriber("/hpe/perception_field", PerceptionField, self.on_field, queue_size=10),
            rospy.Subscriber("/planner/diagnostics", DiagnosticArray, self.on_planner, queue_size=30),
        ]

    def _due(self, series, t):
        """Decimates a dense stream to its recording rate."""
        if t - self._last[series] < self._period[series] - 1e-9:
            return False
        self._last[series] = t
        return True

    def _append(self, series, t, *values):
        with self.lock:
            self.log.append(series, t, *values)

    def on_odom(self, msg):
        t = msg.header.stamp.to_sec()
        self._odometry_span = (t, t) if self._odometry_span is None else (self._odometry_span[0], t)
        if self._due("drone", t):
            p = msg.pose.pose.position
            self._append("drone", t, p.x, p.y, p.z)

    def on_subject(self, msg):
        t = msg.header.stamp.to_sec()
        if self._due("subject", t):
            p = msg.root.position
            self._append("subject", t, p.x, p.y, p.z, msg.heading)

    def on_ground_truth(self, msg):
        in_view = msg.person_detected and bool(np.isfinite(np.asarray(msg.x[:17], dtype=float)).any())
        self._append("camera_frames", msg.header.stamp.to_sec(), in_view)

    def on_pose(self, msg):
        self._append("pose", msg.header.stamp.to_sec(), msg.person_in_view, msg.person_detected, msg.pck, msg.mse,
                     msg.detection_rate, msg.view_error)

    def on_field(self, msg):
        self._append("fields", msg.header.stamp.to_sec(), msg.valid)

    def on_planner(self, msg):
        for status in msg.status:
            if status.name != PLANNER_STATUS_NAME:
                continue
            values = diagnostic_values(status)
            self._append("plans", msg.header.stamp.to_sec(), values.get("plan_status") == "success",
                         _float(values.get("total_ms")), _float(values.get("front_end_ms")),
                         _float(values.get("optimization_ms")))

    def recorded_duration(self):
        """s of sim time between the first and the latest odometry; None before the first."""
        span = self._odometry_span
        return None if span is None else span[1] - span[0]

    def snapshot(self):
        """A copy of the log so far (the callbacks keep appending to the live one)."""
        with self.lock:
            return self.log.copy()

"""RosRunRecorder: fills a RunLog from the running system's topics (needs rospy and a master).

Subscribes /sim/odom (kept at ~odom_rate), /human/state, /camera/gt_keypoints, /hpe/keypoints,
/metrics/pose, /hpe/perception_field and /planner/diagnostics (its total_ms, front_end_ms,
optimization_ms, plan_status, goal and viewpoint_rank values). Each scored frame also logs where the
drone watched from, relative to the person's facing (evaluation.viewing), from the latest odometry
and person state. Shared by scripts/run_recorder_node and the system rostests.

The log's times are run times (run_timeline): the stamps, shifted past every backwards jump of sim
time (a restarted simulator), so that the recording carries on across it on one forward axis."""

import threading

import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry

from ..msg import HumanState, Keypoints2D, PerceptionField, PoseMetrics
from ..evaluation.run_log import RunLog
from ..evaluation.run_timeline import RunTimeline
from ..evaluation.viewing import field_cell_view, view_of
from .messages import keypoints_to_numpy

PLANNER_STATUS_NAME = "planner"


def diagnostic_values(status):
    return {kv.key: kv.value for kv in status.values}


def _float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def _point(text):
    """(3,) floats of a diagnostics value "x y z"; NaNs for "none" or anything else."""
    try:
        values = [float(v) for v in str(text).split()]
    except ValueError:
        values = []
    return values if len(values) == 3 else [float("nan")] * 3


class RosRunRecorder:
    def __init__(self, odom_rate=20.0, subject_rate=10.0, clock=rospy.get_time):
        """clock: the current ROS time in s (sim time), read at every message to see it jump back."""
        self.log = RunLog()
        self.lock = threading.Lock()   # each subscription calls back on its own thread
        self._clock = clock
        self._timeline = RunTimeline()
        self._period = {"drone": 1.0 / odom_rate, "subject": 1.0 / subject_rate}
        self._last = {"drone": -np.inf, "subject": -np.inf}
        self._odometry_span = None   # (first, last) run time of /sim/odom
        self._drone = None           # the latest odometry position and person (root, heading)
        self._person = None
        self._subscribers = [
            rospy.Subscriber("/sim/odom", Odometry, self.on_odom, queue_size=20),
            rospy.Subscriber("/human/state", HumanState, self.on_subject, queue_size=10),
            rospy.Subscriber("/camera/gt_keypoints", Keypoints2D, self.on_ground_truth, queue_size=10),
            rospy.Subscriber("/hpe/keypoints", Keypoints2D, self.on_estimate, queue_size=10),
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

    def _append(self, series, header, *values):
        """Appends at the run time of header.stamp (decimated for the dense series); returns that run
        time, or None for a message of an old clock (dropped)."""
        with self.lock:
            now = self._clock()
            if self._timeline.tick(now):
                rospy.logwarn("run recorder: sim time jumped back to %.2f s: recording on at run time %.2f s "
                              "(messages stamped on the old clock are dropped)", now, now + self._timeline.offset)
            t = self._timeline.run_time(header.stamp.to_sec())
            if t is not None and (series not in self._period or self._due(series, t)):
                self.log.append(series, t, *values)
            return t

    def on_odom(self, msg):
        p = msg.pose.pose.position
        self._drone = np.array([p.x, p.y, p.z])
        t = self._append("drone", msg.header, p.x, p.y, p.z)
        if t is not None:
            self._odometry_span = (t, t) if self._odometry_span is None else (self._odometry_span[0], t)

    def on_subject(self, msg):
        p = msg.root.position
        self._person = (np.array([p.x, p.y, p.z]), msg.heading)
        self._append("subject", msg.header, p.x, p.y, p.z, msg.heading)

    def on_ground_truth(self, msg):
        in_view = msg.person_detected and bool(np.isfinite(np.asarray(msg.x[:17], dtype=float)).any())
        self._append("camera_frames", msg.header, in_view)
        self._append_keypoints("gt_keypoints", msg, with_confidence=False)

    def on_estimate(self, msg):
        self._append_keypoints("hpe_keypoints", msg, with_confidence=True)

    def _append_keypoints(self, series, msg, with_confidence):
        try:
            xy, confidence, _ = keypoints_to_numpy(msg)
        except ValueError:   # a malformed message: the metrics node reports it
            return
        values = list(xy.ravel()) + (list(confidence) if with_confidence else [])
        self._append(series, msg.header, *values)

    def on_pose(self, msg):
        self._append("pose", msg.header, msg.person_in_view, msg.person_detected, msg.pck, msg.mse,
                     msg.detection_rate, msg.view_error)
        drone, person = self._drone, self._person
        if msg.person_in_view and drone is not None and person is not None:
            self._append("views", msg.header, *view_of(drone, person[0], person[1]))

    def on_field(self, msg):
        person = self._person
        cells = [float("nan")] * 4
        if msg.valid and person is not None:
            camera = msg.camera_pose.position
            subject = msg.subject_position
            cells = [value for cell in (msg.best_cell, msg.second_best_cell)
                     for value in field_cell_view(cell, msg.num_azimuth, msg.azimuth_step, msg.elevations,
                                                  (camera.x, camera.y), (subject.x, subject.y), person[1])]
        self._append("fields", msg.header, msg.valid, *cells)

    def on_planner(self, msg):
        for status in msg.status:
            if status.name != PLANNER_STATUS_NAME:
                continue
            values = diagnostic_values(status)
            self._append("plans", msg.header, values.get("plan_status") == "success",
                         _float(values.get("total_ms")), _float(values.get("front_end_ms")),
                         _float(values.get("optimization_ms")), *_point(values.get("goal")),
                         _float(values.get("viewpoint_rank")), _float(values.get("total_cpu_ms")))

    def recorded_duration(self):
        """s of sim time between the first and the latest odometry (across jumps back); None before the first."""
        span = self._odometry_span
        return None if span is None else span[1] - span[0]

    def snapshot(self):
        """A copy of the log so far (the callbacks keep appending to the live one)."""
        with self.lock:
            return self.log.copy()

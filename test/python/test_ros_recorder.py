"""The run recorder across a sim clock that jumps backwards (a restarted simulator), without a master:
its callbacks are fed messages directly and its clock is a variable of the test."""

import numpy as np
import pytest
import rospy
from nav_msgs.msg import Odometry

from active_hpe.ros.recorder import RosRunRecorder
from active_hpe.evaluation.run_timeline import RunTimeline
from active_hpe.evaluation.summary import summarize
from active_hpe.msg import HumanState, PoseMetrics
from active_hpe.world import World


def stamped(msg, t):
    msg.header.stamp = rospy.Time.from_sec(t)
    return msg


def odometry(t, x):
    msg = stamped(Odometry(), t)
    msg.pose.pose.position.x, msg.pose.pose.position.z = x, 1.5
    return msg


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def fly(recorder, clock, stamps, start_x):
    """The drone at 1 m/s along x from start_x, odometry at 100 Hz, the person at 20 Hz, 3 m behind."""
    for k, t in enumerate(stamps):
        clock.now = t
        recorder.on_odom(odometry(t, start_x + (t - stamps[0])))
        if k % 5 == 0:
            person = stamped(HumanState(), t)
            person.root.position.x = start_x + (t - stamps[0]) - 3.0
            recorder.on_subject(person)


def test_the_recording_carries_on_across_a_jump_back_on_one_forward_time_axis():
    clock = Clock()
    recorder = RosRunRecorder(clock=clock)
    fly(recorder, clock, np.round(np.arange(0.0, 8.0, 0.01), 2), start_x=0.0)      # 8 s, then the simulator restarts
    fly(recorder, clock, np.round(np.arange(0.0, 4.0, 0.01), 2), start_x=8.0)      # its clock from 0 again, 4 s more
    # A metric of a frame of the old clock, answered after the restart: of no clock the run is on now.
    clock.now = 4.0
    late = stamped(PoseMetrics(), 7.9)
    recorder.on_pose(late)
    recorder.on_pose(stamped(PoseMetrics(), 3.95))

    assert recorder.recorded_duration() == pytest.approx(11.99, abs=0.011)
    log = recorder.snapshot()
    drone = log.array("drone")
    # 20 Hz throughout (a sample 0.06 s after the last where a stamp's nanoseconds fall short), no gap
    # after the jump.
    assert np.all(np.diff(drone[:, 0]) > 0.049) and np.all(np.diff(drone[:, 0]) < 0.061)
    assert len(drone) > 0.95 * 12 * 20
    np.testing.assert_allclose(drone[:, 1], drone[:, 0], atol=0.011)   # x = run time: one continuous flight
    np.testing.assert_allclose(log.times("pose"), [3.95 + 7.99])       # the old clock's metric dropped
    flight = summarize(log, World(), 0.25)["flight"]
    # First to last of the 20 Hz samples: within one period of the 11.99 s flown.
    assert flight["duration_s"] == pytest.approx(11.99, abs=0.06)
    assert flight["path_length_m"] == pytest.approx(flight["duration_s"], abs=0.011)  # no jump back along the path
    assert flight["median_horizontal_distance_to_person_m"] == pytest.approx(3.0, abs=0.06)


def test_the_timeline_shifts_stamps_past_each_jump_and_drops_those_of_an_old_clock():
    timeline = RunTimeline(tolerance=0.5)
    assert not timeline.tick(10.0)
    assert timeline.run_time(10.2) == 10.2                      # a stamp slightly ahead of the clock
    assert timeline.tick(1.0)                                   # back by 9 s
    assert timeline.run_time(1.0) == pytest.approx(10.0)
    assert timeline.run_time(9.5) is None and timeline.dropped == 1
    assert not timeline.tick(3.0)
    assert timeline.tick(0.0)                                   # back again, by 3 s
    assert timeline.run_time(0.5) == pytest.approx(12.5)
    assert timeline.clock.jumps_back == 2


def test_each_scored_frame_and_field_is_logged_relative_to_the_persons_facing():
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from active_hpe.msg import PerceptionField
    clock = Clock()
    recorder = RosRunRecorder(clock=clock)
    clock.now = 1.0
    # The person at the origin facing +y; the drone 4 m along -x, 20 deg up: on the person's left.
    person = stamped(HumanState(), 1.0)
    person.heading = np.pi / 2
    recorder.on_subject(person)
    drone = odometry(1.0, -4.0)
    drone.pose.pose.position.z = 1.0 + 4.0 * np.tan(np.radians(20.0))
    recorder.on_odom(drone)
    frame = stamped(PoseMetrics(), 1.0)
    frame.person_in_view, frame.pck = True, 0.9
    recorder.on_pose(frame)
    # A field seen from that camera: best cell column 6 (90 deg counter-clockwise from the camera: behind
    # the person), row 1; second best column 0 (where the camera is, their left), row 0.
    field = stamped(PerceptionField(), 1.0)
    field.valid, field.num_azimuth, field.num_elevation = True, 24, 3
    field.azimuth_step, field.elevations = 2 * np.pi / 24, [0.0, np.radians(20.0), np.radians(40.0)]
    field.best_cell, field.second_best_cell = 1 * 24 + 6, 0
    field.camera_pose.position.x = -4.0
    recorder.on_field(field)
    diagnostics = stamped(DiagnosticArray(), 1.0)
    diagnostics.status = [DiagnosticStatus(name="planner", values=[
        KeyValue("plan_status", "success"), KeyValue("total_ms", "1.5"), KeyValue("goal", "0.5 4.0 2.4"),
        KeyValue("viewpoint_rank", "1"), KeyValue("total_cpu_ms", "1.2")])]
    recorder.on_planner(diagnostics)
    log = recorder.snapshot()
    azimuth, elevation, distance = log.array("views")[0, 1:]
    assert azimuth == pytest.approx(90.0) and elevation == pytest.approx(20.0)
    assert distance == pytest.approx(4.0 / np.cos(np.radians(20.0)))
    np.testing.assert_allclose(log.array("fields")[0, 1:], [1.0, -180.0, 20.0, 90.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(log.array("plans")[0, 1:], [1.0, 1.5, np.nan, np.nan, 0.5, 4.0, 2.4, 1.0, 1.2])

import math

import numpy as np
import pytest

from active_hpe.reliability.faults import FaultSchedule, corrupt_depth, nan_errors, parse_schedule
from active_hpe.reliability.sim_time import SimTimeTracker


def test_schedule_parses_windows_and_actions():
    faults = parse_schedule([{"fault": "drop_depth", "start": 5, "duration": 2.0},
                             {"fault": "kill_node", "start": 6.0, "target": "/hpe_node"}])
    assert [f.fault for f in faults] == ["drop_depth", "kill_node"]
    assert faults[0].is_window and not faults[1].is_window


@pytest.mark.parametrize("entry, message", [
    ({"fault": "unplug_camera", "start": 1.0}, "unknown fault 'unplug_camera'"),
    ({"fault": "drop_depth", "start": 1.0}, "duration must be > 0"),
    ({"fault": "drop_depth", "start": -1.0, "duration": 1.0}, "start must be a time >= 0"),
    ({"fault": "kill_node", "start": 1.0}, "needs a target node name"),
    ({"fault": "stop_odom", "start": 1.0, "duration": 1.0, "speed": 2}, "entry 0"),
    ("drop_depth", "must be a mapping"),
])
def test_schedule_refuses_nonsense_naming_the_entry(entry, message):
    with pytest.raises(ValueError, match=message):
        parse_schedule([entry])


def test_windows_are_half_open_and_per_fault():
    schedule = FaultSchedule(parse_schedule([{"fault": "stop_odom", "start": 7.0, "duration": 2.5}]))
    assert not schedule.active("stop_odom", 6.99)
    assert schedule.active("stop_odom", 7.0)
    assert schedule.active("stop_odom", 9.49)
    assert not schedule.active("stop_odom", 9.5)
    assert not schedule.active("drop_depth", 8.0)


def test_actions_fall_due_once_even_when_the_clock_restarts():
    schedule = FaultSchedule(parse_schedule([{"fault": "restart_simulator", "start": 8.0},
                                             {"fault": "kill_node", "start": 3.0, "target": "/hpe_node"}]))
    assert schedule.due_actions(2.0) == []
    assert [f.fault for f in schedule.due_actions(3.5)] == ["kill_node"]
    assert [f.fault for f in schedule.due_actions(8.0)] == ["restart_simulator"]
    assert schedule.due_actions(0.1) == [] and schedule.due_actions(9.0) == []


def depth_payload(values, encoding, padding=0):
    """A depth image's data with `padding` extra bytes at the end of every row."""
    array = np.asarray(values, dtype="<f4" if encoding == "32FC1" else "<u2")
    height, width = array.shape
    rows = np.full((height, width * array.itemsize + padding), 0xAB, dtype=np.uint8)
    rows[:, :width * array.itemsize] = array.view(np.uint8).reshape(height, -1)
    return rows.tobytes(), width * array.itemsize + padding


def test_nan_depth_fills_every_pixel_and_keeps_the_row_padding():
    data, step = depth_payload([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], "32FC1", padding=4)
    corrupted = corrupt_depth("nan_depth", "32FC1", 3, 2, step, data)
    rows = np.frombuffer(corrupted, dtype=np.uint8).reshape(2, step)
    assert np.all(np.isnan(rows[:, :12].copy().view("<f4")))
    assert np.all(rows[:, 12:] == 0xAB)


@pytest.mark.parametrize("encoding", ["32FC1", "16UC1"])
def test_zero_depth_is_no_return_everywhere(encoding):
    data, step = depth_payload([[1500, 2500], [700, 900]], encoding)
    corrupted = corrupt_depth("zero_depth", encoding, 2, 2, step, data)
    assert len(corrupted) == len(data) and not any(corrupted)


def test_depth_corruption_refuses_what_it_cannot_express():
    data, step = depth_payload([[1000, 2000]], "16UC1")
    with pytest.raises(ValueError, match="floating-point"):
        corrupt_depth("nan_depth", "16UC1", 2, 1, step, data)
    with pytest.raises(ValueError, match="not one of"):
        corrupt_depth("zero_depth", "rgb8", 2, 1, step, data)
    with pytest.raises(ValueError, match="does not fit"):
        corrupt_depth("zero_depth", "16UC1", 3, 1, step, data)
    with pytest.raises(ValueError, match="does not corrupt"):
        corrupt_depth("drop_depth", "16UC1", 2, 1, step, data)


def test_nan_errors_fill_every_cell():
    errors = nan_errors(72)
    assert len(errors) == 72 and all(math.isnan(e) for e in errors)


def test_sim_time_tracker_sums_forward_time_across_restarts():
    tracker = SimTimeTracker()
    for t in (0.0, 3.0, 8.0):
        assert not tracker.update(t)
    assert tracker.update(0.5)        # the simulator restarted
    for t in (1.0, 4.5):
        assert not tracker.update(t)
    assert tracker.elapsed == pytest.approx(8.0 + 4.0)
    assert tracker.jumps_back == 1
    assert not tracker.update(4.5)    # a held clock (lockstep) is no jump
    assert tracker.elapsed == pytest.approx(12.0)

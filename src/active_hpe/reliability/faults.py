"""Fault injection for the closed loop: the faults there are, when each strikes, and what it does to
a message's payload. test/rostest/fault_injector.py wires this to topics (a relay between a node's
output, remapped away, and its usual topic) and to the nodes it kills or restarts.

A schedule is a list of entries (the injector's ~faults parameter):
    {fault: drop_depth, start: 6.0, duration: 2.0}   # a window of sim time [start, start + duration)
    {fault: kill_node, start: 6.0, target: /hpe_node} # an action, done once when sim time reaches start
Window faults act on the relayed messages while active; the times are absolute sim time (s), so
after a restarted simulator (time back to 0) a window can strike again, an action cannot.
"""

import math
from dataclasses import dataclass

import numpy as np

WINDOW_FAULTS = {
    "drop_depth": "depth images are not passed on",
    "nan_depth": "every depth pixel is NaN (32FC1 only: 16UC1 has no NaN)",
    "zero_depth": "every depth pixel is 0 (no return)",
    "nan_field": "perception fields claim to be valid with NaN errors",
    "drop_field": "perception fields are not passed on",
    "stop_odom": "odometry is not passed on",
}
ACTION_FAULTS = {
    "kill_node": "SIGKILL to the target node's process (a crash: roslaunch respawns it)",
    "restart_simulator": "the simulator nodelet is unloaded and loaded again: sim time jumps back to 0",
}
FAULTS = {**WINDOW_FAULTS, **ACTION_FAULTS}


@dataclass(frozen=True)
class Fault:
    fault: str
    start: float            # s of sim time
    duration: float = 0.0   # s; window faults only
    target: str = ""        # node name; kill_node only

    def validate(self):
        if self.fault not in FAULTS:
            raise ValueError(f"unknown fault {self.fault!r}; known: {sorted(FAULTS)}")
        if not (math.isfinite(self.start) and self.start >= 0):
            raise ValueError(f"fault {self.fault}: start must be a time >= 0 s, got {self.start!r}")
        if self.fault in WINDOW_FAULTS and not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"fault {self.fault}: duration must be > 0 s, got {self.duration!r}")
        if self.fault == "kill_node" and not self.target.startswith("/"):
            raise ValueError(f"fault kill_node needs a target node name (absolute), got {self.target!r}")
        return self

    @property
    def is_window(self):
        return self.fault in WINDOW_FAULTS

    def active(self, t):
        return self.is_window and self.start <= t < self.start + self.duration


def parse_schedule(entries):
    """[Fault] from a list of dicts (a rosparam list); ValueError naming the bad entry."""
    if not isinstance(entries, list):
        raise ValueError(f"a fault schedule is a list of entries, got {entries!r}")
    faults = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise ValueError(f"fault entry {i} must be a mapping, got {entry!r}")
        try:
            faults.append(Fault(**entry).validate())
        except TypeError as error:
            raise ValueError(f"fault entry {i} {entry!r}: {error}") from None
        except ValueError as error:
            raise ValueError(f"fault entry {i}: {error}") from None
    return faults


class FaultSchedule:
    """Which window faults are active at a sim time, and which actions fall due (each once)."""

    def __init__(self, faults):
        self.faults = list(faults)
        self._done = set()

    def active(self, fault, t):
        return any(f.fault == fault and f.active(t) for f in self.faults)

    def due_actions(self, t):
        """The actions whose start has come and that were not returned before."""
        due = [i for i, f in enumerate(self.faults) if not f.is_window and i not in self._done and t >= f.start]
        self._done.update(due)
        return [self.faults[i] for i in due]

    def kinds(self):
        return {f.fault for f in self.faults}


DEPTH_DTYPES = {"32FC1": np.dtype("<f4"), "16UC1": np.dtype("<u2")}


def corrupt_depth(fault, encoding, width, height, step, data):
    """The data of a sensor_msgs/Image depth payload under a depth fault (nan_depth or zero_depth),
    same size and layout. ValueError for an encoding the fault cannot express."""
    if encoding not in DEPTH_DTYPES:
        raise ValueError(f"depth encoding {encoding!r} is not one of {sorted(DEPTH_DTYPES)}")
    dtype = DEPTH_DTYPES[encoding]
    if step < width * dtype.itemsize or len(data) != step * height:
        raise ValueError(f"depth data does not fit {width} x {height} {encoding}, step {step}: {len(data)} bytes")
    if fault == "zero_depth":
        return bytes(len(data))
    if fault == "nan_depth":
        if dtype.kind != "f":
            raise ValueError(f"nan_depth needs a floating-point depth image, got {encoding}")
        # Padding bytes at the end of each row stay as they were.
        rows = np.frombuffer(data, dtype=np.uint8).reshape(height, step).copy()
        rows[:, :width * dtype.itemsize] = np.full((height, width), np.nan, dtype=dtype).view(np.uint8)
        return rows.tobytes()
    raise ValueError(f"{fault!r} does not corrupt depth payloads")


def nan_errors(num_cells):
    """The errors of a PerceptionField under nan_field: one NaN per hemisphere cell (also for a field
    that had none: an invalid one, which nan_field turns into a valid-looking one)."""
    return [float("nan")] * num_cells

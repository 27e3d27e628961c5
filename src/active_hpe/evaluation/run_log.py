"""RunLog: the samples of one run, appended as they arrive, saved and loaded as one .npz file.

Every series is a list of rows of floats whose first column is the sim time (s). NaN marks a value
the source did not give (e.g. the MSE of a frame without a detected keypoint)."""

import numpy as np

from ..keypoints import KEYPOINT_NAMES


def _keypoint_columns(with_confidence):
    columns = tuple(f"{name}_{axis}" for name in KEYPOINT_NAMES for axis in ("x", "y"))
    return columns + (tuple(f"{name}_confidence" for name in KEYPOINT_NAMES) if with_confidence else ())


# Series name -> its columns (after t). Plans: a status of 1 is a successful plan. Views
# (evaluation.viewing): where the drone watched from at each scored frame, relative to the person's
# facing; fields: the best and second-best cells the same way; plans: the goal the planner flew to and
# the rank of the chosen view in the field, total_ms its wall time, total_cpu_ms the planner thread's
# CPU time. A file from before a column was added loads with NaN in it. Keypoints: every frame's
# ground truth and HPE output (px, NaN where missing), labelled flight data.
SERIES = {
    "drone": ("x", "y", "z"),
    "subject": ("x", "y", "z", "heading"),
    "camera_frames": ("person_in_view",),
    "pose": ("person_in_view", "person_detected", "pck", "mse", "detection_rate", "view_error"),
    "views": ("relative_azimuth_deg", "elevation_deg", "distance"),
    "fields": ("valid", "best_azimuth_deg", "best_elevation_deg", "second_azimuth_deg", "second_elevation_deg"),
    "plans": ("success", "total_ms", "front_end_ms", "optimization_ms", "goal_x", "goal_y", "goal_z",
              "viewpoint_rank", "total_cpu_ms"),
    "gt_keypoints": _keypoint_columns(with_confidence=False),
    "hpe_keypoints": _keypoint_columns(with_confidence=True),
}


class RunLog:
    def __init__(self):
        self._rows = {name: [] for name in SERIES}

    def append(self, series, t, *values):
        columns = SERIES[series]
        if len(values) != len(columns):
            raise ValueError(f"RunLog.{series} takes {len(columns)} values {columns}, got {len(values)}")
        self._rows[series].append((float(t),) + tuple(float(v) for v in values))

    def array(self, series):
        """(N, 1 + columns) float64 array of a series, sorted by time."""
        rows = np.asarray(self._rows[series], dtype=np.float64).reshape(-1, 1 + len(SERIES[series]))
        return rows[np.argsort(rows[:, 0], kind="stable")]

    def column(self, series, name):
        return self.array(series)[:, 1 + SERIES[series].index(name)]

    def times(self, series):
        return self.array(series)[:, 0]

    def copy(self):
        other = RunLog()
        other._rows = {name: list(rows) for name, rows in self._rows.items()}
        return other

    def __len__(self):
        return sum(len(rows) for rows in self._rows.values())

    def save(self, path):
        np.savez_compressed(path, **{name: self.array(name) for name in SERIES})

    @classmethod
    def load(cls, path):
        log = cls()
        with np.load(path) as data:
            for name in SERIES:
                if name in data:
                    rows = data[name]
                    missing = 1 + len(SERIES[name]) - rows.shape[1]
                    if missing > 0:
                        rows = np.hstack([rows, np.full((len(rows), missing), np.nan)])
                    log._rows[name] = [tuple(row) for row in rows]
        return log

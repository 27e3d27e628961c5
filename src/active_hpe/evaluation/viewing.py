"""Where a camera views a person from, relative to the way the person faces: what the run log keeps
per frame and per field, to tell why a flight went where it did and how the error there compares with
the data generator's at the same view.

Relative azimuth: the bearing from the person to the camera minus the person's heading, in
[-180, 180) deg, counter-clockwise seen from above (0: in front, 90: on the person's left, +-180:
behind). Elevation: above the horizontal, seen from the point the views aim at (look_at_height
above the person's root, the pelvis: docs/design.md, "Hemisphere grid")."""

import numpy as np

from ..angles import wrap_angle

LOOK_AT_HEIGHT = 1.0   # m above the root: the hemisphere's centre (config/planner.yaml viewpoints.look_at_height)


def view_of(camera_position, subject_root, subject_heading, look_at_height=LOOK_AT_HEIGHT):
    """(relative azimuth deg, elevation deg, distance m) of a camera position (3,) watching a person."""
    offset = np.asarray(camera_position, dtype=np.float64) - np.asarray(subject_root, dtype=np.float64)
    offset[2] -= look_at_height
    horizontal = float(np.hypot(offset[0], offset[1]))
    azimuth = wrap_angle(np.arctan2(offset[1], offset[0]) - subject_heading)
    return float(np.degrees(azimuth)), float(np.degrees(np.arctan2(offset[2], horizontal))), float(np.linalg.norm(offset))


def field_cell_view(cell, num_azimuth, azimuth_step, elevations, camera_position, subject_position, subject_heading):
    """(relative azimuth deg, elevation deg) of a PerceptionField cell (index e * A + a; camera-relative
    columns, column 0 towards the camera that took the image); NaNs for no cell (-1)."""
    if cell < 0:
        return float("nan"), float("nan")
    column, row = int(cell) % int(num_azimuth), int(cell) // int(num_azimuth)
    bearing = np.arctan2(camera_position[1] - subject_position[1], camera_position[0] - subject_position[0])
    azimuth = wrap_angle(bearing + column * azimuth_step - subject_heading)
    return float(np.degrees(azimuth)), float(np.degrees(elevations[row]))


def goal_azimuths(plans, subject):
    """(N, 2) rows (time s, relative azimuth deg) of the planner's goals: a run log's "plans" rows
    (time, success, total_ms, front_end_ms, optimization_ms, goal x, y, z, ...) with a goal, each seen
    from the person as the latest "subject" row (time, x, y, z, heading) at or before it has them."""
    plans, subject = np.asarray(plans, dtype=np.float64), np.asarray(subject, dtype=np.float64)
    rows = []
    if len(subject) == 0:
        return np.zeros((0, 2))
    for row in plans:
        goal = row[5:8]
        index = np.searchsorted(subject[:, 0], row[0], side="right") - 1
        if index < 0 or not np.all(np.isfinite(goal)):
            continue
        rows.append((row[0], view_of(goal, subject[index, 1:4], subject[index, 4])[0]))
    return np.asarray(rows, dtype=np.float64).reshape(-1, 2)

"""Camera poses of the hemisphere views around a subject."""

import numpy as np

from ..camera import look_at


def hemisphere_camera_poses(grid, target, distance, heading=0.0):
    """(A, E, 4, 4) T_world_camera of every grid view: `distance` from `target`, looking at it.

    heading: world yaw of azimuth column 0 (the person's facing direction for an absolute grid).
    """
    if not distance > 0:
        raise ValueError(f"hemisphere_camera_poses: distance must be > 0, got {distance}")
    target = np.asarray(target, dtype=np.float64)
    directions = grid.directions(heading)
    poses = np.empty(grid.shape + (4, 4))
    for a in range(grid.num_azimuth):
        for e in range(grid.num_elevation):
            poses[a, e] = look_at(target + distance * directions[a, e], target)
    return poses

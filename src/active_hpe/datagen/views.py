"""Camera poses of the hemisphere views around a subject."""

import numpy as np

UP = np.array([0.0, 0.0, 1.0])


def look_at(eye, target):
    """T_world_camera (optical frame: z forward, x right, y down) of a camera at `eye` looking at `target`,
    with no roll (image rows stay horizontal). The view must not be vertical."""
    eye = np.asarray(eye, dtype=np.float64)
    forward = np.asarray(target, dtype=np.float64) - eye
    distance = np.linalg.norm(forward)
    if not distance > 0:
        raise ValueError("look_at: eye and target coincide")
    forward /= distance
    right = np.cross(forward, UP)
    if np.linalg.norm(right) < 1e-6:
        raise ValueError("look_at: a vertical view has no defined image orientation")
    right /= np.linalg.norm(right)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = right, np.cross(forward, right), forward, eye
    return T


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

"""Where the camera looks from, computed from the image and the camera pose alone.

PoseErrNet's elevation input is the camera's elevation above the subject's pelvis (the data generator's
cameras look at the pelvis): the ray through the mid-hip pixel, in world, points down at that angle.
The subject's root is on the ground under the pelvis: where the ray through the mid-ankle pixel is at
ankle height (ankle joints are ~9 cm up: on the ground plane itself a shallow ray would overshoot by
~0.4 m), or, without ankles, where the mid-hip ray is at pelvis height.
"""

import numpy as np

from ..keypoints import INDEX, missing_mask

LEFT_HIP, RIGHT_HIP = INDEX["left_hip"], INDEX["right_hip"]
LEFT_ANKLE, RIGHT_ANKLE = INDEX["left_ankle"], INDEX["right_ankle"]
# A ray this close to horizontal meets a plane too far away to be a person the camera sees.
MIN_VERTICAL_SINE = 1e-3


def pixel_ray(camera, T_world_camera, uv):
    """Unit direction (3,) in world of the ray through pixel uv of the optical camera."""
    direction_camera = np.array([(uv[0] - camera.cx) / camera.fx, (uv[1] - camera.cy) / camera.fy, 1.0])
    direction = np.asarray(T_world_camera, dtype=np.float64)[:3, :3] @ direction_camera
    return direction / np.linalg.norm(direction)


def elevation_of_ray(direction):
    """Angle (rad) below the horizontal of a ray, i.e. the camera's elevation above what it looks at."""
    return float(np.arcsin(np.clip(-direction[2], -1.0, 1.0)))


def midpoint(xy, confidence, a, b):
    """The mid-point of keypoints a and b, or None if either is missing."""
    missing = missing_mask(xy, confidence)
    if missing[a] or missing[b]:
        return None
    return 0.5 * (np.asarray(xy[a], dtype=np.float64) + np.asarray(xy[b], dtype=np.float64))


def ray_plane_height(origin, direction, height):
    """The point where a ray meets the horizontal plane z = height, or None if it never does (in front)."""
    if abs(direction[2]) <= MIN_VERTICAL_SINE:
        return None
    t = (height - origin[2]) / direction[2]
    return origin + t * direction if t > 0 else None


def camera_elevation(camera, T_world_camera, xy, confidence):
    """PoseErrNet's elevation input (rad) from the mid-hip ray, or None without both hips."""
    mid_hip = midpoint(xy, confidence, LEFT_HIP, RIGHT_HIP)
    return None if mid_hip is None else elevation_of_ray(pixel_ray(camera, T_world_camera, mid_hip))


def subject_root_from_image(camera, T_world_camera, xy, confidence, ground_z=0.0, ankle_height=0.09,
                            pelvis_height=0.95):
    """The subject's root (3,) in world seen in the image, or None: the mid-ankle ray at ankle_height
    above the ground, else the mid-hip ray at pelvis_height, dropped to the ground."""
    origin = np.asarray(T_world_camera, dtype=np.float64)[:3, 3]
    for (a, b), height in (((LEFT_ANKLE, RIGHT_ANKLE), ground_z + ankle_height),
                           ((LEFT_HIP, RIGHT_HIP), ground_z + pelvis_height)):
        pixel = midpoint(xy, confidence, a, b)
        if pixel is None:
            continue
        point = ray_plane_height(origin, pixel_ray(camera, T_world_camera, pixel), height)
        if point is not None:
            return np.array([point[0], point[1], ground_z])
    return None


def camera_bearing(camera_position, subject_position):
    """World yaw (rad) of the direction from the subject to the camera: azimuth 0 of the field."""
    d = np.asarray(camera_position, dtype=np.float64) - np.asarray(subject_position, dtype=np.float64)
    return float(np.arctan2(d[1], d[0]))

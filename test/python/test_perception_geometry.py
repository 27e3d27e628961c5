"""Rays, elevation and the subject's position from an image and the camera pose."""

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera, look_at
from active_hpe.keypoints import INDEX
from active_hpe.perception.geometry import (camera_bearing, camera_elevation, elevation_of_ray, pixel_ray,
                                            ray_plane_height, subject_root_from_image)

CAMERA = PinholeCamera(fx=615.0, fy=615.0)
# The image mid-point of two keypoints is not quite the projection of their 3-D mid-point (perspective):
# for hips 0.2 m apart 4.5 m away, a few 1e-4 rad and a few mm on the ground.
ANGLE_TOLERANCE = 5e-4
POSITION_TOLERANCE = 3e-3




def project(T, point):
    p = np.linalg.inv(T) @ np.append(point, 1.0)
    return CAMERA.project(p[None, :3])[0]


def skeleton(T, hips, ankles):
    """Keypoints with only the hips and ankles seen, at the projections of those world points."""
    xy, confidence = np.full((18, 2), np.nan), np.zeros(18)
    for name, point in zip(("left_hip", "right_hip", "left_ankle", "right_ankle"), (*hips, *ankles)):
        xy[INDEX[name]], confidence[INDEX[name]] = project(T, point), 1.0
    return xy, confidence


def test_the_ray_through_the_principal_point_is_the_optical_axis():
    T = look_at(np.array([3.0, 1.0, 2.0]), [0.0, 0.0, 1.0])
    np.testing.assert_allclose(pixel_ray(CAMERA, T, (CAMERA.cx, CAMERA.cy)), T[:3, 2])


def test_a_ray_reaches_the_point_it_was_projected_from():
    T = look_at(np.array([3.0, 1.0, 2.0]), [0.0, 0.0, 1.0])
    point = np.array([0.3, -0.2, 0.4])
    ray = pixel_ray(CAMERA, T, project(T, point))
    to_point = (point - T[:3, 3]) / np.linalg.norm(point - T[:3, 3])
    np.testing.assert_allclose(ray, to_point, atol=1e-9)


@pytest.mark.parametrize("elevation_deg", [0.0, 20.0, 40.0, -10.0])
def test_elevation_is_the_angle_above_the_pelvis_even_off_centre(elevation_deg):
    pelvis = np.array([1.0, 2.0, 0.95])
    el = np.radians(elevation_deg)
    eye = pelvis + 4.5 * np.array([np.cos(el) * np.cos(0.7), np.cos(el) * np.sin(0.7), np.sin(el)])
    # The camera looks 0.5 m beside and above the person: the mid-hip is not at the image centre.
    T = look_at(eye, pelvis + [0.3, -0.4, 0.5])
    hips = (pelvis + [0, 0.1, 0], pelvis - [0, 0.1, 0])
    xy, confidence = skeleton(T, hips, (pelvis - [0, 0, 0.9], pelvis - [0, 0, 0.9]))
    assert camera_elevation(CAMERA, T, xy, confidence) == pytest.approx(el, abs=ANGLE_TOLERANCE)


def test_no_elevation_without_both_hips():
    xy, confidence = np.zeros((18, 2)), np.ones(18)
    confidence[INDEX["left_hip"]] = 0
    assert camera_elevation(CAMERA, np.eye(4), xy, confidence) is None


def test_subject_root_from_the_ankles_on_the_ground():
    root = np.array([2.0, -1.0, 0.0])
    T = look_at(root + [4.0, 1.0, 2.5], root + [0, 0, 1.0])
    ankles = (root + [0, 0.15, 0.09], root + [0, -0.15, 0.09])
    xy, confidence = skeleton(T, (root + [0, 0.1, 0.95], root - [0, 0.1, -0.95]), ankles)
    np.testing.assert_allclose(subject_root_from_image(CAMERA, T, xy, confidence, ankle_height=0.09), root,
                               atol=POSITION_TOLERANCE)


def test_subject_root_from_the_hips_at_pelvis_height_without_ankles():
    root = np.array([2.0, -1.0, 0.0])
    T = look_at(root + [4.0, 1.0, 2.5], root + [0, 0, 1.0])
    xy, confidence = skeleton(T, (root + [0, 0.1, 0.95], root + [0, -0.1, 0.95]), (root, root))
    confidence[[INDEX["left_ankle"], INDEX["right_ankle"]]] = 0.0
    np.testing.assert_allclose(subject_root_from_image(CAMERA, T, xy, confidence, pelvis_height=0.95), root,
                               atol=POSITION_TOLERANCE)


def test_no_subject_root_when_the_rays_never_meet_the_planes():
    root = np.array([0.0, 0.0, 0.0])
    T = look_at(np.array([4.0, 0.0, 0.95]), [0.0, 0.0, 0.95])     # level with the pelvis: hip ray horizontal
    xy, confidence = skeleton(T, (root + [0, 0.1, 0.95], root + [0, -0.1, 0.95]), (root, root))
    confidence[[INDEX["left_ankle"], INDEX["right_ankle"]]] = 0.0
    assert subject_root_from_image(CAMERA, T, xy, confidence) is None
    assert ray_plane_height(np.zeros(3), np.array([1.0, 0.0, 0.5]), -1.0) is None   # plane behind the ray


def test_bearing_is_the_direction_from_subject_to_camera():
    assert camera_bearing([0.0, 3.0, 2.0], [0.0, 0.0, 0.0]) == pytest.approx(np.pi / 2)
    assert camera_bearing([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]) == pytest.approx(np.pi)
    assert elevation_of_ray(np.array([0.0, np.cos(0.3), -np.sin(0.3)])) == pytest.approx(0.3)

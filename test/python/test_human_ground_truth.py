"""Ground-truth 2-D keypoints: projection (against OpenCV) and visibility (hand-made depth images)."""

import cv2
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from active_hpe.camera import PinholeCamera, look_at
from active_hpe.human import ground_truth_keypoints
from active_hpe.human.ground_truth import (VISIBILITY_OCCLUDED, VISIBILITY_OUT_OF_IMAGE, VISIBILITY_SELF_OCCLUDED,
                                           VISIBILITY_VISIBLE, keypoint_depth_tolerance)
from active_hpe.keypoints import NUM_KEYPOINTS

CAMERA = PinholeCamera(width=640, height=480, fx=400.0, fy=410.0, cx=321.0, cy=238.5)
PERSON = 7


def camera_pose():
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [-100, 5, 30], degrees=True).as_matrix()
    T[:3, 3] = [1.0, -2.0, 1.5]
    return T


def points_in_front(T, rng, n=NUM_KEYPOINTS):
    """World points 3-6 m in front of the camera, inside the image."""
    uv = rng.uniform([40, 40], [600, 440], size=(n, 2))
    z = rng.uniform(3.0, 6.0, size=n)
    camera_points = np.column_stack([(uv[:, 0] - CAMERA.cx) / CAMERA.fx * z, (uv[:, 1] - CAMERA.cy) / CAMERA.fy * z, z])
    return camera_points @ T[:3, :3].T + T[:3, 3], camera_points


def test_projection_equals_opencv_project_points():
    T = camera_pose()
    world, _ = points_in_front(T, np.random.default_rng(1))
    depth = np.zeros((CAMERA.height, CAMERA.width), np.float32)
    xy, _ = ground_truth_keypoints(world, T, CAMERA, depth, np.zeros_like(depth, np.uint8), PERSON)
    T_camera_world = np.linalg.inv(T)
    rvec, _ = cv2.Rodrigues(T_camera_world[:3, :3])
    expected, _ = cv2.projectPoints(world, rvec, T_camera_world[:3, 3], CAMERA.matrix, None)
    np.testing.assert_allclose(xy, expected.reshape(-1, 2), atol=1e-6)


def test_visibility_from_depth_and_mask():
    T = camera_pose()
    world, camera_points = points_in_front(T, np.random.default_rng(2))
    xy, _ = ground_truth_keypoints(world, T, CAMERA, np.zeros((480, 640), np.float32), np.zeros((480, 640), np.uint8), 1)
    depth = np.zeros((480, 640), np.float32)   # 0 = no return: the sky
    mask = np.zeros((480, 640), np.uint8)
    tolerance = keypoint_depth_tolerance()
    expected = np.full(NUM_KEYPOINTS, VISIBILITY_VISIBLE)
    for k, (u, v) in enumerate(np.rint(xy).astype(int)):
        z = camera_points[k, 2]
        case = k % 4
        if case == 0:      # the person's skin just in front of the joint: seen
            depth[v - 1:v + 2, u - 1:u + 2], mask[v - 1:v + 2, u - 1:u + 2] = z - 0.5 * tolerance[k], PERSON
        elif case == 1:    # the person's other arm far in front: self-occluded
            depth[v - 1:v + 2, u - 1:u + 2], mask[v - 1:v + 2, u - 1:u + 2] = z - tolerance[k] - 0.3, PERSON
            expected[k] = VISIBILITY_SELF_OCCLUDED
        elif case == 2:    # a trunk in front: occluded
            depth[v - 1:v + 2, u - 1:u + 2] = z - 1.0
            expected[k] = VISIBILITY_OCCLUDED
        # case 3: nothing drawn there (sky): seen
    _, visibility = ground_truth_keypoints(world, T, CAMERA, depth, mask, PERSON)
    np.testing.assert_array_equal(visibility, expected)


def test_points_outside_the_image_or_behind_the_camera():
    T = np.eye(4)   # camera at the origin looking along world +z
    points = np.tile([0.0, 0.0, 4.0], (NUM_KEYPOINTS, 1))
    points[0] = [0.0, 0.0, -4.0]            # behind
    points[1] = [10.0, 0.0, 4.0]            # far right of the image
    depth = np.full((480, 640), 10.0, np.float32)
    xy, visibility = ground_truth_keypoints(points, T, CAMERA, depth, np.zeros((480, 640), np.uint8), PERSON)
    assert np.all(np.isnan(xy[0])) and visibility[0] == VISIBILITY_OUT_OF_IMAGE
    assert xy[1, 0] > CAMERA.width and visibility[1] == VISIBILITY_OUT_OF_IMAGE
    assert np.all(visibility[2:] == VISIBILITY_VISIBLE)


def test_bad_input_is_rejected():
    with pytest.raises(ValueError):
        ground_truth_keypoints(np.zeros((17, 3)), np.eye(4), CAMERA, np.zeros((480, 640)), np.zeros((480, 640)), 1)
    with pytest.raises(ValueError):
        ground_truth_keypoints(np.zeros((18, 3)), np.eye(4), CAMERA, np.zeros((240, 320)), np.zeros((240, 320)), 1)




@pytest.fixture(scope="module")
def rendered_person():
    """Render the standing person (facing +x at the origin) from the front, from behind and behind a trunk."""
    from active_hpe.human import default_body_model
    from active_hpe.human.appearance import body_colours
    from active_hpe.human.poses import GESTURES, aim_pose
    from active_hpe.render.renderer import Renderer
    from active_hpe.world import World

    body = default_body_model()
    posed = body.pose(0, aim_pose(body, 0, GESTURES["stand"](0.0)))
    camera = PinholeCamera()
    views = {}
    with Renderer(camera) as renderer:
        renderer.set_mesh("person", posed.vertices, body.faces, body_colours(body, 0, 0), PERSON)
        for name, eye, trunks in (("front", [4.0, 0.0, 1.2], []), ("behind", [-4.0, 0.0, 1.2], []),
                                  ("trunk", [4.0, 0.0, 1.2], [[2.0, -0.2, 0.1, 6.0]])):
            renderer.set_static_scene(World.from_trunks(np.array(trunks).reshape(-1, 4)))
            T = look_at(np.array(eye), [0.0, 0.0, 1.0])
            frame = renderer.render(T)
            views[name] = ground_truth_keypoints(posed.keypoints, T, camera, frame.depth, frame.mask, PERSON)[1]
    return views


def test_rendered_person_seen_from_the_front_shows_every_keypoint(rendered_person):
    assert np.all(rendered_person["front"] == VISIBILITY_VISIBLE)


def test_rendered_person_seen_from_behind_hides_the_face(rendered_person):
    from active_hpe.keypoints import INDEX
    behind = rendered_person["behind"]
    for name in ("nose", "left_eye", "right_eye"):
        assert behind[INDEX[name]] == VISIBILITY_SELF_OCCLUDED, name
    for name in ("left_shoulder", "right_shoulder", "left_hip", "right_hip", "neck"):
        assert behind[INDEX[name]] == VISIBILITY_VISIBLE, name


def test_rendered_person_behind_a_trunk_is_occluded_by_the_scene(rendered_person):
    from active_hpe.keypoints import INDEX
    trunk = rendered_person["trunk"]   # a thin trunk in front of the person's right arm
    for name in ("right_elbow", "right_wrist"):
        assert trunk[INDEX[name]] == VISIBILITY_OCCLUDED, name
    for name in ("nose", "left_shoulder", "left_elbow", "left_wrist", "left_hip", "left_knee", "left_ankle"):
        assert trunk[INDEX[name]] == VISIBILITY_VISIBLE, name

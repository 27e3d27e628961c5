"""The rendered person looks human to a real estimator: BlazePose over a 24 x 3 hemisphere of views."""

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera, look_at
from active_hpe.human import default_body_model, ground_truth_keypoints
from active_hpe.human.appearance import body_colours
from active_hpe.human.poses import GESTURES, aim_pose, walking
from active_hpe.keypoints import INDEX, NUM_COCO
from active_hpe.metrics import bbox_size
from active_hpe.render.renderer import Renderer

AZIMUTHS = np.radians(np.arange(24) * 15.0)
ELEVATIONS = np.radians([0.0, 20.0, 40.0])
DISTANCE = 4.5   # m from the pelvis
PERSON = 1




@pytest.fixture(scope="module")
def views():
    from active_hpe.hpe.blazepose import BlazePoseEstimator

    body = default_body_model()
    # A 45 deg horizontal field of view: at the project's default 80 deg (fx = 385) a person 4.5 m away is
    # ~150 px tall and BlazePose's detector misses ~40 % of the views, so the HPE must see a person-sized crop.
    camera = PinholeCamera(fx=770.0, fy=770.0)
    cases = [(0, GESTURES["stand"](0.0)), (1, walking(0.3)), (2, GESTURES["arms_crossed"](0.0))]
    results = []
    with Renderer(camera) as renderer, BlazePoseEstimator(static_image_mode=True) as estimator:
        for shape, spec in cases:
            posed = body.pose(shape, aim_pose(body, shape, spec))
            renderer.set_mesh("person", posed.vertices, body.faces, body_colours(body, shape, seed=shape), PERSON)
            pelvis = 0.5 * (posed.keypoints[INDEX["left_hip"]] + posed.keypoints[INDEX["right_hip"]])
            for elevation in ELEVATIONS:
                for azimuth in AZIMUTHS:
                    direction = [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)]
                    T = look_at(pelvis + DISTANCE * np.array(direction), pelvis)
                    frame = renderer.render(T)
                    gt, _ = ground_truth_keypoints(posed.keypoints, T, camera, frame.depth, frame.mask, PERSON)
                    xy, confidence = estimator.estimate(frame.color)
                    results.append((gt, xy, confidence))
    return results


def test_blazepose_finds_the_person_in_almost_every_view(views):
    detected = [np.any(confidence > 0) for _, _, confidence in views]
    assert len(views) == 3 * 24 * 3
    assert np.mean(detected) >= 0.95


def test_blazepose_error_is_small_relative_to_the_person(views):
    errors = []
    for gt, xy, confidence in views:
        if np.any(confidence > 0):
            found = np.all(np.isfinite(xy[:NUM_COCO]), axis=1)
            error = np.linalg.norm(xy[:NUM_COCO][found] - gt[:NUM_COCO][found], axis=1)
            errors.append(np.median(error) / bbox_size(gt))
    assert np.median(errors) < 0.05


def test_blazepose_reports_nobody_in_an_empty_image_and_rejects_bad_images():
    from active_hpe.hpe.blazepose import BlazePoseEstimator

    with BlazePoseEstimator(static_image_mode=True) as estimator:
        xy, confidence = estimator.estimate(np.full((480, 640, 3), 128, np.uint8))
        assert xy.shape == (18, 2) and np.all(np.isnan(xy)) and not np.any(confidence)
        with pytest.raises(ValueError):
            estimator.estimate(np.zeros((480, 640), np.uint8))
        with pytest.raises(ValueError):
            estimator.estimate(np.zeros((480, 640, 3), np.float32))
    with pytest.raises(ValueError):
        BlazePoseEstimator(min_visibility=2.0)

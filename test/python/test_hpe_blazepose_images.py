"""The default backend (BlazePose) on the rendered views committed in test/data/hpe."""

import os

import cv2
import numpy as np
import pytest

from active_hpe.keypoints import NUM_COCO
from active_hpe.metrics import bbox_size

DATA = os.path.join(os.path.dirname(__file__), "..", "data", "hpe")


def load_views():
    views = np.load(os.path.join(DATA, "views.npz"))
    images = [cv2.cvtColor(cv2.imread(os.path.join(DATA, str(n))), cv2.COLOR_BGR2RGB) for n in views["names"]]
    return images, views["keypoints"]


@pytest.fixture(scope="module", params=[True, False], ids=["static", "video"])
def estimates(request):
    from active_hpe.hpe.backends import make_backend

    images, ground_truth = load_views()
    backend = make_backend("blazepose", static_image_mode=request.param)
    try:
        return [(gt, *backend.estimate(image)) for image, gt in zip(images, ground_truth)]
    finally:
        backend.close()


def test_the_test_data_is_there_and_small():
    images, ground_truth = load_views()
    assert len(images) == 12 and ground_truth.shape == (12, 18, 2)
    size = sum(os.path.getsize(os.path.join(DATA, f)) for f in os.listdir(DATA))
    assert size < 2e6


def test_blazepose_finds_the_person_in_every_view(estimates):
    assert all(np.any(confidence > 0) for _, _, confidence in estimates)


def test_blazepose_median_error_is_below_5_percent_of_the_person(estimates):
    relative = []
    for gt, xy, confidence in estimates:
        both = np.all(np.isfinite(xy[:NUM_COCO]), axis=1) & np.all(np.isfinite(gt[:NUM_COCO]), axis=1)
        relative.append(np.median(np.linalg.norm(xy[:NUM_COCO][both] - gt[:NUM_COCO][both], axis=1)) / bbox_size(gt))
    assert np.median(relative) < 0.05


def test_backend_declares_its_layout():
    from active_hpe.hpe.backends import make_backend

    backend = make_backend("blazepose", static_image_mode=True)
    try:
        assert backend.name == "blazepose"
        assert backend.keypoint_map.num_source_keypoints == 33
    finally:
        backend.close()

"""The keypoint mapping tables in config/keypoint_maps/ and how a map turns a layout into ours."""

import glob
import os

import numpy as np
import pytest

from active_hpe.hpe.blazepose import COCO17_FROM_BLAZEPOSE
from active_hpe.hpe.keypoint_map import KeypointMap, keypoint_map_path, load_keypoint_map
from active_hpe.keypoints import COCO17_NAMES, INDEX, NECK

MAPS_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "config", "keypoint_maps")
TABLES = sorted(glob.glob(os.path.join(MAPS_DIR, "*.yaml")))


def test_there_are_tables_for_the_shipped_layouts():
    names = {os.path.splitext(os.path.basename(p))[0] for p in TABLES}
    assert {"blazepose", "coco17", "trt_pose", "halpe26"} <= names


@pytest.mark.parametrize("path", TABLES, ids=os.path.basename)
def test_every_table_loads_and_maps_every_coco_keypoint_once(path):
    keypoint_map = KeypointMap.from_yaml(path)
    assert keypoint_map.name == os.path.splitext(os.path.basename(path))[0]
    coco_sources = keypoint_map.coco_sources()
    assert np.all(coco_sources >= 0), f"{path} lacks {[n for n, s in zip(COCO17_NAMES, coco_sources) if s < 0]}"
    assert len(set(coco_sources.tolist())) == 17


def test_blazepose_table_is_the_subset_the_estimator_uses():
    assert tuple(load_keypoint_map("blazepose").coco_sources()) == COCO17_FROM_BLAZEPOSE


def test_coco_layout_maps_to_itself_and_computes_the_neck():
    keypoint_map = load_keypoint_map("coco17")
    rng = np.random.default_rng(0)
    xy, conf = rng.uniform(0, 600, (17, 2)), rng.uniform(0.2, 1.0, 17)
    out_xy, out_conf = keypoint_map.apply(xy, conf)
    np.testing.assert_array_equal(out_xy[:17], xy)
    np.testing.assert_array_equal(out_conf[:17], conf)
    shoulders = [INDEX["left_shoulder"], INDEX["right_shoulder"]]
    np.testing.assert_allclose(out_xy[NECK], xy[shoulders].mean(axis=0))
    assert out_conf[NECK] == pytest.approx(conf[shoulders].min())


def test_a_layout_with_its_own_neck_keeps_it():
    keypoint_map = load_keypoint_map("trt_pose")
    xy = np.arange(36, dtype=float).reshape(18, 2)
    out_xy, out_conf = keypoint_map.apply(xy, np.ones(18))
    np.testing.assert_array_equal(out_xy[NECK], xy[17])


def test_a_permuted_layout_is_reordered_and_unmapped_points_are_missing():
    # Source layout: 0 = right_hip, 1 = something we do not use, 2 = left_hip.
    keypoint_map = KeypointMap.from_dict({"name": "toy", "num_source_keypoints": 3,
                                          "keypoints": {0: "right_hip", 2: "left_hip"}})
    xy = np.array([[10.0, 20.0], [30.0, 40.0], [50.0, 60.0]])
    out_xy, out_conf = keypoint_map.apply(xy, np.array([0.9, 0.8, 0.7]))
    np.testing.assert_array_equal(out_xy[INDEX["right_hip"]], [10.0, 20.0])
    np.testing.assert_array_equal(out_xy[INDEX["left_hip"]], [50.0, 60.0])
    assert out_conf[INDEX["left_hip"]] == 0.7
    others = [i for i in range(18) if i not in (INDEX["right_hip"], INDEX["left_hip"])]
    assert np.all(np.isnan(out_xy[others])) and not np.any(out_conf[others])


def test_a_zero_confidence_or_nan_source_point_becomes_missing():
    keypoint_map = load_keypoint_map("coco17")
    xy, conf = np.ones((17, 2)), np.ones(17)
    xy[0] = np.nan
    conf[5] = 0.0
    out_xy, out_conf = keypoint_map.apply(xy, conf)
    assert out_conf[0] == 0 and np.all(np.isnan(out_xy[0]))
    assert out_conf[5] == 0 and np.all(np.isnan(out_xy[5]))
    assert out_conf[NECK] == 0 and np.all(np.isnan(out_xy[NECK]))   # needs both shoulders


@pytest.mark.parametrize("table, message", [
    ({"name": "t", "num_source_keypoints": 2, "keypoints": {0: "nose", 1: "tail"}}, "tail"),
    ({"name": "t", "num_source_keypoints": 2, "keypoints": {0: "nose", 2: "left_eye"}}, "source index 2"),
    ({"name": "t", "num_source_keypoints": 2, "keypoints": {0: "nose", 1: "nose"}}, "more than once"),
    ({"name": "t", "num_source_keypoints": 0, "keypoints": {}}, "num_source_keypoints"),
    ({"name": "t", "num_source_keypoints": 1, "keypoints": {}, "extra": 1}, "extra"),
])
def test_bad_tables_are_rejected_naming_the_problem(table, message):
    with pytest.raises(ValueError, match=message):
        KeypointMap.from_dict(table)


def test_wrong_source_shapes_are_rejected():
    with pytest.raises(ValueError, match="expects"):
        load_keypoint_map("coco17").apply(np.zeros((33, 2)), np.zeros(33))


def test_an_unknown_map_name_is_an_error():
    with pytest.raises(FileNotFoundError):
        keypoint_map_path("no_such_layout")

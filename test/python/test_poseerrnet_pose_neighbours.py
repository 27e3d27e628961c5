import numpy as np
import pytest

from active_hpe.hemisphere import HemisphereGrid
from active_hpe.keypoints import LEFT_HIP, NECK, RIGHT_HIP
from active_hpe.poseerrnet.pose_neighbours import (PoseNeighbourBaseline, camera_relative_predictions,
                                                   pose_descriptor)
from active_hpe.poseerrnet.samples import Samples

GRID = HemisphereGrid(num_azimuth=8, elevations_deg=(0.0, 30.0))


def skeletons(count, seed=0):
    points = np.random.default_rng(seed).normal(scale=0.3, size=(count, 18, 3))
    points[:, LEFT_HIP] = (0.0, 0.1, 1.0)
    points[:, RIGHT_HIP] = (0.0, -0.1, 1.0)
    points[:, NECK] = (0.0, 0.0, 1.5)
    return points


def test_the_descriptor_ignores_where_the_person_stands_and_how_tall_they_are():
    base = skeletons(3)
    moved = 1.8 * base + np.array([2.0, -1.0, 0.3])
    np.testing.assert_allclose(pose_descriptor(moved), pose_descriptor(base), atol=1e-12)
    assert not np.allclose(pose_descriptor(base[:1]), pose_descriptor(base[1:2]))


def test_a_skeleton_without_a_spine_is_refused():
    bad = skeletons(1)
    bad[0, NECK] = bad[0, [LEFT_HIP, RIGHT_HIP]].mean(axis=0)
    with pytest.raises(ValueError, match="spine"):
        pose_descriptor(bad)


def test_the_nearest_reference_answers_with_its_own_map_and_all_references_with_their_mean():
    reference = skeletons(5)
    maps = np.random.default_rng(1).uniform(size=(5,) + GRID.shape)
    query = reference[[3]] + np.random.default_rng(2).normal(scale=1e-3, size=(1, 18, 3))
    np.testing.assert_allclose(PoseNeighbourBaseline.from_reference(reference, maps, 1).predict(query)[0], maps[3])
    np.testing.assert_allclose(PoseNeighbourBaseline.from_reference(reference, maps, 5).predict(query)[0],
                               maps.mean(axis=0))
    with pytest.raises(ValueError, match="neighbours"):
        PoseNeighbourBaseline.from_reference(reference, maps, 6)


def test_each_sample_sees_its_pose_map_from_its_own_camera():
    absolute = np.random.default_rng(3).uniform(size=(2,) + GRID.shape)
    views = np.array([[0, 0, 0], [3, 1, 0], [5, 0, 1]])
    empty = np.zeros((3,) + GRID.shape, np.float32)
    samples = Samples(np.zeros((3, 55), np.float32), empty, empty, empty, np.array([7, 7, 9]), views)
    relative = camera_relative_predictions(absolute, samples, pose_ids=np.array([9, 7]), grid=GRID)
    np.testing.assert_allclose(relative[0], absolute[1])
    np.testing.assert_allclose(relative[1], np.roll(absolute[1], -3, axis=0))
    np.testing.assert_allclose(relative[2], np.roll(absolute[0], -5, axis=0))

import numpy as np
import pytest

from active_hpe.keypoints import LEFT_HIP, NECK, NUM_KEYPOINTS, RIGHT_HIP
from active_hpe.normalization import SPINE_LENGTH, NormalizationStatus, normalize


def random_skeleton(rng):
    xy = rng.uniform(100.0, 500.0, size=(NUM_KEYPOINTS, 2))
    xy[NECK] = [300.0, 150.0]
    xy[LEFT_HIP], xy[RIGHT_HIP] = [320.0, 300.0], [270.0, 310.0]
    return xy, rng.uniform(0.2, 1.0, NUM_KEYPOINTS)


def similarity(xy, angle, scale, translation):
    c, s = np.cos(angle), np.sin(angle)
    return scale * xy @ np.array([[c, -s], [s, c]]).T + translation


def test_spine_lands_on_the_fixed_segment():
    xy, conf = random_skeleton(np.random.default_rng(0))
    normalized, status = normalize(xy, conf)
    assert status is NormalizationStatus.OK
    np.testing.assert_allclose(normalized[NECK], [0.0, -0.5 * SPINE_LENGTH], atol=1e-12)
    np.testing.assert_allclose(0.5 * (normalized[LEFT_HIP] + normalized[RIGHT_HIP]), [0.0, 0.5 * SPINE_LENGTH],
                               atol=1e-12)


def test_known_answer_for_a_tilted_spine():
    xy = np.full((NUM_KEYPOINTS, 2), np.nan)
    conf = np.zeros(NUM_KEYPOINTS)
    # Spine from mid-hip (10, 0) to neck (10, 4): pointing down in the image (y down), length 4.
    xy[NECK], xy[LEFT_HIP], xy[RIGHT_HIP] = [10.0, 4.0], [11.0, 0.0], [9.0, 0.0]
    xy[0] = [12.0, 6.0]                      # 2 px right of the neck and 2 px further along the spine
    conf[[NECK, LEFT_HIP, RIGHT_HIP, 0]] = 1.0
    normalized, status = normalize(xy, conf)
    assert status is NormalizationStatus.OK
    # A half turn maps the spine onto "up": the point ends up left of the neck and above it, /4.
    np.testing.assert_allclose(normalized[0], [-0.5, -1.0], atol=1e-12)
    np.testing.assert_allclose(normalized[LEFT_HIP], [-0.25, 0.5], atol=1e-12)
    assert np.all(np.isnan(normalized[1:LEFT_HIP]))


def test_similarity_transforms_are_removed_exactly():
    rng = np.random.default_rng(42)
    for _ in range(200):
        xy, conf = random_skeleton(rng)
        moved = similarity(xy, rng.uniform(-np.pi, np.pi), rng.uniform(0.05, 20.0), rng.uniform(-1e3, 1e3, 2))
        reference, _ = normalize(xy, conf)
        normalized, status = normalize(moved, conf)
        assert status is NormalizationStatus.OK
        np.testing.assert_allclose(normalized, reference, atol=1e-9)


def test_a_mirror_image_is_not_folded_onto_the_original():
    xy, conf = random_skeleton(np.random.default_rng(1))
    mirrored = xy * [-1.0, 1.0]
    assert not np.allclose(normalize(mirrored, conf)[0], normalize(xy, conf)[0])


def test_missing_keypoints_stay_missing_and_do_not_move_the_rest():
    xy, conf = random_skeleton(np.random.default_rng(2))
    reference, _ = normalize(xy, conf)
    xy[3], conf[3] = np.nan, 0.0
    conf[7] = 0.0                              # confidence 0 counts as missing even with coordinates
    normalized, status = normalize(xy, conf)
    assert status is NormalizationStatus.OK
    assert np.all(np.isnan(normalized[[3, 7]]))
    keep = np.setdiff1d(np.arange(NUM_KEYPOINTS), [3, 7])
    np.testing.assert_allclose(normalized[keep], reference[keep], atol=1e-12)


@pytest.mark.parametrize("index,expected", [(NECK, NormalizationStatus.MISSING_NECK),
                                            (LEFT_HIP, NormalizationStatus.MISSING_HIP),
                                            (RIGHT_HIP, NormalizationStatus.MISSING_HIP)])
def test_missing_spine_gives_no_output_and_says_why(index, expected):
    xy, conf = random_skeleton(np.random.default_rng(3))
    conf[index] = 0.0
    assert normalize(xy, conf) == (None, expected)
    xy[index], conf[index] = np.nan, 0.7       # NaN coordinates with a confidence are missing too
    assert normalize(xy, conf) == (None, expected)


def test_degenerate_spine_and_bad_shapes():
    xy, conf = random_skeleton(np.random.default_rng(4))
    xy[NECK] = 0.5 * (xy[LEFT_HIP] + xy[RIGHT_HIP])
    assert normalize(xy, conf) == (None, NormalizationStatus.DEGENERATE_SPINE)
    with pytest.raises(ValueError):
        normalize(xy[:17], conf[:17])
    with pytest.raises(ValueError):
        normalize(xy, conf[:17])

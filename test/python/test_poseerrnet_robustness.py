import cv2
import numpy as np
import pytest

from active_hpe.poseerrnet.robustness import (KINDS, LEVELS, changed_bins, markdown_table, random_similarity,
                                              robustness_table, warp_image)

SIZE = (64, 48)
CENTRE = np.array([(SIZE[0] - 1) / 2.0, (SIZE[1] - 1) / 2.0])


def decompose(matrix):
    """(scale, angle deg, translation of the centre) of a similarity 2x3 matrix."""
    scale = np.hypot(matrix[0, 0], matrix[1, 0])
    angle = np.rad2deg(np.arctan2(-matrix[0, 1], matrix[0, 0]))
    return scale, angle, matrix[:, :2] @ CENTRE + matrix[:, 2] - CENTRE


@pytest.mark.parametrize("level", LEVELS, ids=lambda level: level.name)
def test_each_kind_draws_only_its_component_within_the_level(level):
    rng = np.random.default_rng(0)
    for _ in range(100):
        scale, angle, shift = decompose(random_similarity(rng, level, "translation", SIZE))
        assert scale == pytest.approx(1.0) and angle == pytest.approx(0.0) and np.hypot(*shift) <= level.max_translation_px
        scale, angle, shift = decompose(random_similarity(rng, level, "rotation", SIZE))
        assert scale == pytest.approx(1.0) and abs(angle) <= level.max_rotation_deg + 1e-9
        np.testing.assert_allclose(shift, 0.0, atol=1e-9)        # about the image centre
        scale, angle, shift = decompose(random_similarity(rng, level, "scale", SIZE))
        assert 1.0 <= scale <= level.max_scale and angle == pytest.approx(0.0)
        np.testing.assert_allclose(shift, 0.0, atol=1e-9)
        scale, angle, shift = decompose(random_similarity(rng, level, "all", SIZE))
        assert 1.0 <= scale <= level.max_scale and abs(angle) <= level.max_rotation_deg + 1e-9
        assert np.hypot(*shift) <= level.max_translation_px + 1e-9
    with pytest.raises(ValueError):
        random_similarity(rng, LEVELS[0], "shear", SIZE)


def test_warp_moves_image_content_by_the_matrix():
    image = np.zeros((SIZE[1], SIZE[0], 3), np.uint8)
    image[10, 20] = 255
    matrix = cv2.getRotationMatrix2D(tuple(CENTRE), 30.0, 1.1)
    matrix[:, 2] += [3.0, -2.0]
    warped = warp_image(image, matrix)
    expected = matrix @ [20.0, 10.0, 1.0]
    brightest = np.unravel_index(np.argmax(warped[..., 0]), warped.shape[:2])
    assert np.hypot(brightest[1] - expected[0], brightest[0] - expected[1]) <= 1.0


def test_changed_bins_counts_quantised_cells():
    reference = np.array([[0.01, 0.50], [0.97, 0.30]])
    perturbed = np.array([[0.02, 0.53], [1.00, 0.20]])   # bins 0->0, 10->11, 20->20, 6->4
    assert changed_bins(reference, perturbed) == (2, 4)
    assert changed_bins(reference, None) == (4, 4)


def test_table_of_a_constant_and_of_a_fragile_predictor():
    frames = [(np.full((SIZE[1], SIZE[0], 3), 100 + i, np.uint8), 0.0) for i in range(3)]
    constant = np.full((4, 2), 0.3)
    table, used, skipped = robustness_table(frames, lambda image, elevation: constant, seed=1)
    assert (used, skipped) == (3, 0) and set(table) == {(level.name, kind) for level in LEVELS for kind in KINDS}
    assert all(cell.percent == 0.0 and cell.cells == 3 * 8 for cell in table.values())
    # A predictor that loses the skeleton on any change of the image: every perturbed frame counts all
    # its bins as changed. A black frame has no skeleton even unperturbed: it is skipped.
    rng = np.random.default_rng(2)
    textured = [(rng.integers(0, 255, (SIZE[1], SIZE[0], 3), dtype=np.uint8), 0.0) for _ in range(2)]
    originals = {image.tobytes() for image, _ in textured}
    fragile = lambda image, elevation: constant if image.tobytes() in originals else None
    black = (np.zeros((SIZE[1], SIZE[0], 3), np.uint8), 0.0)
    table, used, skipped = robustness_table(textured + [black], fragile, seed=1)
    assert (used, skipped) == (2, 1)
    assert all(cell.percent == 100.0 and cell.lost_frames == 2 for cell in table.values())
    assert "| T2 | 100.0 / 11 |" in markdown_table(table)

"""The overlay and the field picture draw what they should where they should."""

import numpy as np

from active_hpe.hemisphere import HemisphereGrid
from active_hpe.perception.field_picture import HemisphereView, draw_field
from active_hpe.perception.overlay import BONE_COLOUR, cell_description, draw_overlay, error_colour
from active_hpe.perception.pipeline import FrameResult

GRID = HemisphereGrid()


def test_error_colours_run_from_green_to_red():
    assert error_colour(0.0) == (0, 255, 0)
    assert error_colour(0.5) == (0, 255, 255)
    assert error_colour(1.0) == (0, 0, 255)


def test_cell_description_names_azimuth_and_elevation():
    errors = np.zeros((24, 3))
    errors[21, 2] = 0.25
    assert cell_description(GRID, 2 * 24 + 21, errors) == "az -45 el 40: 0.25"


def test_overlay_draws_the_bones_between_detected_keypoints_only():
    xy, confidence = np.full((18, 2), np.nan), np.zeros(18)
    xy[[5, 7]], confidence[[5, 7]] = [[100.0, 100.0], [100.0, 300.0]], 1.0   # left shoulder -> elbow
    result = FrameResult(xy, confidence, "missing_neck")
    bgr = draw_overlay(np.zeros((480, 640, 3), np.uint8), result, GRID)
    assert tuple(bgr[200, 100]) == BONE_COLOUR
    assert not bgr[200, 300].any()


def test_field_picture_colours_the_best_view_green_and_the_worst_red():
    errors = np.full((24, 3), 0.5)
    errors[0, 0], errors[12, 2] = 0.1, 0.9     # towards the camera best, from behind and above worst
    picture = draw_field(GRID, errors, elevation=0.0)
    view = HemisphereView(480)
    for (a, e), colour in (((0, 0), (0, 255, 0)), ((12, 2), (0, 0, 255))):
        rows, cols = np.nonzero(np.all(picture == colour, axis=-1))
        assert rows.size > 20
        # The pixels of that colour are the arrow of that view: between its tail and its head.
        shaft_middle = view.pixels(0.85 * GRID.directions()[a, e])[0]
        assert np.hypot(cols.mean() - shaft_middle[0], rows.mean() - shaft_middle[1]) < 12

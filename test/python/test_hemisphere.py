import numpy as np
import pytest

from active_hpe.hemisphere import HemisphereGrid


def test_default_grid_is_24_by_3():
    grid = HemisphereGrid()
    assert grid.shape == (24, 3)
    assert grid.azimuth_step == pytest.approx(np.deg2rad(15.0))
    np.testing.assert_allclose(np.rad2deg(grid.elevations), [0, 20, 40])


def test_directions_turn_counter_clockwise_from_the_heading():
    grid = HemisphereGrid(num_azimuth=4, elevations_deg=(0.0, 30.0))
    d = grid.directions(heading=np.pi / 2)          # column 0 points along +y
    np.testing.assert_allclose(d[0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(d[1, 0], [-1, 0, 0], atol=1e-12)   # +90 deg: counter-clockwise seen from above
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0)
    assert d[2, 1, 2] == pytest.approx(0.5)


def test_camera_relative_reindexing():
    grid = HemisphereGrid(num_azimuth=6, elevations_deg=(0.0,))
    absolute = np.arange(6, dtype=float)[:, None]
    relative = grid.camera_relative(absolute, camera_column=4)
    # Column 0 is the camera's own view, column 1 one step counter-clockwise from it.
    assert relative[:, 0].tolist() == [4, 5, 0, 1, 2, 3]
    np.testing.assert_array_equal(grid.absolute(relative, 4), absolute)
    with pytest.raises(ValueError):
        grid.camera_relative(np.zeros((5, 1)), 0)


def test_invalid_grids_are_refused():
    with pytest.raises(ValueError):
        HemisphereGrid(num_azimuth=0)
    with pytest.raises(ValueError):
        HemisphereGrid(elevations_deg=(40.0, 20.0))

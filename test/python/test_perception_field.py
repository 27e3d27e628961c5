"""Cell order, best cells and the temporal smoothing of the field."""

import numpy as np
import pytest

from active_hpe.perception.field import FieldSmoother, best_two_cells, flatten_cells, shift_azimuth


def test_cells_are_flattened_elevation_major():
    errors = np.arange(24 * 3, dtype=float).reshape(24, 3)     # errors[a, e] = 3 a + e
    flat = flatten_cells(errors)
    for a, e in [(0, 0), (5, 1), (23, 2)]:
        assert flat[e * 24 + a] == errors[a, e]


def test_best_two_cells_by_brute_force():
    rng = np.random.default_rng(1)
    for _ in range(20):
        errors = rng.uniform(size=(24, 3))
        flat = flatten_cells(errors)
        best, second = best_two_cells(errors)
        assert flat[best] == flat.min()
        assert flat[second] == np.sort(flat)[1] and second != best


def test_ties_keep_the_lower_index():
    errors = np.ones((4, 2))
    assert best_two_cells(errors) == (0, 1)


def test_integer_and_fractional_azimuth_shifts():
    errors = np.arange(8, dtype=float)[:, None] * np.ones((1, 2))
    np.testing.assert_array_equal(shift_azimuth(errors, 2)[:, 0], np.roll(np.arange(8), -2))
    np.testing.assert_allclose(shift_azimuth(errors, 0.5)[:3, 0], [0.5, 1.5, 2.5])
    np.testing.assert_allclose(shift_azimuth(errors, 0.5)[7, 0], 3.5)     # between 7 and 0 (wraps)
    np.testing.assert_allclose(shift_azimuth(errors, -1)[0, 0], 7.0)


def test_no_window_returns_the_field_itself():
    smoother = FieldSmoother(0.0, 5, 24)
    rng = np.random.default_rng(2)
    for stamp in range(3):
        errors = rng.uniform(size=(24, 3))
        np.testing.assert_array_equal(smoother.add(float(stamp), errors, 0.3 * stamp), errors)
    assert len(smoother) == 1


def test_fields_from_a_moving_camera_are_averaged_in_the_same_world_views():
    # A fixed world map (best view towards world yaw 0), seen by a camera turning a column per frame:
    # camera-relative maps are rolled; the smoothed map must equal the current frame's own map.
    step = 2 * np.pi / 24
    world = np.linspace(0.0, 1.0, 24)[:, None] * np.ones((1, 3))
    smoother = FieldSmoother(1.0, 5, 24)
    for k in range(5):
        bearing = k * step
        relative = np.roll(world, -k, axis=0)          # column a looks from bearing + a * step
        smoothed = smoother.add(0.1 * k, relative, bearing)
        np.testing.assert_allclose(smoothed, relative, atol=1e-12)


def test_jitter_is_averaged_over_the_window_and_old_fields_leave_it():
    smoother = FieldSmoother(0.25, 10, 4)
    ones, zeros = np.ones((4, 2)), np.zeros((4, 2))
    smoother.add(0.0, ones, 0.0)
    np.testing.assert_allclose(smoother.add(0.1, zeros, 0.0), 0.5 * ones)
    np.testing.assert_allclose(smoother.add(0.2, zeros, 0.0), ones / 3)
    np.testing.assert_allclose(smoother.add(0.3, zeros, 0.0), zeros)   # 0.0 is older than 0.3 - 0.25
    assert len(smoother) == 3


def test_max_frames_bounds_the_average_and_time_going_back_resets():
    smoother = FieldSmoother(10.0, 2, 4)
    for stamp, value in [(0.0, 0.0), (0.1, 1.0), (0.2, 2.0)]:
        out = smoother.add(stamp, np.full((4, 2), value), 0.0)
    np.testing.assert_allclose(out, 1.5)
    np.testing.assert_allclose(smoother.add(0.05, np.full((4, 2), 7.0), 0.0), 7.0)
    assert len(smoother) == 1


def test_bad_smoother_settings_are_rejected():
    with pytest.raises(ValueError, match="window"):
        FieldSmoother(-1.0, 3, 24)
    with pytest.raises(ValueError, match="max_frames"):
        FieldSmoother(1.0, 0, 24)

"""Image payloads: the three colour encodings, and the refusals."""

import numpy as np
import pytest

from active_hpe.perception.image import ImageError, rgb_from_image


def test_rgb_bgr_and_mono_decode_to_the_same_rgb():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (4, 5, 3), dtype=np.uint8)
    np.testing.assert_array_equal(rgb_from_image("rgb8", 5, 4, 15, rgb.tobytes()), rgb)
    np.testing.assert_array_equal(rgb_from_image("bgr8", 5, 4, 15, rgb[..., ::-1].tobytes()), rgb)
    grey = rgb[..., 0]
    np.testing.assert_array_equal(rgb_from_image("mono8", 5, 4, 5, grey.tobytes()), np.dstack([grey] * 3))


def test_row_padding_is_skipped():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    padded = np.zeros((2, 12), np.uint8)
    padded[:, :9] = rgb.reshape(2, 9)
    np.testing.assert_array_equal(rgb_from_image("rgb8", 3, 2, 12, padded.tobytes()), rgb)
    padded[:, :9] = rgb[..., ::-1].reshape(2, 9)
    np.testing.assert_array_equal(rgb_from_image("bgr8", 3, 2, 12, padded.tobytes()), rgb)
    grey = np.zeros((2, 4), np.uint8)
    grey[:, :3] = rgb[..., 0]
    np.testing.assert_array_equal(rgb_from_image("mono8", 3, 2, 4, grey.tobytes()), np.repeat(rgb[..., :1], 3, axis=2))


@pytest.mark.parametrize("encoding", ["16UC1", "32FC1", "rgba8", "bayer_rggb8", ""])
def test_other_encodings_are_refused_by_name(encoding):
    with pytest.raises(ImageError, match=f"encoding '{encoding}'"):
        rgb_from_image(encoding, 2, 2, 8, bytes(16))


def test_empty_and_short_images_are_refused():
    with pytest.raises(ImageError, match="empty"):
        rgb_from_image("rgb8", 0, 0, 0, b"")
    with pytest.raises(ImageError, match="does not fit"):
        rgb_from_image("rgb8", 4, 4, 12, bytes(40))
    with pytest.raises(ImageError, match="does not fit"):
        rgb_from_image("bgr8", 4, 4, 8, bytes(64))

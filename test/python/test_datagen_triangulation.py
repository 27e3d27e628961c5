"""Batch DLT triangulation with robust weighting, on a known skeleton seen by a ring of cameras."""

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera, transform_points
from active_hpe.datagen.triangulation import TriangulationConfig, projection_matrices, triangulate
from active_hpe.camera import look_at
from active_hpe.render.projection import invert_transform

CAMERA = PinholeCamera()


def skeleton(seed=0):
    """18 points of a standing person's size around (0, 0, 1): x +-0.25, y +-0.25, z 0.05..1.75 m."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.25, 0.25, 18), rng.uniform(-0.25, 0.25, 18), rng.uniform(0.05, 1.75, 18)])


def ring(count=8, distance=4.0, height=1.5):
    poses = []
    for angle in np.linspace(0.0, 2.0 * np.pi, count, endpoint=False):
        eye = [distance * np.cos(angle), distance * np.sin(angle), height]
        poses.append(look_at(eye, [0.0, 0.0, 1.0]))
    return np.array(poses)


def observe(points, poses):
    return np.array([CAMERA.project(transform_points(invert_transform(T), points)) for T in poses])


def test_projection_matrices_agree_with_the_pinhole_camera():
    points, poses = skeleton(), ring(3)
    P = projection_matrices(CAMERA.matrix, poses)
    homogeneous = np.einsum("vij,kj->vki", P, np.column_stack([points, np.ones(18)]))
    np.testing.assert_allclose(homogeneous[..., :2] / homogeneous[..., 2:], observe(points, poses), atol=1e-9)


def test_noise_free_views_recover_the_skeleton_within_a_centimetre():
    points, poses = skeleton(), ring()
    result = triangulate(projection_matrices(CAMERA.matrix, poses), observe(points, poses), np.ones((8, 18)))
    assert np.max(np.linalg.norm(result.points - points, axis=1)) < 0.01
    assert np.all(result.views_used == 8)
    assert np.nanmax(result.rms_residual_px) < 1e-3


def test_error_grows_gracefully_with_pixel_noise():
    points, poses = skeleton(1), ring()
    P = projection_matrices(CAMERA.matrix, poses)
    rng = np.random.default_rng(2)
    errors = []
    for sigma in (1.0, 3.0, 6.0):
        noisy = observe(points, poses) + rng.normal(0.0, sigma, (8, 18, 2))
        result = triangulate(P, noisy, np.ones((8, 18)))
        errors.append(np.median(np.linalg.norm(result.points - points, axis=1)))
    # At 4 m with fx = 385, 1 px is ~1 cm across the ray; 8 views average it down.
    assert errors[0] < 0.01 and errors[2] < 0.05
    assert errors[0] < errors[1] < errors[2]


def test_a_missing_view_and_missing_keypoints_still_triangulate():
    points, poses = skeleton(3), ring()
    xy, confidence = observe(points, poses), np.ones((8, 18))
    xy[2], confidence[2] = np.nan, 0.0                 # a whole view lost
    xy[[0, 1, 3, 4, 5], 7], confidence[[0, 1, 3, 4, 5], 7] = np.nan, 0.0   # keypoint 7 left in 2 views
    xy[[0, 1, 3, 4, 5, 6], 9], confidence[[0, 1, 3, 4, 5, 6], 9] = np.nan, 0.0  # keypoint 9 in 1 view
    result = triangulate(projection_matrices(CAMERA.matrix, poses), xy, confidence)
    assert result.views_used[0] == 7 and result.views_used[7] == 2 and result.views_used[9] == 1
    error = np.linalg.norm(result.points - points, axis=1)
    assert np.all(np.isnan(result.points[9]))
    assert np.nanmax(error) < 0.01


def test_robust_weighting_rejects_a_gross_outlier():
    points, poses = skeleton(4), ring()
    P = projection_matrices(CAMERA.matrix, poses)
    rng = np.random.default_rng(5)
    xy = observe(points, poses) + rng.normal(0.0, 1.0, (8, 18, 2))
    xy[3] += 60.0                                        # one view wrong by 85 px everywhere
    robust = triangulate(P, xy, np.ones((8, 18)))
    plain = triangulate(P, xy, np.ones((8, 18)), TriangulationConfig(iterations=0))
    robust_error = np.median(np.linalg.norm(robust.points - points, axis=1))
    plain_error = np.median(np.linalg.norm(plain.points - points, axis=1))
    assert robust_error < 0.02
    assert robust_error < 0.5 * plain_error


def test_bad_inputs_are_rejected():
    with pytest.raises(ValueError, match="robust_scale_px"):
        TriangulationConfig(robust_scale_px=0.0).validate()
    with pytest.raises(ValueError, match="min_views"):
        TriangulationConfig(min_views=1).validate()
    with pytest.raises(ValueError, match="do not match"):
        triangulate(np.zeros((2, 3, 4)), np.zeros((3, 18, 2)), np.ones((3, 18)))

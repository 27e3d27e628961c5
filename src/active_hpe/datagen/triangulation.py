"""Batch triangulation of a skeleton from calibrated views: DLT with robust (IRLS) weighting.

Each keypoint is triangulated independently from the views that see it, all keypoints at once
(vectorised over the skeleton). The DLT rows of a view are scaled by 1 / depth, so the algebraic error
they minimise is the pixel reprojection error; iteratively reweighted least squares then gives every
observation the weight confidence x cauchy(residual / robust_scale_px), so a gross outlier (a swapped
left/right keypoint, a false detection) stops pulling the point after a few iterations.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class TriangulationConfig:
    robust_scale_px: float = 8.0   # Cauchy scale: residuals of this size get half the weight
    iterations: int = 10
    min_views: int = 2

    def validate(self):
        if not self.robust_scale_px > 0:
            raise ValueError(f"TriangulationConfig.robust_scale_px must be > 0, got {self.robust_scale_px}")
        if not (isinstance(self.iterations, int) and self.iterations >= 0):
            raise ValueError(f"TriangulationConfig.iterations must be an integer >= 0, got {self.iterations}")
        if not (isinstance(self.min_views, int) and self.min_views >= 2):
            raise ValueError(f"TriangulationConfig.min_views must be an integer >= 2, got {self.min_views}")


@dataclass(frozen=True)
class Triangulation:
    points: np.ndarray          # (K, 3), NaN where fewer than min_views views saw the keypoint
    views_used: np.ndarray      # (K,) number of views with a non-zero weight
    rms_residual_px: np.ndarray  # (K,) weighted RMS reprojection error at the solution


def projection_matrices(K, T_world_camera):
    """(V, 3, 4) P = K [R | t] of cameras with intrinsics K (3x3 or (V, 3, 3)) and poses (V, 4, 4) (optical)."""
    T = np.asarray(T_world_camera, dtype=np.float64)
    K = np.broadcast_to(np.asarray(K, dtype=np.float64), (len(T), 3, 3))
    rotation = np.transpose(T[:, :3, :3], (0, 2, 1))
    translation = -np.einsum("vij,vj->vi", rotation, T[:, :3, 3])
    return np.einsum("vij,vjk->vik", K, np.concatenate([rotation, translation[:, :, None]], axis=2))


def project(P, points):
    """(V, K, 2) pixels and (V, K) depths of points (K, 3) in every view."""
    homogeneous = np.concatenate([points, np.ones((len(points), 1))], axis=1)
    image = np.einsum("vij,kj->vki", P, homogeneous)
    depth = image[..., 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        return image[..., :2] / depth[..., None], depth


def _solve(P, xy, weights):
    """Weighted DLT of every keypoint: (K, 3) points, NaN where the system is degenerate."""
    # Rows u P3 - P1 and v P3 - P2 per view: (K, V, 2, 4).
    rows = xy[..., None] * P[:, None, 2:3, :] - P[:, None, :2, :]
    rows = np.transpose(rows, (1, 0, 2, 3)) * np.transpose(weights)[:, :, None, None]
    A = rows.reshape(rows.shape[0], -1, 4)
    _, _, vh = np.linalg.svd(A)
    homogeneous = vh[:, -1, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        points = homogeneous[:, :3] / homogeneous[:, 3:4]
    points[np.abs(homogeneous[:, 3]) < 1e-12] = np.nan
    return points


def triangulate(P, xy, confidence, config=None):
    """Triangulates K keypoints seen in V views.

    P (V, 3, 4) projection matrices; xy (V, K, 2) pixels (NaN = not seen); confidence (V, K) >= 0
    (0 = not seen). Returns a Triangulation.
    """
    config = config or TriangulationConfig()
    config.validate()
    P = np.asarray(P, dtype=np.float64)
    xy = np.asarray(xy, dtype=np.float64)
    confidence = np.asarray(confidence, dtype=np.float64)
    if P.ndim != 3 or P.shape[1:] != (3, 4) or xy.shape != (len(P), xy.shape[1], 2) or confidence.shape != xy.shape[:2]:
        raise ValueError(f"triangulate: P {P.shape}, xy {xy.shape} and confidence {confidence.shape} do not match")
    seen = np.all(np.isfinite(xy), axis=-1) & np.isfinite(confidence) & (confidence > 0)
    prior = np.where(seen, confidence, 0.0)
    xy = np.where(seen[..., None], xy, 0.0)
    enough = seen.sum(axis=0) >= config.min_views
    # Initial scale: 1 / typical depth is unknown, so start from rows normalised by ||P3|| (a constant).
    weights = prior / np.linalg.norm(P[:, 2, :3], axis=1)[:, None]
    points = _solve(P, xy, weights)
    robust = np.ones_like(prior)
    for _ in range(config.iterations):
        projected, depth = project(P, np.nan_to_num(points))
        residual = np.linalg.norm(projected - xy, axis=-1)
        robust = 1.0 / (1.0 + (residual / config.robust_scale_px) ** 2)
        usable = seen & (depth > 0)
        weights = np.where(usable, prior * robust / np.where(usable, depth, 1.0), 0.0)
        points = _solve(P, xy, weights)
    projected, depth = project(P, np.nan_to_num(points))
    residual = np.where(seen, np.linalg.norm(projected - xy, axis=-1), 0.0)
    final_weight = prior * robust
    with np.errstate(invalid="ignore", divide="ignore"):
        rms = np.sqrt(np.sum(final_weight * residual ** 2, axis=0) / np.sum(final_weight, axis=0))
    points[~enough] = np.nan
    rms[~enough] = np.nan
    return Triangulation(points=points, views_used=seen.sum(axis=0), rms_residual_px=rms)

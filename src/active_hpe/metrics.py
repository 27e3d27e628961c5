"""HPE accuracy against the ground truth, as DESIGN.md defines it.

s is the larger side of the ground-truth 2-D bounding box of the COCO keypoints. Only the 17 COCO
keypoints count (the neck is derived). An undetected keypoint is wrong for PCK, counts 1 in the
per-view error and is left out of the MSE (whose detection rate is reported beside it).
"""

from dataclasses import dataclass

import numpy as np

from .keypoints import NUM_COCO, missing_mask

PCK_THRESHOLD = 0.1   # fraction of s
ERROR_BINS = 21       # quantisation of per-view errors for robustness reports


@dataclass(frozen=True)
class FrameMetrics:
    bbox_size: float
    pck: float
    mse: float           # px^2 over detected keypoints, NaN if none detected
    detection_rate: float
    view_error: float


def bbox_size(gt_xy):
    """The larger side of the 2-D box around the ground-truth COCO keypoints (px)."""
    gt = np.asarray(gt_xy, dtype=np.float64)[:NUM_COCO]
    finite = np.all(np.isfinite(gt), axis=1)
    if not finite.any():
        raise ValueError("the ground truth has no finite keypoint")
    extent = gt[finite].max(axis=0) - gt[finite].min(axis=0)
    return float(max(extent.max(), 1e-9))


def frame_metrics(gt_xy, est_xy, est_confidence):
    """Metrics of one estimate (xy (>=17, 2), confidences) against the ground truth (>=17, 2)."""
    gt = np.asarray(gt_xy, dtype=np.float64)[:NUM_COCO]
    est = np.asarray(est_xy, dtype=np.float64)[:NUM_COCO]
    conf = np.asarray(est_confidence, dtype=np.float64)[:NUM_COCO]
    if gt.shape != (NUM_COCO, 2) or est.shape != (NUM_COCO, 2) or conf.shape != (NUM_COCO,):
        raise ValueError(f"expected 17 keypoints, got gt {gt.shape}, estimate {est.shape}, confidences {conf.shape}")
    s = bbox_size(gt)
    detected = ~missing_mask(est, conf)
    error = np.linalg.norm(est - gt, axis=1)
    normalised = np.where(detected, np.minimum(1.0, error / s), 1.0)
    correct = detected & (error <= PCK_THRESHOLD * s)
    mse = float(np.mean(error[detected] ** 2)) if detected.any() else float("nan")
    return FrameMetrics(bbox_size=s, pck=float(correct.mean()), mse=mse,
                        detection_rate=float(detected.mean()), view_error=float(normalised.mean()))


def view_error(gt_xy, est_xy, est_confidence):
    """The per-view error PoseErrNet predicts: mean of min(1, error / s), undetected = 1."""
    return frame_metrics(gt_xy, est_xy, est_confidence).view_error


def quantise_error(error):
    """Bin index (0..20) of per-view errors in [0, 1] into ERROR_BINS equal bins."""
    e = np.clip(np.asarray(error, dtype=np.float64), 0.0, 1.0)
    return np.minimum((e * ERROR_BINS).astype(int), ERROR_BINS - 1)

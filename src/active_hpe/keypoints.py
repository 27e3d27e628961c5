"""The keypoint schema of the whole project: COCO-17 order plus index 17 = neck (mid-shoulder)."""

import numpy as np

COCO17_NAMES = (
    "nose", "left_eye", "right_eye", "left_ear", "right_ear",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
    "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle",
)
KEYPOINT_NAMES = COCO17_NAMES + ("neck",)
NUM_COCO = len(COCO17_NAMES)
NUM_KEYPOINTS = len(KEYPOINT_NAMES)
INDEX = {name: i for i, name in enumerate(KEYPOINT_NAMES)}
NECK = INDEX["neck"]
LEFT_SHOULDER, RIGHT_SHOULDER = INDEX["left_shoulder"], INDEX["right_shoulder"]
LEFT_HIP, RIGHT_HIP = INDEX["left_hip"], INDEX["right_hip"]

# Bones drawn for overlays and markers (pairs of keypoint indices).
SKELETON_EDGES = (
    (0, 1), (0, 2), (1, 3), (2, 4), (0, NECK), (NECK, 5), (NECK, 6), (5, 7), (7, 9), (6, 8), (8, 10),
    (5, 11), (6, 12), (11, 12), (11, 13), (13, 15), (12, 14), (14, 16),
)


def with_neck(coco_xy, coco_confidence):
    """Appends the neck (mid-shoulder) to COCO-17 keypoints.

    coco_xy: (17, D) coordinates, NaN where missing; coco_confidence: (17,) in [0, 1].
    The neck exists only when both shoulders do; its confidence is the smaller of theirs.
    Returns ((18, D) coordinates, (18,) confidences).
    """
    xy = np.asarray(coco_xy, dtype=np.float64)
    conf = np.asarray(coco_confidence, dtype=np.float64)
    if xy.shape[0] != NUM_COCO or conf.shape != (NUM_COCO,):
        raise ValueError(f"expected 17 COCO keypoints, got coordinates {xy.shape} and confidences {conf.shape}")
    shoulders_seen = conf[LEFT_SHOULDER] > 0 and conf[RIGHT_SHOULDER] > 0
    neck = 0.5 * (xy[LEFT_SHOULDER] + xy[RIGHT_SHOULDER]) if shoulders_seen else np.full(xy.shape[1], np.nan)
    neck_conf = min(conf[LEFT_SHOULDER], conf[RIGHT_SHOULDER]) if shoulders_seen else 0.0
    return np.vstack([xy, neck]), np.append(conf, neck_conf)


def missing_mask(xy, confidence):
    """True where a keypoint is missing: confidence 0 (or NaN) or a non-finite coordinate."""
    xy = np.asarray(xy, dtype=np.float64)
    return ~(np.asarray(confidence) > 0) | ~np.all(np.isfinite(xy), axis=-1)

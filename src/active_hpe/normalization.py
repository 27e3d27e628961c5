"""Spine normalisation of 2-D keypoints (the paper's PoseErrNet input abstraction).

The spine is the segment from the mid-hip (midpoint of the two hips) to the neck (index 17,
mid-shoulder). A similarity transform (translation, rotation, uniform scale) moves the spine's
midpoint to SPINE_CENTER, turns it to point along SPINE_DIRECTION and scales it to SPINE_LENGTH.
It removes what the drone's distance, roll and image position change, and keeps what the view
changes (the 2-D shape of the body; mirror images stay distinct since a reflection is not applied).

Normalised coordinates are in spine lengths, image axes (x right, y down): the neck lands at
(0, -0.5) and the mid-hip at (0, 0.5).
"""

import enum

import numpy as np

from .keypoints import LEFT_HIP, NECK, NUM_KEYPOINTS, RIGHT_HIP, missing_mask

SPINE_CENTER = np.zeros(2)
SPINE_DIRECTION = np.array([0.0, -1.0])   # mid-hip -> neck points up in the image
SPINE_LENGTH = 1.0
# Below this spine length (px) the rotation is undefined and the scale explodes.
MIN_SPINE_PX = 1e-3


class NormalizationStatus(enum.Enum):
    OK = "ok"
    MISSING_NECK = "missing_neck"          # the neck (both shoulders) was not detected
    MISSING_HIP = "missing_hip"            # at least one hip was not detected
    DEGENERATE_SPINE = "degenerate_spine"  # neck and mid-hip coincide


def normalize(xy, confidence):
    """Normalises one skeleton.

    xy: (18, 2) pixels, NaN where missing; confidence: (18,) in [0, 1], 0 where missing.
    Returns (normalized (18, 2) float64 with NaN where missing, NormalizationStatus); normalized is
    None unless the status is OK. Raises ValueError on wrong shapes.
    """
    xy = np.asarray(xy, dtype=np.float64)
    confidence = np.asarray(confidence, dtype=np.float64)
    if xy.shape != (NUM_KEYPOINTS, 2) or confidence.shape != (NUM_KEYPOINTS,):
        raise ValueError(f"expected keypoints (18, 2) and confidences (18,), got {xy.shape} and {confidence.shape}")
    missing = missing_mask(xy, confidence)
    if missing[NECK]:
        return None, NormalizationStatus.MISSING_NECK
    if missing[LEFT_HIP] or missing[RIGHT_HIP]:
        return None, NormalizationStatus.MISSING_HIP
    # Coordinates so large that the arithmetic overflows give a non-finite spine or result: degenerate.
    with np.errstate(over="ignore", invalid="ignore"):
        mid_hip = 0.5 * (xy[LEFT_HIP] + xy[RIGHT_HIP])
        spine = xy[NECK] - mid_hip
        length = float(np.hypot(*spine))
        if not (length > MIN_SPINE_PX and np.isfinite(length)):
            return None, NormalizationStatus.DEGENERATE_SPINE
        # The rotation taking the spine's direction u onto SPINE_DIRECTION d: R = [[c, -s], [s, c]] with
        # c = u.d and s = u x d; scaled by SPINE_LENGTH / length in the same matrix.
        u = spine / length
        d = SPINE_DIRECTION
        c, s = float(u @ d), float(u[0] * d[1] - u[1] * d[0])
        similarity = (SPINE_LENGTH / length) * np.array([[c, -s], [s, c]])
        normalized = (xy - (mid_hip + 0.5 * spine)) @ similarity.T + SPINE_CENTER
    if not np.all(np.isfinite(normalized[~missing])):
        return None, NormalizationStatus.DEGENERATE_SPINE
    normalized[missing] = np.nan
    return normalized, NormalizationStatus.OK

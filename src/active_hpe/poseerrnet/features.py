"""The network's input vector, shared by training and the ONNX runtime so both see the same layout.

features = [normalised x, y of the 18 keypoints (36, 0 where missing), their confidences (18, 0 where
missing), the camera's elevation in rad (1)] -> NUM_FEATURES = 55 float32 values.
"""

import numpy as np

from ..keypoints import KEYPOINT_NAMES, NUM_KEYPOINTS
from ..normalization import NormalizationStatus, normalize

NUM_FEATURES = 3 * NUM_KEYPOINTS + 1
COORDINATES = slice(0, 2 * NUM_KEYPOINTS)
CONFIDENCES = slice(2 * NUM_KEYPOINTS, 3 * NUM_KEYPOINTS)

# Each keypoint's mirror image: left <-> right, the nose and the neck stay.
MIRRORED_KEYPOINT = np.array([KEYPOINT_NAMES.index(name.replace("left", "@").replace("right", "left").replace("@", "right"))
                              for name in KEYPOINT_NAMES])


def features_from_normalized(normalized, confidence, elevation_rad):
    """(..., 55) float32 from normalised keypoints (..., 18, 2) (NaN where missing), confidences (..., 18)
    and elevations (...) in rad."""
    normalized = np.asarray(normalized, dtype=np.float64)
    confidence = np.asarray(confidence, dtype=np.float64)
    missing = ~np.all(np.isfinite(normalized), axis=-1) | ~(confidence > 0)
    coordinates = np.where(missing[..., None], 0.0, normalized)
    confidence = np.where(missing, 0.0, np.clip(confidence, 0.0, 1.0))
    elevation = np.asarray(elevation_rad, dtype=np.float64)[..., None]
    batch_shape = coordinates.shape[:-2]
    return np.concatenate([coordinates.reshape(batch_shape + (2 * NUM_KEYPOINTS,)), confidence, elevation],
                          axis=-1).astype(np.float32)


def skeleton_features(xy, confidence, elevation_rad):
    """Normalises one skeleton ((18, 2) px, (18,)) and builds its (55,) features.

    Returns (features or None, NormalizationStatus).
    """
    normalized, status = normalize(xy, confidence)
    if status is not NormalizationStatus.OK:
        return None, status
    return features_from_normalized(normalized, confidence, elevation_rad), status


def mirror_features(features):
    """Features (..., NUM_FEATURES) of the mirror-image skeletons (image x -> -x, left <-> right).

    The spine lies on x = 0 after normalisation, so mirroring commutes with it: this equals the
    features of the mirrored image's skeleton (a mirrored person seen from the mirrored view).
    """
    features = np.asarray(features, dtype=np.float32)
    coordinates = features[..., COORDINATES].reshape(features.shape[:-1] + (NUM_KEYPOINTS, 2))
    coordinates = coordinates[..., MIRRORED_KEYPOINT, :] * np.array([-1.0, 1.0], np.float32)
    mirrored = features.copy()
    mirrored[..., COORDINATES] = coordinates.reshape(features.shape[:-1] + (2 * NUM_KEYPOINTS,))
    mirrored[..., CONFIDENCES] = features[..., CONFIDENCES][..., MIRRORED_KEYPOINT]
    return mirrored


def mirror_maps(maps):
    """Camera-relative maps (..., A, E) of the mirrored scene: a counter-clockwise turn of k columns
    becomes a clockwise one, so column k takes column (-k) mod A."""
    return np.roll(np.flip(np.asarray(maps), axis=-2), 1, axis=-2)

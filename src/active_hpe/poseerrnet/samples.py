"""Training samples from a dataset of poses seen from every hemisphere view, and the split by pose.

One sample = (the skeleton seen from view (a0, e0), the elevation of e0) -> the pose's error map made
camera-relative to a0 (column 0 = the input camera's own column), as the dataset format prescribes.
Views whose skeleton cannot be normalised (no person, no spine) give no sample: the runtime returns
no map for them either.
"""

from dataclasses import dataclass

import numpy as np

from ..hemisphere import HemisphereGrid
from ..normalization import NormalizationStatus, normalize
from .features import NUM_FEATURES, features_from_normalized

SPLITS = ("train", "val", "test")


@dataclass(frozen=True)
class PoseSet:
    """The fields of a dataset (active_hpe.datagen.dataset) that PoseErrNet learns from."""
    grid: HemisphereGrid
    pose_id: np.ndarray      # (P,) int64, unique
    keypoints: np.ndarray    # (P, A, E, 18, 2) HPE output, px, NaN where missing
    confidence: np.ndarray   # (P, A, E, 18)
    errors: np.ndarray       # (P, A, E) absolute azimuth columns (0 = the person's front)

    def __post_init__(self):
        p = len(self.pose_id)
        a, e = self.grid.shape
        expected = {"keypoints": (p, a, e, 18, 2), "confidence": (p, a, e, 18), "errors": (p, a, e)}
        for name, shape in expected.items():
            if np.shape(getattr(self, name)) != shape:
                raise ValueError(f"PoseSet.{name} must have shape {shape}, got {np.shape(getattr(self, name))}")
        if len(np.unique(self.pose_id)) != p:
            raise ValueError("PoseSet.pose_id must be unique")

    @classmethod
    def from_dataset(cls, dataset):
        """From anything with the dataset format's fields as attributes (grid, pose_id, keypoints, ...)."""
        return cls(grid=dataset.grid, pose_id=np.asarray(dataset.pose_id), keypoints=np.asarray(dataset.keypoints),
                   confidence=np.asarray(dataset.confidence), errors=np.asarray(dataset.errors))

    def subset(self, pose_ids):
        keep = np.isin(self.pose_id, pose_ids)
        return PoseSet(self.grid, self.pose_id[keep], self.keypoints[keep], self.confidence[keep], self.errors[keep])


@dataclass(frozen=True)
class Samples:
    features: np.ndarray     # (N, NUM_FEATURES) float32
    targets: np.ndarray      # (N, A, E) float32, camera-relative
    pose_id: np.ndarray      # (N,) int64
    view: np.ndarray         # (N, 2) int: the input view (azimuth column a0, elevation row e0)

    def __len__(self):
        return len(self.pose_id)


def split_pose_ids(pose_ids, fractions=(0.8, 0.1, 0.1), seed=0):
    """Splits unique pose ids at random (seeded) into {"train", "val", "test"}: every view of a pose
    stays in one split, so validation and test poses are never seen in training."""
    fractions = np.asarray(fractions, dtype=np.float64)
    if fractions.shape != (3,) or np.any(fractions < 0) or not np.isclose(fractions.sum(), 1.0):
        raise ValueError(f"split fractions must be 3 non-negative numbers summing to 1, got {fractions.tolist()}")
    ids = np.random.default_rng(seed).permutation(np.unique(np.asarray(pose_ids)))
    n_train = int(round(fractions[0] * len(ids)))
    n_val = int(round(fractions[1] * len(ids)))
    return {"train": np.sort(ids[:n_train]), "val": np.sort(ids[n_train:n_train + n_val]),
            "test": np.sort(ids[n_train + n_val:])}


def build_samples(pose_set):
    """All normalisable (pose, view) samples of a PoseSet."""
    grid = pose_set.grid
    num_azimuth, num_elevation = grid.shape
    features, targets, pose_ids, views = [], [], [], []
    for p, pose_id in enumerate(pose_set.pose_id):
        for a0 in range(num_azimuth):
            relative_errors = grid.camera_relative(pose_set.errors[p], a0)
            for e0 in range(num_elevation):
                normalized, status = normalize(pose_set.keypoints[p, a0, e0], pose_set.confidence[p, a0, e0])
                if status is not NormalizationStatus.OK:
                    continue
                features.append(features_from_normalized(normalized, pose_set.confidence[p, a0, e0],
                                                         grid.elevations[e0]))
                targets.append(relative_errors)
                pose_ids.append(pose_id)
                views.append((a0, e0))
    if not features:
        return Samples(np.zeros((0, NUM_FEATURES), np.float32), np.zeros((0,) + grid.shape, np.float32),
                       np.zeros(0, np.int64), np.zeros((0, 2), int))
    return Samples(np.stack(features), np.stack(targets).astype(np.float32), np.asarray(pose_ids, np.int64),
                   np.asarray(views, int))

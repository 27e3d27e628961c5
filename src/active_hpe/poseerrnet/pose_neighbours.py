"""How much of the per-view target the pose itself explains: a predictor that is given the TRUE 3-D
skeleton of the person (which no field has in flight) and answers with the mean absolute error map of
the k reference poses whose skeletons are nearest. If even it is no better than the mean map, the
target is not a function of the pose at the reference set's density, and no skeleton-input field can
be either; the model card reports it beside the field.

Skeletons are compared in the human frame (x facing, z up), centred on the hips and scaled by the
spine (hip centre to neck), so that body size does not count as pose.
"""

from dataclasses import dataclass

import numpy as np

from ..keypoints import LEFT_HIP, NECK, RIGHT_HIP
from .samples import view_targets


def pose_descriptor(keypoints_3d):
    """(P, 18, 3) human-frame skeletons -> (P, 54) hip-centred, spine-scaled descriptors."""
    skeletons = np.asarray(keypoints_3d, dtype=np.float64)
    if skeletons.ndim != 3 or skeletons.shape[1:] != (18, 3):
        raise ValueError(f"expected (P, 18, 3) skeletons, got {skeletons.shape}")
    hips = 0.5 * (skeletons[:, LEFT_HIP] + skeletons[:, RIGHT_HIP])
    spine = np.linalg.norm(skeletons[:, NECK] - hips, axis=1)
    if np.any(~(spine > 1e-6)):
        raise ValueError("a skeleton has no spine (neck at the hips, or NaN)")
    return ((skeletons - hips[:, None]) / spine[:, None, None]).reshape(len(skeletons), -1)


def absolute_target_maps(pose_set):
    """(P, A, E) expected error of every view of each pose over all its renders (absolute columns)."""
    missed = pose_set.missed
    return np.stack([view_targets(pose_set.errors[p], missed[p], exclude=-1)[0] for p in range(len(pose_set.pose_id))])


@dataclass(frozen=True)
class PoseNeighbourBaseline:
    descriptors: np.ndarray   # (P, 54) of the reference poses
    maps: np.ndarray          # (P, A, E) their absolute target maps
    neighbours: int

    @classmethod
    def from_reference(cls, keypoints_3d, maps, neighbours=10):
        maps = np.asarray(maps, dtype=np.float64)
        if not 1 <= neighbours <= len(maps):
            raise ValueError(f"neighbours must be in [1, {len(maps)}] (the reference poses), got {neighbours}")
        if len(keypoints_3d) != len(maps):
            raise ValueError(f"{len(keypoints_3d)} reference skeletons for {len(maps)} maps")
        return cls(pose_descriptor(keypoints_3d), maps, neighbours)

    def predict(self, keypoints_3d):
        """(Q, A, E) absolute maps for (Q, 18, 3) query skeletons: the mean of the nearest references'."""
        query = pose_descriptor(keypoints_3d)
        distances = ((query[:, None, :] - self.descriptors[None]) ** 2).sum(axis=-1)
        nearest = np.argpartition(distances, self.neighbours - 1, axis=1)[:, :self.neighbours]
        return np.nanmean(self.maps[nearest], axis=1)


def camera_relative_predictions(absolute_maps, samples, pose_ids, grid):
    """(N, A, E) the per-pose absolute maps (rows in the order of pose_ids) as each sample's camera sees them."""
    row = {int(pose_id): i for i, pose_id in enumerate(pose_ids)}
    return np.stack([grid.camera_relative(absolute_maps[row[int(pose_id)]], a0)
                     for pose_id, a0 in zip(samples.pose_id, samples.view[:, 0])])

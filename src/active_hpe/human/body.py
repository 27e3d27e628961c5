"""The person's body: rest shapes of the Anny (MakeHuman) mesh, forward kinematics and linear blend skinning.

Assets come from models/body/anny_bodies.npz (scripts/export_body_assets, models/README.md); no torch.
Everything is in the `human` frame: metres, z up, x the facing direction, y the person's left, the
origin on the ground under the pelvis.

A pose maps bone names to local rotations. A bone's local rotation is expressed in the axes of the
rest pose (the human frame), applied about the bone's head and carried by its descendants, so a pose
is independent of bone rolls: the global rotation of a bone is the product of the local rotations
from the root down to it.
"""

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from ..keypoints import NUM_COCO, with_neck

ASSETS_NAME = Path("models") / "body" / "anny_bodies.npz"


def default_assets_path():
    """The body assets: $ACTIVE_HPE_BODY_ASSETS, else the source tree's models/, else the installed package's."""
    override = os.environ.get("ACTIVE_HPE_BODY_ASSETS")
    if override:
        return Path(override)
    source_tree = Path(__file__).resolve().parents[3] / ASSETS_NAME
    if source_tree.exists():
        return source_tree
    import rospkg  # only an installed package needs ROS's package lookup
    return Path(rospkg.RosPack().get_path("active_hpe")) / ASSETS_NAME


@dataclass(frozen=True)
class PosedBody:
    vertices: np.ndarray        # (V, 3) human frame
    keypoints: np.ndarray       # (18, 3) COCO-17 + neck, human frame
    bone_heads: np.ndarray      # (B, 3) posed bone heads
    bone_rotations: np.ndarray  # (B, 3, 3) global rotations (rest -> posed)


class BodyModel:
    """Several adult body shapes sharing one mesh topology, rig and skinning."""

    def __init__(self, assets_path):
        with np.load(assets_path) as data:
            self.shape_names = tuple(str(s) for s in data["shape_names"])
            self.shape_gender = data["shape_gender"].astype(np.float64)
            self.faces = data["faces"].astype(np.int32)
            self._rest_vertices = data["rest_vertices"].astype(np.float64)
            self.bone_names = tuple(str(b) for b in data["bone_names"])
            self.bone_parents = data["bone_parents"].astype(int)
            self._bone_heads = data["bone_heads"].astype(np.float64)
            self._bone_tails = data["bone_tails"].astype(np.float64)
            self.skin_bones = data["skin_bones"].astype(np.intp)
            self.skin_weights = data["skin_weights"].astype(np.float64)
            self._keypoint_vertices = data["keypoint_vertices"].astype(np.intp)
            self._keypoint_weights = data["keypoint_weights"].astype(np.float64)
            self.is_eye = data["is_eye"].astype(bool)
        self.bone_index = {name: i for i, name in enumerate(self.bone_names)}
        if any(p >= i for i, p in enumerate(self.bone_parents)):
            raise ValueError(f"{assets_path}: bones must be listed parents first")

    @property
    def num_shapes(self):
        return len(self.shape_names)

    @property
    def num_vertices(self):
        return self._rest_vertices.shape[1]

    def check_shape(self, shape):
        if not 0 <= int(shape) < self.num_shapes:
            raise ValueError(f"body shape {shape} is not in 0..{self.num_shapes - 1}")
        return int(shape)

    def rest_vertices(self, shape):
        return self._rest_vertices[self.check_shape(shape)]

    def rest_bone_heads(self, shape):
        return self._bone_heads[self.check_shape(shape)]

    def rest_bone_tails(self, shape):
        return self._bone_tails[self.check_shape(shape)]

    def regress_keypoints(self, vertices):
        """COCO-17 (Anny's regressor, a fixed blend of mesh vertices) plus the neck, (18, 3)."""
        coco = np.einsum("kn,knd->kd", self._keypoint_weights, vertices[self._keypoint_vertices])
        keypoints, _ = with_neck(coco, np.ones(NUM_COCO))
        return keypoints

    def local_rotation_matrices(self, pose):
        """(B, 3, 3) local rotations from a pose {bone name: Rotation or (x, y, z, w) quaternion}."""
        local = np.tile(np.eye(3), (len(self.bone_names), 1, 1))
        for name, rotation in pose.items():
            if name not in self.bone_index:
                raise ValueError(f"unknown bone {name!r}")
            if not isinstance(rotation, Rotation):
                rotation = Rotation.from_quat(np.asarray(rotation, dtype=np.float64))
            local[self.bone_index[name]] = rotation.as_matrix()
        return local

    def forward_kinematics(self, shape, local):
        """Global rotations (B, 3, 3) and posed heads (B, 3) of local rotations (B, 3, 3)."""
        heads = self.rest_bone_heads(shape)
        rotations = np.empty_like(local)
        posed_heads = np.empty_like(heads)
        for bone, parent in enumerate(self.bone_parents):
            if parent < 0:
                rotations[bone] = local[bone]
                posed_heads[bone] = heads[bone]
            else:
                rotations[bone] = rotations[parent] @ local[bone]
                posed_heads[bone] = posed_heads[parent] + rotations[parent] @ (heads[bone] - heads[parent])
        return rotations, posed_heads

    def pose(self, shape, pose, grounded=True):
        """Poses a body shape by linear blend skinning.

        grounded: shift the body vertically so that its lowest vertex touches z = 0 (the person stands
        on the ground whatever the legs do; x and y stay under the pelvis).
        """
        rotations, posed_heads = self.forward_kinematics(shape, self.local_rotation_matrices(pose))
        rest = self.rest_vertices(shape)
        # Per bone: x -> R (x - head) + posed_head, as a 3x4 affine map, blended per vertex.
        offsets = posed_heads - np.einsum("bij,bj->bi", rotations, self.rest_bone_heads(shape))
        affine = np.concatenate([rotations, offsets[:, :, None]], axis=2)
        blended = np.einsum("vk,vkij->vij", self.skin_weights, affine[self.skin_bones])
        vertices = np.einsum("vij,vj->vi", blended[:, :, :3], rest) + blended[:, :, 3]
        if grounded:
            lift = -vertices[:, 2].min()
            vertices[:, 2] += lift
            posed_heads = posed_heads + [0.0, 0.0, lift]
        return PosedBody(vertices=vertices, keypoints=self.regress_keypoints(vertices),
                         bone_heads=posed_heads, bone_rotations=rotations)


@lru_cache(maxsize=None)
def default_body_model():
    """The body library of the project, loaded once per process."""
    return BodyModel(default_assets_path())

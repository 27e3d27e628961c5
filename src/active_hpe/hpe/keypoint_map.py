"""Keypoint mapping tables: which keypoint of an estimator's own layout is which project keypoint
(COCO-17 + neck). Tables live in config/keypoint_maps/<name>.yaml, one per estimator layout."""

import os
from dataclasses import dataclass

import numpy as np
import yaml

from ..keypoints import INDEX, NECK, NUM_COCO, NUM_KEYPOINTS, with_neck

KEYPOINT_MAPS_DIR = "config/keypoint_maps"


@dataclass(frozen=True)
class KeypointMap:
    """name; num_source_keypoints K; source_to_target {source index: project keypoint index}.

    A project keypoint no source maps to stays missing, except the neck, which is the mid-shoulder
    (keypoints.with_neck) unless the source layout has one of its own.
    """
    name: str
    num_source_keypoints: int
    source_to_target: dict

    def __post_init__(self):
        if not (isinstance(self.num_source_keypoints, int) and self.num_source_keypoints > 0):
            raise ValueError(f"keypoint map {self.name!r}: num_source_keypoints must be a positive integer, "
                             f"got {self.num_source_keypoints!r}")
        targets = list(self.source_to_target.values())
        for source, target in self.source_to_target.items():
            if not (isinstance(source, int) and 0 <= source < self.num_source_keypoints):
                raise ValueError(f"keypoint map {self.name!r}: source index {source!r} is not in "
                                 f"[0, {self.num_source_keypoints})")
            if not (isinstance(target, int) and 0 <= target < NUM_KEYPOINTS):
                raise ValueError(f"keypoint map {self.name!r}: target {target!r} is not a project keypoint")
            if targets.count(target) > 1:
                raise ValueError(f"keypoint map {self.name!r}: keypoint {target} is mapped more than once")

    @classmethod
    def from_dict(cls, table):
        """From the YAML layout {name, num_source_keypoints, keypoints: {source index: keypoint name}}."""
        name = table.get("name", "")
        unknown = sorted(set(table) - {"name", "num_source_keypoints", "keypoints"})
        if unknown:
            raise ValueError(f"keypoint map {name!r}: unknown key(s) {unknown}")
        mapping = {}
        for source, keypoint in (table.get("keypoints") or {}).items():
            if keypoint not in INDEX:
                raise ValueError(f"keypoint map {name!r}: {keypoint!r} (source {source}) is not one of {sorted(INDEX)}")
            mapping[source] = INDEX[keypoint]
        return cls(name=name, num_source_keypoints=table.get("num_source_keypoints"), source_to_target=mapping)

    @classmethod
    def from_yaml(cls, path):
        with open(path) as stream:
            return cls.from_dict(yaml.safe_load(stream) or {})

    @property
    def sources(self):
        """(M,) source indices, in the order of targets."""
        return np.array(list(self.source_to_target.keys()), dtype=np.int64)

    @property
    def targets(self):
        """(M,) project keypoint indices."""
        return np.array(list(self.source_to_target.values()), dtype=np.int64)

    def coco_sources(self):
        """(17,) the source index of every COCO-17 keypoint, -1 where the layout lacks it."""
        lookup = np.full(NUM_COCO, -1, dtype=np.int64)
        for source, target in self.source_to_target.items():
            if target < NUM_COCO:
                lookup[target] = source
        return lookup

    def apply(self, source_xy, source_confidence):
        """(K, 2) pixels and (K,) confidences in the source layout -> ((18, 2) NaN where missing, (18,))."""
        source_xy = np.asarray(source_xy, dtype=np.float64)
        source_confidence = np.asarray(source_confidence, dtype=np.float64)
        k = self.num_source_keypoints
        if source_xy.shape != (k, 2) or source_confidence.shape != (k,):
            raise ValueError(f"keypoint map {self.name!r} expects ({k}, 2) keypoints and ({k},) confidences, "
                             f"got {source_xy.shape} and {source_confidence.shape}")
        xy = np.full((NUM_KEYPOINTS, 2), np.nan)
        confidence = np.zeros(NUM_KEYPOINTS)
        xy[self.targets], confidence[self.targets] = source_xy[self.sources], source_confidence[self.sources]
        missing = ~(confidence > 0) | ~np.all(np.isfinite(xy), axis=1)
        xy[missing], confidence[missing] = np.nan, 0.0
        if NECK in self.source_to_target.values():
            return xy, confidence
        return with_neck(xy[:NUM_COCO], confidence[:NUM_COCO])


def keypoint_map_path(name_or_path):
    """A mapping table's file: an existing path as given, else config/keypoint_maps/<name>.yaml of the
    package (source tree, $ACTIVE_HPE_ROOT, or the installed share directory)."""
    if os.path.isfile(name_or_path):
        return name_or_path
    roots = [os.environ.get("ACTIVE_HPE_ROOT", ""),
             os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")]
    try:
        import rospkg
        roots.append(rospkg.RosPack().get_path("active_hpe"))
    except Exception:  # noqa: BLE001 -- no ROS environment: the source tree is enough
        pass
    for root in roots:
        candidate = os.path.join(root, KEYPOINT_MAPS_DIR, f"{name_or_path}.yaml")
        if root and os.path.isfile(candidate):
            return candidate
    raise FileNotFoundError(f"no keypoint map {name_or_path!r} (a file, or a name in {KEYPOINT_MAPS_DIR}/)")


def load_keypoint_map(name_or_path):
    return KeypointMap.from_yaml(keypoint_map_path(name_or_path))


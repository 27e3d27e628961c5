"""The HPE backend interface the perception pipeline runs, and the factory that picks one by name.

A backend has `name` (Keypoints2D.source), `keypoint_map` (its own layout -> COCO-17 + neck, from
config/keypoint_maps/), `estimate(rgb uint8 (H, W, 3)) -> (xy (18, 2) px NaN where missing,
confidence (18,) in [0, 1])` and `close()`.
"""

from typing import Protocol

import numpy as np

from .keypoint_map import KeypointMap, load_keypoint_map
from .onnx_backend import OnnxBackendConfig, OnnxKeypointBackend


class HpeBackend(Protocol):
    name: str
    keypoint_map: KeypointMap

    def estimate(self, rgb: np.ndarray): ...

    def close(self): ...


class BlazePoseBackend:
    """mediapipe's BlazePose (model_complexity=1), in video (tracking) mode unless static_image_mode."""

    name = "blazepose"

    def __init__(self, static_image_mode=False, min_detection_confidence=0.5, min_tracking_confidence=0.5,
                 min_visibility=0.0):
        from .blazepose import BlazePoseEstimator  # imports mediapipe: only when this backend is chosen

        self.keypoint_map = load_keypoint_map("blazepose")
        self._estimator = BlazePoseEstimator(static_image_mode=static_image_mode,
                                             min_detection_confidence=min_detection_confidence,
                                             min_tracking_confidence=min_tracking_confidence,
                                             min_visibility=min_visibility)

    def estimate(self, rgb):
        return self._estimator.estimate(rgb)

    def close(self):
        self._estimator.close()


def _onnx_backend(**params):
    return OnnxKeypointBackend(OnnxBackendConfig(**params))


BACKENDS = {"blazepose": BlazePoseBackend, "onnx": _onnx_backend}


def make_backend(name, **params):
    """The backend `name` ("blazepose" or "onnx") built with its own parameters (ValueError / TypeError
    naming what is wrong)."""
    if name not in BACKENDS:
        raise ValueError(f"unknown HPE backend {name!r}; known: {sorted(BACKENDS)}")
    return BACKENDS[name](**params)

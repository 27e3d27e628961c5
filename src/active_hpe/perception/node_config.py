"""The HPE node's parameters (config/hpe.yaml) -> the backend's parameters and the pipeline's Config.

Every key is a private parameter of hpe_node; an unknown key or a value of the wrong type or range is a
ValueError naming the parameter, so the node stops at start instead of running misconfigured.
"""

import os
from dataclasses import dataclass, field

import numpy as np

from ..hpe.backends import BACKENDS
from ..params import dataclass_from_params
from .pipeline import PipelineConfig


@dataclass
class HpeNodeConfig:
    model_path: str = ""                  # PoseErrNet .onnx (models/poseerrnet.onnx)
    backend: str = "blazepose"            # "blazepose" or "onnx"
    blazepose: dict = field(default_factory=dict)   # BlazePoseBackend keyword arguments
    onnx: dict = field(default_factory=dict)        # OnnxBackendConfig fields
    world_frame: str = "world"
    max_image_age: float = 0.2            # s of sim time: an older image is dropped, never queued
    tf_timeout: float = 0.05              # s of sim time to wait for the camera pose at the image stamp
    use_human_state: bool = True          # the subject's position from /human/state when fresh
    human_state_timeout: float = 0.5      # s: an older HumanState than the image is not used
    smoothing_window: float = 0.3         # PipelineConfig
    smoothing_max_frames: int = 5
    ground_z: float = 0.0
    ankle_height: float = 0.09
    pelvis_height: float = 0.95
    diagnostics_period: float = 1.0       # s of sim time between diagnostics messages
    diagnostics_window: int = 100         # frames in the latency statistics
    min_rate: float = 10.0                # Hz below which the diagnostics warn

    def validate(self):
        def need(condition, name, requirement):
            if not condition:
                raise ValueError(f"parameter {name} {requirement}, got {getattr(self, name)!r}")

        need(os.path.isfile(self.model_path), "model_path", "must name a PoseErrNet .onnx file")
        need(self.backend in BACKENDS, "backend", f"must be one of {sorted(BACKENDS)}")
        for name in ("max_image_age", "tf_timeout", "human_state_timeout", "diagnostics_period"):
            need(np.isfinite(getattr(self, name)) and getattr(self, name) > 0, name, "must be > 0")
        need(self.min_rate >= 0, "min_rate", "must be >= 0")
        need(self.diagnostics_window >= 2, "diagnostics_window", "must be >= 2")
        need(bool(self.world_frame), "world_frame", "must not be empty")
        try:
            self.pipeline_config()
        except ValueError as error:
            raise ValueError(f"parameter {str(error).replace('PipelineConfig.', '')}") from None
        return self

    def pipeline_config(self):
        return PipelineConfig(smoothing_window=self.smoothing_window, smoothing_max_frames=self.smoothing_max_frames,
                              ground_z=self.ground_z, ankle_height=self.ankle_height,
                              pelvis_height=self.pelvis_height).validate()

    def backend_params(self):
        """Keyword arguments of the chosen backend (its own sub-dictionary of parameters)."""
        return dict(getattr(self, self.backend))

    @classmethod
    def from_params(cls, params):
        """From the node's private parameters {name: value}; ValueError naming a bad one."""
        return dataclass_from_params(cls, params).validate()

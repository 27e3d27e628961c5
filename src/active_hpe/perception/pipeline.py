"""One colour image -> keypoints and the camera-relative perception field (the HPE node's logic).

HPE backend -> spine normalisation -> PoseErrNet (onnxruntime) -> smoothing -> best cells, each stage
timed. The camera pose (tf at the image stamp) gives PoseErrNet's elevation input and, with the
subject's position, the bearing that anchors azimuth 0 of the field.
"""

import time
from dataclasses import dataclass, field

import numpy as np

from ..normalization import NormalizationStatus, normalize
from ..poseerrnet.features import features_from_normalized
from .field import FieldSmoother, best_two_cells
from .geometry import camera_bearing, camera_elevation, subject_root_from_image

NO_PERSON = "no_person"
NO_SUBJECT_POSITION = "no_subject_position"   # the subject's root is neither given nor on the image's ground
OK = NormalizationStatus.OK.value


@dataclass
class PipelineConfig:
    smoothing_window: float = 0.3      # s of sim time over which fields are averaged; 0 = no smoothing
    smoothing_max_frames: int = 5      # at most this many fields in the average
    ground_z: float = 0.0              # m, height of the ground the subject stands on
    ankle_height: float = 0.09         # m above the ground of the ankle keypoints (the body model's)
    pelvis_height: float = 0.95        # m, for the subject's position when the ankles are not seen

    def validate(self):
        if not self.smoothing_window >= 0:
            raise ValueError(f"PipelineConfig.smoothing_window must be >= 0, got {self.smoothing_window}")
        if not (isinstance(self.smoothing_max_frames, int) and self.smoothing_max_frames >= 1):
            raise ValueError(f"PipelineConfig.smoothing_max_frames must be an integer >= 1, got "
                             f"{self.smoothing_max_frames!r}")
        if not np.isfinite(self.ground_z):
            raise ValueError(f"PipelineConfig.ground_z must be finite, got {self.ground_z}")
        for name in ("ankle_height", "pelvis_height"):
            if not getattr(self, name) > 0:
                raise ValueError(f"PipelineConfig.{name} must be > 0, got {getattr(self, name)}")
        return self


@dataclass
class FrameResult:
    xy: np.ndarray                       # (18, 2) px, NaN where missing
    confidence: np.ndarray               # (18,)
    status: str                          # OK, NO_PERSON, NO_SUBJECT_POSITION or a NormalizationStatus value
    timings: dict = field(default_factory=dict)   # stage -> seconds (wall clock)
    errors: np.ndarray = None            # (A, E) smoothed camera-relative field, None unless valid
    elevation: float = float("nan")      # rad, PoseErrNet's input
    subject_position: np.ndarray = None  # (3,) world
    best_cell: int = -1
    second_best_cell: int = -1

    @property
    def valid(self):
        return self.status == OK

    @property
    def person_detected(self):
        return bool(np.any(self.confidence > 0))


class PerceptionPipeline:
    """process(rgb, camera, T_world_camera, stamp, subject_position=None) -> FrameResult.

    backend: an hpe.backends.HpeBackend; runtime: a poseerrnet.PoseErrNetRuntime (its grid is the
    field's). subject_position (3,) in world, when known (the simulator), else found in the image.
    """

    def __init__(self, backend, runtime, config=None):
        self.backend = backend
        self.runtime = runtime
        self.grid = runtime.grid
        self.config = (config or PipelineConfig()).validate()
        self.smoother = FieldSmoother(self.config.smoothing_window, self.config.smoothing_max_frames,
                                      self.grid.num_azimuth)

    def process(self, rgb, camera, T_world_camera, stamp, subject_position=None):
        start = time.perf_counter()
        xy, confidence = self.backend.estimate(rgb)
        timings = {"hpe": time.perf_counter() - start}
        result = self._field(xy, confidence, camera, T_world_camera, stamp, subject_position, timings)
        timings["total"] = time.perf_counter() - start
        return result

    def _field(self, xy, confidence, camera, T_world_camera, stamp, subject_position, timings):
        if not np.any(confidence > 0):
            return FrameResult(xy, confidence, NO_PERSON, timings)
        start = time.perf_counter()
        normalized, status = normalize(xy, confidence)
        if status is not NormalizationStatus.OK:
            timings["normalization"] = time.perf_counter() - start
            return FrameResult(xy, confidence, status.value, timings)
        # Normalisation succeeded, so both hips exist and the elevation is defined.
        elevation = camera_elevation(camera, T_world_camera, xy, confidence)
        features = features_from_normalized(normalized, confidence, elevation)
        timings["normalization"] = time.perf_counter() - start
        start = time.perf_counter()
        raw = self.runtime.predict_features(features[None])[0]
        timings["network"] = time.perf_counter() - start
        if subject_position is None:
            subject_position = subject_root_from_image(camera, T_world_camera, xy, confidence,
                                                       self.config.ground_z, self.config.ankle_height,
                                                       self.config.pelvis_height)
        if subject_position is None:
            return FrameResult(xy, confidence, NO_SUBJECT_POSITION, timings, elevation=elevation)
        subject_position = np.asarray(subject_position, dtype=np.float64)
        bearing = camera_bearing(np.asarray(T_world_camera)[:3, 3], subject_position)
        errors = self.smoother.add(stamp, raw, bearing).astype(np.float32)
        best, second = best_two_cells(errors)
        return FrameResult(xy, confidence, OK, timings, errors, elevation, subject_position, best, second)

"""What a D435-like depth sensor makes of the renderer's exact depth: range limits, noise, encoding."""

from dataclasses import dataclass

import numpy as np

DEPTH_ENCODINGS = ("32FC1", "16UC1")
MAX_16UC1_METRES = 65.535   # uint16 millimetres


@dataclass
class DepthSensorConfig:
    min_range: float = 0.2          # m: closer surfaces give no return (the D435's minimum Z at 640x480)
    max_range: float = 10.0         # m: farther surfaces give no return
    noise: bool = False
    # Stereo depth error grows with depth squared: sigma(z) = noise_coefficient * z^2. The D435's
    # 0.08 px sub-pixel disparity error, 50 mm baseline and 385 px focal length give 0.08 / (0.05 * 385).
    noise_coefficient: float = 0.0042   # 1/m
    seed: int = 0

    def validate(self):
        if not 0 <= self.min_range < self.max_range or not np.isfinite(self.max_range):
            raise ValueError(f"depth_min_range / depth_max_range: need 0 <= min < max < inf, got "
                             f"{self.min_range} / {self.max_range}")
        if not 0 <= self.noise_coefficient < 1:
            raise ValueError(f"depth_noise_coefficient must be in [0, 1), got {self.noise_coefficient}")


class DepthSensor:
    """Turns exact metric depth (0 = no return) into a measurement; seeded, so runs repeat."""

    def __init__(self, config):
        config.validate()
        self.config = config
        self._rng = np.random.default_rng(config.seed)

    def measure(self, depth):
        """(H, W) float32 metres, 0 = no return; noise (if on) is drawn per pixel."""
        depth = np.asarray(depth, dtype=np.float32)
        measured = depth.copy()
        if self.config.noise:
            sigma = self.config.noise_coefficient * depth * depth
            measured += (sigma * self._rng.standard_normal(depth.shape)).astype(np.float32)
        valid = (depth > 0) & (measured >= self.config.min_range) & (measured <= self.config.max_range)
        measured[~valid] = 0.0
        return measured


def encode_depth(depth_m, encoding):
    """32FC1: float32 metres; 16UC1: uint16 millimetres (rounded; beyond 65.535 m: no return). 0 = no return."""
    if encoding == "32FC1":
        return np.asarray(depth_m, dtype=np.float32)
    if encoding == "16UC1":
        millimetres = np.rint(np.asarray(depth_m, dtype=np.float64) * 1000.0)
        millimetres[(millimetres < 0) | (millimetres > 65535)] = 0
        return millimetres.astype(np.uint16)
    raise ValueError(f"depth_encoding must be one of {DEPTH_ENCODINGS}, got {encoding!r}")

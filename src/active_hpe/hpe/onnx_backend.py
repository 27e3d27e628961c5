"""A generic top-down ONNX keypoint model (e.g. an RTMPose or TRT-Pose export) behind the HPE interface.

The model takes one (1, 3, H, W) float32 image and returns either heatmaps (1, K, h, w) (HRNet, ViTPose,
trt_pose's first output) or SimCC vectors (1, K, Wx) and (1, K, Hy) (RTMPose). With no person detector
in the loop, the crop is the box around the previous frame's skeleton (tracking, as BlazePose does in
video mode), or the whole image when there is none.
"""

import os
from dataclasses import dataclass, field

import cv2
import numpy as np

from ..keypoints import missing_mask
from .keypoint_map import load_keypoint_map

OUTPUT_FORMATS = ("heatmap", "simcc")


@dataclass
class OnnxBackendConfig:
    model_path: str = ""
    keypoint_map: str = "coco17"                   # a name in config/keypoint_maps/ or a file
    output_format: str = "simcc"                   # "heatmap" or "simcc"
    simcc_split_ratio: float = 2.0                 # SimCC bins per input pixel (RTMPose: 2)
    input_mean: list = field(default_factory=lambda: [123.675, 116.28, 103.53])   # RGB, 0..255 (ImageNet)
    input_std: list = field(default_factory=lambda: [58.395, 57.12, 57.375])
    min_confidence: float = 0.3                    # below: the keypoint counts as missing
    track: bool = True                             # crop around the previous skeleton
    box_padding: float = 1.4                       # crop = keypoint box x this (keypoint boxes are tight)
    num_threads: int = 1                           # onnxruntime threads: the machine has 2 cores for everyone

    def validate(self):
        if not os.path.isfile(self.model_path):
            raise ValueError(f"OnnxBackendConfig.model_path: no such file {self.model_path!r}")
        if self.output_format not in OUTPUT_FORMATS:
            raise ValueError(f"OnnxBackendConfig.output_format must be one of {OUTPUT_FORMATS}, got {self.output_format!r}")
        if not self.simcc_split_ratio > 0:
            raise ValueError(f"OnnxBackendConfig.simcc_split_ratio must be > 0, got {self.simcc_split_ratio}")
        if len(self.input_mean) != 3 or len(self.input_std) != 3 or not all(s > 0 for s in self.input_std):
            raise ValueError(f"OnnxBackendConfig.input_mean / input_std must be 3 values (std > 0), got "
                             f"{self.input_mean} / {self.input_std}")
        if not 0.0 <= self.min_confidence <= 1.0:
            raise ValueError(f"OnnxBackendConfig.min_confidence must be in [0, 1], got {self.min_confidence}")
        if not self.box_padding >= 1.0:
            raise ValueError(f"OnnxBackendConfig.box_padding must be >= 1, got {self.box_padding}")
        if not (isinstance(self.num_threads, int) and self.num_threads >= 1):
            raise ValueError(f"OnnxBackendConfig.num_threads must be an integer >= 1, got {self.num_threads!r}")
        return self


def crop_transform(box, input_size):
    """2x3 affine from image pixels to model-input pixels (pixel centres at integers) for a crop box
    (centre x, centre y, width, height) grown to the input's aspect ratio, so nothing is distorted."""
    cx, cy, w, h = box
    input_w, input_h = input_size
    scale = min(input_w / w, input_h / h)
    # Maps the box centre onto the input centre; a pure scale keeps the aspect ratio (letterbox).
    return np.array([[scale, 0.0, (input_w - 1) / 2 - scale * cx], [0.0, scale, (input_h - 1) / 2 - scale * cy]])


def decode_heatmaps(heatmaps, input_size):
    """(K, h, w) heatmaps -> ((K, 2) input pixels, (K,) peak values), with the quarter-pixel shift
    towards the higher neighbour that heatmap decoders use to beat the grid's resolution."""
    k, h, w = heatmaps.shape
    flat = heatmaps.reshape(k, -1)
    peak = np.argmax(flat, axis=1)
    rows, cols = np.divmod(peak, w)
    values = flat[np.arange(k), peak]
    x, y = cols.astype(np.float64), rows.astype(np.float64)
    inner_x = (cols > 0) & (cols < w - 1)
    inner_y = (rows > 0) & (rows < h - 1)
    idx = np.arange(k)
    x[inner_x] += 0.25 * np.sign(heatmaps[idx[inner_x], rows[inner_x], cols[inner_x] + 1]
                                 - heatmaps[idx[inner_x], rows[inner_x], cols[inner_x] - 1])
    y[inner_y] += 0.25 * np.sign(heatmaps[idx[inner_y], rows[inner_y] + 1, cols[inner_y]]
                                 - heatmaps[idx[inner_y], rows[inner_y] - 1, cols[inner_y]])
    input_w, input_h = input_size
    xy = np.column_stack([(x + 0.5) * input_w / w - 0.5, (y + 0.5) * input_h / h - 0.5])
    return xy, values.astype(np.float64)


def decode_simcc(simcc_x, simcc_y, split_ratio):
    """(K, Wx), (K, Hy) SimCC vectors -> ((K, 2) input pixels, (K,) the smaller of the two peaks)."""
    x = np.argmax(simcc_x, axis=1)
    y = np.argmax(simcc_y, axis=1)
    k = np.arange(simcc_x.shape[0])
    values = np.minimum(simcc_x[k, x], simcc_y[k, y])
    return np.column_stack([x, y]).astype(np.float64) / split_ratio, values.astype(np.float64)


def keypoint_box(xy, confidence, padding):
    """(centre x, centre y, width, height) around the detected keypoints, padded; None if fewer than 2."""
    found = ~missing_mask(xy, confidence)
    if np.count_nonzero(found) < 2:
        return None
    lo, hi = xy[found].min(axis=0), xy[found].max(axis=0)
    centre, size = 0.5 * (lo + hi), np.maximum(hi - lo, 1.0) * padding
    return centre[0], centre[1], size[0], size[1]


class OnnxKeypointBackend:
    """estimate(rgb) -> (xy (18, 2) NaN where missing, confidence (18,)); the layout per keypoint_map."""

    def __init__(self, config):
        import onnxruntime  # here: BlazePose users need not have it

        self.config = config.validate()
        self.keypoint_map = load_keypoint_map(config.keypoint_map)
        self.name = f"onnx:{os.path.splitext(os.path.basename(config.model_path))[0]}"
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = config.num_threads
        self._session = onnxruntime.InferenceSession(config.model_path, options, providers=["CPUExecutionProvider"])
        model_input = self._session.get_inputs()[0]
        shape = model_input.shape
        if len(shape) != 4 or not all(isinstance(n, int) for n in shape[1:]) or shape[1] != 3:
            raise ValueError(f"{config.model_path}: expected a static (N, 3, H, W) input, got {shape}")
        self._input_name = model_input.name
        self.input_size = (shape[3], shape[2])
        num_outputs = len(self._session.get_outputs())
        if config.output_format == "simcc" and num_outputs < 2:
            raise ValueError(f"{config.model_path}: a SimCC model has two outputs (x, y), this one has {num_outputs}")
        self._mean = np.asarray(config.input_mean, dtype=np.float32)
        self._inv_std = 1.0 / np.asarray(config.input_std, dtype=np.float32)
        self._previous_box = None

    def estimate(self, rgb):
        rgb = np.asarray(rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ValueError(f"expected an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
        height, width = rgb.shape[:2]
        box = self._previous_box if self.config.track and self._previous_box else \
            ((width - 1) / 2, (height - 1) / 2, float(width), float(height))
        M = crop_transform(box, self.input_size)
        crop = cv2.warpAffine(rgb, M, self.input_size, flags=cv2.INTER_LINEAR, borderValue=(0, 0, 0))
        tensor = ((crop.astype(np.float32) - self._mean) * self._inv_std).transpose(2, 0, 1)[None]
        outputs = self._session.run(None, {self._input_name: np.ascontiguousarray(tensor)})
        if self.config.output_format == "heatmap":
            input_xy, values = decode_heatmaps(outputs[0][0], self.input_size)
        else:
            input_xy, values = decode_simcc(outputs[0][0], outputs[1][0], self.config.simcc_split_ratio)
        if input_xy.shape[0] != self.keypoint_map.num_source_keypoints:
            raise ValueError(f"{self.name} returned {input_xy.shape[0]} keypoints, keypoint map "
                             f"{self.keypoint_map.name!r} expects {self.keypoint_map.num_source_keypoints}")
        to_image = cv2.invertAffineTransform(M)
        source_xy = input_xy @ to_image[:, :2].T + to_image[:, 2]
        confidence = np.where(values >= self.config.min_confidence, np.clip(values, 0.0, 1.0), 0.0)
        xy, confidence = self.keypoint_map.apply(source_xy, confidence)
        self._previous_box = keypoint_box(xy, confidence, self.config.box_padding)
        return xy, confidence

    def close(self):
        self._session = None


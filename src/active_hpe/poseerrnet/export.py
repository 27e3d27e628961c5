"""Export of a trained PoseErrNet to ONNX, with the hemisphere grid and the input layout in the
model's metadata so that a runtime needs nothing but the .onnx file."""

import io
import json

import onnx
import torch

from .features import NUM_FEATURES
from .model_format import FEATURE_LAYOUT, FEATURES_KEY, GRID_KEY, INPUT_NAME, OUTPUT_NAME

OPSET = 13


def export_onnx(model, grid, path, metadata=None):
    """Writes model (a PoseErrNet on grid) to path; metadata: extra string key/values (provenance)."""
    if tuple(model.grid_shape) != grid.shape:
        raise ValueError(f"the model's grid {model.grid_shape} is not the grid {grid.shape}")
    model.eval()
    buffer = io.BytesIO()
    with torch.no_grad():
        torch.onnx.export(model, torch.zeros(1, NUM_FEATURES), buffer, input_names=[INPUT_NAME],
                          output_names=[OUTPUT_NAME], opset_version=OPSET,
                          dynamic_axes={INPUT_NAME: {0: "batch"}, OUTPUT_NAME: {0: "batch"}})
    proto = onnx.load_from_string(buffer.getvalue())
    entries = {GRID_KEY: json.dumps({"num_azimuth": grid.num_azimuth, "elevations_deg": list(grid.elevations_deg)}),
               FEATURES_KEY: FEATURE_LAYOUT, **{str(k): str(v) for k, v in (metadata or {}).items()}}
    for key, value in entries.items():
        proto.metadata_props.add(key=key, value=value)
    onnx.checker.check_model(proto)
    onnx.save(proto, str(path))

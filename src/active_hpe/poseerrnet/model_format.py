"""What an exported PoseErrNet .onnx file holds, shared by the exporter and the runtime (which must
not import torch): tensor names and the metadata keys."""

INPUT_NAME = "features"       # (N, NUM_FEATURES) float32
OUTPUT_NAME = "errors"        # (N, A, E) float32, camera-relative
GRID_KEY = "active_hpe.grid"  # JSON {"num_azimuth": A, "elevations_deg": [...]}
FEATURES_KEY = "active_hpe.features"
FEATURE_LAYOUT = "poseerrnet-v1: spine-normalised x,y of 18 keypoints (0 if missing), 18 confidences, elevation rad"

"""2-D human pose estimators behind one interface: estimate(rgb) -> (xy (18, 2), confidence (18,)).

backends.make_backend(name, **params) builds one: "blazepose" (default, mediapipe) or "onnx" (a generic
keypoint model with its mapping table in config/keypoint_maps/)."""

# hpe_node: colour image -> keypoints (COCO-17 + neck) and the perception field (PoseErrNet).
# Every key is a private parameter of the node (active_hpe.perception.node_config.HpeNodeConfig);
# unknown keys are rejected at start. model_path is set by launch/hpe.launch.

backend: blazepose              # blazepose (mediapipe, default) or onnx (a keypoint model export)
blazepose:                      # active_hpe.hpe.backends.BlazePoseBackend
  static_image_mode: false      # video (tracking) mode: faster, and steadier between frames
  min_detection_confidence: 0.5
  min_tracking_confidence: 0.5
  min_visibility: 0.0           # landmarks less visible than this count as missing
onnx:                           # active_hpe.hpe.onnx_backend.OnnxBackendConfig (used when backend: onnx)
  model_path: ""                # e.g. an RTMPose-m body export (rtmpose-m_simcc-body7_pt-body7_420e-256x192.onnx)
  keypoint_map: coco17          # config/keypoint_maps/<name>.yaml: the model's layout -> ours
  output_format: simcc          # simcc (RTMPose) or heatmap (HRNet, ViTPose, trt_pose cmap)
  simcc_split_ratio: 2.0
  min_confidence: 0.3
  track: true                   # crop around the previous skeleton (no person detector in the loop)
  box_padding: 1.4

world_frame: world
max_image_age: 0.2              # s of sim time: older images are dropped, never queued
tf_timeout: 0.05                # s of sim time to wait for world -> camera at the image stamp
use_human_state: true           # subject position from /human/state (sim) when fresh, else from the image
human_state_timeout: 0.5        # s

# The field as the mean over the frames of a window, each turned to the newest camera bearing: every
# frame predicts the views around the person from where the camera is then, and a single frame's best
# view moves with the drone; the mean over the views the drone passed through is the consensus it flies to.
smoothing_window: 2.0           # s of sim time (0: no smoothing)
smoothing_max_frames: 30
ground_z: 0.0                   # m
ankle_height: 0.09              # m: the ankle keypoints above the ground (subject position from the image)
pelvis_height: 0.95             # m: fallback when the ankles are not seen

diagnostics_period: 1.0         # s of sim time
diagnostics_window: 100         # frames
min_rate: 10.0                  # Hz: below, the diagnostics warn (the paper runs perception at 15 Hz)

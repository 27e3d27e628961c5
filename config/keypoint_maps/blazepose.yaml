# BlazePose (mediapipe pose, 33 landmarks) -> the project's keypoints (COCO-17 + neck).
# source index: project keypoint name. The neck is not a BlazePose landmark: it is the mid-shoulder.
name: blazepose
num_source_keypoints: 33
keypoints:
  0: nose
  2: left_eye
  5: right_eye
  7: left_ear
  8: right_ear
  11: left_shoulder
  12: right_shoulder
  13: left_elbow
  14: right_elbow
  15: left_wrist
  16: right_wrist
  23: left_hip
  24: right_hip
  25: left_knee
  26: right_knee
  27: left_ankle
  28: right_ankle

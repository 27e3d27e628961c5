# NVIDIA trt_pose human_pose.json (resnet18/densenet121 body models, Jetson): COCO-17 then its own neck.
name: trt_pose
num_source_keypoints: 18
keypoints:
  0: nose
  1: left_eye
  2: right_eye
  3: left_ear
  4: right_ear
  5: left_shoulder
  6: right_shoulder
  7: left_elbow
  8: right_elbow
  9: left_wrist
  10: right_wrist
  11: left_hip
  12: right_hip
  13: left_knee
  14: right_knee
  15: left_ankle
  16: right_ankle
  17: neck

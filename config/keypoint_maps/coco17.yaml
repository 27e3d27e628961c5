# A COCO-17 model (RTMPose / ViTPose / HRNet exported by mmpose, body-only): same order as ours.
# The neck is computed as the mid-shoulder.
name: coco17
num_source_keypoints: 17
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

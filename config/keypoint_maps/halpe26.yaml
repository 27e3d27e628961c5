# Halpe-26 (RTMPose-body7 / AlphaPose 26-keypoint models): COCO-17 first, then head, neck, hip, feet.
# Halpe's own neck (18) is annotated at the throat, not at the mid-shoulder PoseErrNet was trained on,
# so it is left out and the neck is computed from the shoulders.
name: halpe26
num_source_keypoints: 26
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

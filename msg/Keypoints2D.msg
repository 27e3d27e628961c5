# 2-D human keypoints in one colour image, as an estimator found them or as the ground truth projects.
# Order: COCO-17 (nose, left/right eye, left/right ear, left/right shoulder, left/right elbow,
# left/right wrist, left/right hip, left/right knee, left/right ankle), then index 17 = neck
# (the mid-point of the shoulders). Every array below has NUM_KEYPOINTS entries, or is empty when
# no person was seen at all.
uint32 NUM_KEYPOINTS=18

# Visibility of a keypoint (filled by the ground truth; estimators report UNKNOWN).
uint8 VISIBILITY_UNKNOWN=0
uint8 VISIBILITY_VISIBLE=1
uint8 VISIBILITY_SELF_OCCLUDED=2   # hidden by the person's own body
uint8 VISIBILITY_OCCLUDED=3        # hidden by the scene (a tree, the ground)
uint8 VISIBILITY_OUT_OF_IMAGE=4

Header header            # stamp and optical frame of the image the keypoints belong to
uint32 image_width       # pixels
uint32 image_height      # pixels
string source            # who produced them: "ground_truth", "blazepose", "onnx:<model>", ...
bool person_detected     # false: nothing was seen; then every confidence is 0
float32[] x              # pixel column (0 = left edge of the first pixel); NaN for a missing keypoint
float32[] y              # pixel row (0 = top edge); NaN for a missing keypoint
float32[] confidence     # in [0, 1]; 0 for a missing keypoint
uint8[] visibility       # VISIBILITY_* per keypoint

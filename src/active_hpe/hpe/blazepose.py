"""BlazePose (mediapipe 0.10.14, model_complexity=1: the one model the wheel ships, so it runs offline)."""

import numpy as np

from ..keypoints import NUM_KEYPOINTS, with_neck

# BlazePose's 33 landmarks -> COCO-17 order.
COCO17_FROM_BLAZEPOSE = (0, 2, 5, 7, 8, 11, 12, 13, 14, 15, 16, 23, 24, 25, 26, 27, 28)


class BlazePoseEstimator:
    """estimate(rgb uint8 (H, W, 3)) -> (xy (18, 2) pixels, NaN where missing; confidence (18,) in [0, 1]).

    static_image_mode=False tracks the person between frames (faster, for video); True detects anew in
    every image (for independent views). Landmarks with a visibility below min_visibility count as missing.
    """

    def __init__(self, static_image_mode=False, min_detection_confidence=0.5, min_tracking_confidence=0.5,
                 min_visibility=0.0):
        import mediapipe as mp  # imported here: the rest of active_hpe must not need mediapipe
        if not 0.0 <= min_visibility <= 1.0:
            raise ValueError(f"BlazePoseEstimator.min_visibility must be in [0, 1], got {min_visibility}")
        self.min_visibility = min_visibility
        self._pose = mp.solutions.pose.Pose(static_image_mode=static_image_mode, model_complexity=1,
                                            min_detection_confidence=min_detection_confidence,
                                            min_tracking_confidence=min_tracking_confidence)

    def estimate(self, rgb):
        rgb = np.asarray(rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ValueError(f"expected an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
        height, width = rgb.shape[:2]
        result = self._pose.process(np.ascontiguousarray(rgb))
        if result.pose_landmarks is None:
            return np.full((NUM_KEYPOINTS, 2), np.nan), np.zeros(NUM_KEYPOINTS)
        landmarks = result.pose_landmarks.landmark
        # mediapipe normalises by the image size with pixel edges at 0 and 1; pixel centres are integers.
        xy = np.array([[landmarks[i].x * width - 0.5, landmarks[i].y * height - 0.5] for i in COCO17_FROM_BLAZEPOSE])
        confidence = np.clip([landmarks[i].visibility for i in COCO17_FROM_BLAZEPOSE], 0.0, 1.0)
        missing = confidence < self.min_visibility
        xy[missing], confidence[missing] = np.nan, 0.0
        return with_neck(xy, confidence)

    def reset(self):
        """Forgets the tracked person (video mode): the next image is detected anew, as by a new estimator."""
        self._pose.reset()

    def close(self):
        self._pose.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

"""Offline mode: the node's pipeline on a video file or an image folder (the paper's real-world demo).

With no tf, the camera pose is given: a camera at `height` above the ground, its optical axis pitched
`pitch` below the horizontal, at the world origin looking along +x. The subject's position then
comes from the image (mid-ankle ray on the ground), as in the node without /human/state.
"""

import glob
import os

import cv2
import numpy as np

from ..camera import PinholeCamera

IMAGE_PATTERNS = ("*.jpg", "*.jpeg", "*.png", "*.bmp")
D435_HORIZONTAL_FOV = np.radians(69.0)   # the project's camera (config/camera.yaml) when none is given


def camera_pose(height, pitch):
    """T_world_camera (optical frame) of a camera at (0, 0, height) looking along +x, pitched down by pitch rad."""
    forward = np.array([np.cos(pitch), 0.0, -np.sin(pitch)])
    right = np.array([0.0, -1.0, 0.0])
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = right, np.cross(forward, right), forward, [0.0, 0.0, height]
    return T


def default_camera(width, height, horizontal_fov=D435_HORIZONTAL_FOV):
    f = 0.5 * width / np.tan(0.5 * horizontal_fov)
    return PinholeCamera(width=width, height=height, fx=f, fy=f, cx=(width - 1) / 2, cy=(height - 1) / 2)


def read_frames(source, fps=15.0):
    """(index, time s, rgb) of every frame of a video file or of the images of a folder (sorted by name;
    fps gives their times). An unreadable image is skipped."""
    if os.path.isdir(source):
        paths = sorted(p for pattern in IMAGE_PATTERNS for p in glob.glob(os.path.join(source, pattern)))
        if not paths:
            raise ValueError(f"no images ({', '.join(IMAGE_PATTERNS)}) in {source}")
        for index, path in enumerate(paths):
            bgr = cv2.imread(path)
            if bgr is not None:
                yield index, index / fps, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
        return
    capture = cv2.VideoCapture(source)
    if not capture.isOpened():
        raise ValueError(f"cannot open {source} as a video or an image folder")
    video_fps = capture.get(cv2.CAP_PROP_FPS) or fps
    index = 0
    try:
        while True:
            ok, bgr = capture.read()
            if not ok:
                break
            yield index, index / video_fps, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            index += 1
    finally:
        capture.release()


def side_by_side(left_bgr, right_bgr):
    """The two pictures next to each other, the right one scaled to the left one's height."""
    height = left_bgr.shape[0]
    scale = height / right_bgr.shape[0]
    right = cv2.resize(right_bgr, (int(round(right_bgr.shape[1] * scale)), height), interpolation=cv2.INTER_AREA)
    return np.hstack([left_bgr, right])

#!/usr/bin/env python3
"""Regenerates test/data/hpe: rendered views of the simulated person with their ground truth.

Each view is a JPEG (what a colour camera sends) and views.npz holds, per view, the ground-truth
keypoints (N, 18, 2) px, T_world_camera (N, 4, 4) of the optical camera, the subject's root (N, 3)
in world and the intrinsics. The person stands at the origin facing +x; the cameras sit on the
data generator's hemisphere (4.5 m from the pelvis, looking at it), on the project's D435-like lens.

    source scripts/env.sh && PYTHONPATH=src python3 test/data/hpe/make_hpe_test_images.py
"""

import os

import cv2
import numpy as np

from active_hpe.camera import PinholeCamera, look_at
from active_hpe.human import default_body_model, ground_truth_keypoints
from active_hpe.human.appearance import body_colours
from active_hpe.human.poses import GESTURES, aim_pose, walking
from active_hpe.keypoints import INDEX
from active_hpe.render.renderer import Renderer

HERE = os.path.dirname(os.path.abspath(__file__))
CAMERA = PinholeCamera(fx=615.0, fy=615.0)   # config/camera.yaml
DISTANCE = 4.5
PERSON = 1
# (body shape, pose, azimuth deg, elevation deg): front, sides, back, both lower elevations.
VIEWS = [(0, "stand", a, e) for a, e in ((0, 0), (45, 20), (90, 0), (180, 20))] + \
        [(1, "walk", a, e) for a, e in ((20, 0), (135, 20), (270, 0), (315, 40))] + \
        [(2, "arms_crossed", a, e) for a, e in ((0, 20), (60, 0), (225, 0), (300, 20))]




def main():
    body = default_body_model()
    poses = {"stand": GESTURES["stand"](0.0), "walk": walking(0.3), "arms_crossed": GESTURES["arms_crossed"](0.0)}
    keypoints, transforms, names = [], [], []
    with Renderer(CAMERA) as renderer:
        for i, (shape, pose, azimuth, elevation) in enumerate(VIEWS):
            posed = body.pose(shape, aim_pose(body, shape, poses[pose]))
            renderer.set_mesh("person", posed.vertices, body.faces, body_colours(body, shape, seed=shape), PERSON)
            pelvis = 0.5 * (posed.keypoints[INDEX["left_hip"]] + posed.keypoints[INDEX["right_hip"]])
            az, el = np.radians(azimuth), np.radians(elevation)
            direction = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
            T = look_at(pelvis + DISTANCE * direction, pelvis)
            frame = renderer.render(T)
            gt, _ = ground_truth_keypoints(posed.keypoints, T, CAMERA, frame.depth, frame.mask, PERSON)
            name = f"view_{i:02d}_{pose}_az{azimuth:03d}_el{elevation:02d}.jpg"
            cv2.imwrite(os.path.join(HERE, name), cv2.cvtColor(frame.color, cv2.COLOR_RGB2BGR),
                        [cv2.IMWRITE_JPEG_QUALITY, 90])
            keypoints.append(gt)
            transforms.append(T)
            names.append(name)
    np.savez_compressed(os.path.join(HERE, "views.npz"), names=np.array(names), keypoints=np.array(keypoints),
                        T_world_camera=np.array(transforms), subject_position=np.zeros((len(names), 3)),
                        intrinsics=np.array([CAMERA.width, CAMERA.height, CAMERA.fx, CAMERA.fy, CAMERA.cx, CAMERA.cy]))


if __name__ == "__main__":
    main()

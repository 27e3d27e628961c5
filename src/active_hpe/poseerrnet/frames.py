"""Held-out frames for the robustness table: the data generator's simulated person, in poses drawn
with a seed the training set did not use, rendered from one random hemisphere view each (PNG +
frames.json with each frame's elevation)."""

import json
from pathlib import Path

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from ..camera import PinholeCamera
from ..datagen.pose_sampler import PoseSampler, PoseSamplerConfig
from ..datagen.render_task import PERSON_MASK_ID, PERSON_MESH, torso_centre
from ..datagen.views import hemisphere_camera_poses
from ..hemisphere import HemisphereGrid
from ..human import default_body_model
from ..human.appearance import body_colours
from ..human.poses import aim_pose

FRAMES_METADATA = "frames.json"


def render_held_out_frames(folder, num_frames, seed, grid=None, camera=None):
    """Writes frame_00000.png ... and frames.json ({name: {elevation_deg, azimuth_column, pose_index,
    pose_source}}) into folder; frame i shows pose i of PoseSampler(seed) from a random grid view."""
    from ..render.renderer import Renderer   # needs a GL context: only for this command

    grid, camera = grid or HemisphereGrid(), camera or PinholeCamera()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    body = default_body_model()
    sampler = PoseSampler(PoseSamplerConfig(), seed, body.num_shapes)
    view_rng = np.random.default_rng([seed, num_frames])
    renderer = Renderer(camera)
    listed = {}
    try:
        for i in range(num_frames):
            sample = sampler.sample(i)
            posed = body.pose(sample.body_shape, aim_pose(body, sample.body_shape, sample.spec))
            turn = Rotation.from_euler("z", sample.heading)
            vertices, keypoints_world = turn.apply(posed.vertices), turn.apply(posed.keypoints)
            renderer.set_mesh(PERSON_MESH, vertices, body.faces,
                              body_colours(body, sample.body_shape, sample.appearance_seed), PERSON_MASK_ID)
            renderer.set_lighting(sample.lighting)
            renderer.set_background(sample.background)
            a, e = int(view_rng.integers(grid.num_azimuth)), int(view_rng.integers(grid.num_elevation))
            pose = hemisphere_camera_poses(grid, torso_centre(keypoints_world), sample.camera_distance,
                                           sample.heading)[a, e]
            name = f"frame_{i:05d}.png"
            cv2.imwrite(str(folder / name), cv2.cvtColor(renderer.render(pose).color, cv2.COLOR_RGB2BGR))
            listed[name] = {"elevation_deg": float(grid.elevations_deg[e]), "azimuth_column": a, "pose_index": i,
                            "pose_source": sample.source}
    finally:
        renderer.release()
    (folder / FRAMES_METADATA).write_text(json.dumps({"seed": seed, "frames": listed}, indent=2) + "\n")

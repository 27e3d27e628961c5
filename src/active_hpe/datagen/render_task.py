"""The rendering source of the dataset: one pose of the simulated person seen from every hemisphere view.

For pose i: draw its parameters (pose_sampler), pose the body, render every grid view (camera
distance d from the torso centre, looking at it, column 0 = the person's front), run the HPE on each
image, project the ground truth and score each view. One task object per worker process holds the
GL context and the HPE model, which are created on the first call.
"""

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from ..camera import PinholeCamera
from ..hemisphere import HemisphereGrid
from ..human import default_body_model, ground_truth_keypoints
from ..human.appearance import body_colours
from ..human.poses import aim_pose
from ..keypoints import LEFT_HIP, NECK, NUM_KEYPOINTS, RIGHT_HIP
from .dataset import PoseRecord
from .pose_sampler import PoseSampler, PoseSamplerConfig
from .scoring import score_views
from .views import hemisphere_camera_poses

GENERATOR_VERSION = "render-1"
HPE_BACKEND = "blazepose (mediapipe 0.10.14, model_complexity=1, static image mode)"
PERSON_MASK_ID = 1
PERSON_MESH = "person"


@dataclass
class RenderTaskConfig:
    seed: int = 0
    grid: HemisphereGrid = field(default_factory=HemisphereGrid)
    camera: PinholeCamera = field(default_factory=PinholeCamera)
    sampler: PoseSamplerConfig = field(default_factory=PoseSamplerConfig)
    shadows: bool = True
    hpe_min_visibility: float = 0.0   # BlazePose landmarks below this visibility count as missing

    def validate(self):
        self.sampler.validate()
        if not 0.0 <= self.hpe_min_visibility <= 1.0:
            raise ValueError(f"RenderTaskConfig.hpe_min_visibility must be in [0, 1], got {self.hpe_min_visibility}")


def torso_centre(keypoints):
    """Midpoint of the hip centre and the neck: what the cameras aim at, so the person is centred."""
    return 0.5 * (0.5 * (keypoints[LEFT_HIP] + keypoints[RIGHT_HIP]) + keypoints[NECK])


class HemisphereRenderTask:
    """Callable pose_index -> PoseRecord (picklable before its first call).

    view_seconds: (render, ground truth, HPE) wall-clock seconds of every view so far, for the benchmark.
    """

    def __init__(self, config):
        config.validate()
        self.config = config
        self.body = None
        self.sampler = None
        self._renderer = None
        self._estimator = None
        self.view_seconds = []

    def _start(self):
        from ..hpe.blazepose import BlazePoseEstimator
        from ..render.renderer import Renderer

        self.body = default_body_model()
        self.sampler = PoseSampler(self.config.sampler, self.config.seed, self.body.num_shapes)
        self._renderer = Renderer(self.config.camera, shadows=self.config.shadows)
        self._estimator = BlazePoseEstimator(static_image_mode=True, min_visibility=self.config.hpe_min_visibility)

    def __call__(self, pose_index):
        if self._renderer is None:
            self._start()
        sample = self.sampler.sample(pose_index)
        body, grid, camera = self.body, self.config.grid, self.config.camera
        posed = body.pose(sample.body_shape, aim_pose(body, sample.body_shape, sample.spec))
        turn = Rotation.from_euler("z", sample.heading)
        vertices, keypoints_world = turn.apply(posed.vertices), turn.apply(posed.keypoints)
        renderer = self._renderer
        renderer.set_mesh(PERSON_MESH, vertices, body.faces, body_colours(body, sample.body_shape, sample.appearance_seed),
                          PERSON_MASK_ID)
        renderer.set_lighting(sample.lighting)
        renderer.set_background(sample.background)

        shape = grid.shape
        keypoints = np.full(shape + (NUM_KEYPOINTS, 2), np.nan)
        confidence = np.zeros(shape + (NUM_KEYPOINTS,))
        gt = np.full(shape + (NUM_KEYPOINTS, 2), np.nan)
        visibility = np.zeros(shape + (NUM_KEYPOINTS,), np.uint8)
        poses = hemisphere_camera_poses(grid, torso_centre(keypoints_world), sample.camera_distance, sample.heading)
        for index in np.ndindex(*shape):
            start = time.perf_counter()
            frame = renderer.render(poses[index])
            rendered = time.perf_counter()
            gt[index], visibility[index] = ground_truth_keypoints(keypoints_world, poses[index], camera, frame.depth,
                                                                  frame.mask, PERSON_MASK_ID)
            projected = time.perf_counter()
            keypoints[index], confidence[index] = self._estimator.estimate(frame.color)
            self.view_seconds.append((rendered - start, projected - rendered, time.perf_counter() - projected))
        errors, bbox = score_views(gt, keypoints, confidence)
        return PoseRecord(pose_id=sample.pose_index, keypoints=keypoints, confidence=confidence, gt_keypoints=gt,
                          visibility=visibility, errors=errors, bbox_size=bbox,
                          camera_distance=sample.camera_distance, pose_source=sample.source,
                          body_shape=sample.body_shape, keypoints_3d=posed.keypoints)

    def close(self):
        if self._renderer is not None:
            self._estimator.close()
            self._renderer.release()
            self._renderer = self._estimator = None

"""The rendering source of the dataset: one pose of the simulated person seen from every hemisphere view.

For pose i: draw its parameters (pose_sampler), pose the body, render every grid view (camera
distance d from the torso centre, looking at it, column 0 = the person's front), run the HPE on each
image, project the ground truth and score each view. One task object per worker process holds the
GL context and the HPE model, which are created on the first call.

hpe_mode "static" runs BlazePose in static-image mode on the one image of each view. "video" makes
the targets match flight, where hpe_node runs BlazePose in video (tracking) mode on a moving person:
each view is a short clip of the person's motion ending on the sampled pose (pose_sampler.PoseMotion),
the camera fixed at the view as when the drone holds it, run through a tracker reset at the clip's
start; the stored keypoints and error are those of the clip's last frame, i.e. what hpe_node
publishes for the frame it sees at that view (PoseErrNet's input is one frame's keypoints, so its
target is that frame's error, not a mean over frames it does not see). The last frame is the same
image as static mode's, so the two modes' datasets of one seed differ only in the HPE's state.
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
HPE_MODES = ("static", "video")
STATIC_HPE_BACKEND = "blazepose (mediapipe 0.10.14, model_complexity=1, static image mode)"
PERSON_MASK_ID = 1
PERSON_MESH = "person"


@dataclass
class ClipConfig:
    """The clip of every view in video mode: `frames` frames at `rate_hz`, the last one the sampled pose."""
    frames: int = 6
    rate_hz: float = 15.0    # the camera's rate in flight (DESIGN.md: HPE at 15 Hz)

    def validate(self):
        if not (isinstance(self.frames, int) and self.frames >= 2):
            raise ValueError(f"ClipConfig.frames must be an integer >= 2, got {self.frames!r}")
        if not self.rate_hz > 0:
            raise ValueError(f"ClipConfig.rate_hz must be > 0, got {self.rate_hz}")

    def offsets(self):
        """(frames,) times of the frames relative to the sampled pose (s, ending at 0)."""
        return (np.arange(self.frames) - (self.frames - 1)) / self.rate_hz


@dataclass
class RenderTaskConfig:
    seed: int = 0
    grid: HemisphereGrid = field(default_factory=HemisphereGrid)
    camera: PinholeCamera = field(default_factory=PinholeCamera)
    sampler: PoseSamplerConfig = field(default_factory=PoseSamplerConfig)
    shadows: bool = True
    hpe_min_visibility: float = 0.0   # BlazePose landmarks below this visibility count as missing
    hpe_mode: str = "static"          # "static" (one image per view) or "video" (a tracked clip, as in flight)
    clip: ClipConfig = field(default_factory=ClipConfig)   # video mode only

    def validate(self):
        self.sampler.validate()
        if not 0.0 <= self.hpe_min_visibility <= 1.0:
            raise ValueError(f"RenderTaskConfig.hpe_min_visibility must be in [0, 1], got {self.hpe_min_visibility}")
        if self.hpe_mode not in HPE_MODES:
            raise ValueError(f"RenderTaskConfig.hpe_mode must be one of {HPE_MODES}, got {self.hpe_mode!r}")
        self.clip.validate()


def hpe_backend_description(config):
    """What dataset.json records as the HPE that made the targets."""
    if config.hpe_mode == "static":
        return STATIC_HPE_BACKEND
    return (f"blazepose (mediapipe 0.10.14, model_complexity=1, video mode: {config.clip.frames}-frame clips at "
            f"{config.clip.rate_hz:g} Hz per view, error of the last frame)")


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
        self._estimator = BlazePoseEstimator(static_image_mode=self.config.hpe_mode == "static",
                                             min_visibility=self.config.hpe_min_visibility)

    def _clip(self, sample):
        """[(vertices in world, keypoints in world, keypoints in the human frame)] of the frames every view
        sees, ending on the sampled pose."""
        body, turn = self.body, Rotation.from_euler("z", sample.heading)
        specs = ([sample.spec] if self.config.hpe_mode == "static"
                 else [sample.motion.spec_at(dt) for dt in self.config.clip.offsets()])
        frames = []
        for spec in specs:
            posed = body.pose(sample.body_shape, aim_pose(body, sample.body_shape, spec))
            frames.append((turn.apply(posed.vertices), turn.apply(posed.keypoints), posed.keypoints))
        return frames

    def _view(self, clip, colours, T_world_camera):
        """(last rendered frame, HPE estimate of it, render seconds, HPE seconds) of one view's clip."""
        render_seconds = hpe_seconds = 0.0
        if len(clip) > 1:
            self._estimator.reset()   # every view's clip is tracked from its own start
        for vertices, _, _ in clip:
            start = time.perf_counter()
            if len(clip) > 1:
                self._renderer.set_mesh(PERSON_MESH, vertices, self.body.faces, colours, PERSON_MASK_ID)
            frame = self._renderer.render(T_world_camera)
            rendered = time.perf_counter()
            estimate = self._estimator.estimate(frame.color)
            render_seconds += rendered - start
            hpe_seconds += time.perf_counter() - rendered
        return frame, estimate, render_seconds, hpe_seconds

    def __call__(self, pose_index):
        if self._renderer is None:
            self._start()
        sample = self.sampler.sample(pose_index)
        body, grid, camera = self.body, self.config.grid, self.config.camera
        clip = self._clip(sample)
        vertices, keypoints_world, keypoints_human = clip[-1]
        colours = body_colours(body, sample.body_shape, sample.appearance_seed)
        renderer = self._renderer
        renderer.set_mesh(PERSON_MESH, vertices, body.faces, colours, PERSON_MASK_ID)
        renderer.set_lighting(sample.lighting)
        renderer.set_background(sample.background)

        shape = grid.shape
        keypoints = np.full(shape + (NUM_KEYPOINTS, 2), np.nan)
        confidence = np.zeros(shape + (NUM_KEYPOINTS,))
        gt = np.full(shape + (NUM_KEYPOINTS, 2), np.nan)
        visibility = np.zeros(shape + (NUM_KEYPOINTS,), np.uint8)
        poses = hemisphere_camera_poses(grid, torso_centre(keypoints_world), sample.camera_distance, sample.heading)
        for index in np.ndindex(*shape):
            frame, (keypoints[index], confidence[index]), render_seconds, hpe_seconds = self._view(clip, colours,
                                                                                                 poses[index])
            start = time.perf_counter()
            gt[index], visibility[index] = ground_truth_keypoints(keypoints_world, poses[index], camera, frame.depth,
                                                                  frame.mask, PERSON_MASK_ID)
            self.view_seconds.append((render_seconds, time.perf_counter() - start, hpe_seconds))
        errors, bbox = score_views(gt, keypoints, confidence)
        return PoseRecord(pose_id=sample.pose_index, keypoints=keypoints, confidence=confidence, gt_keypoints=gt,
                          visibility=visibility, errors=errors, bbox_size=bbox,
                          camera_distance=sample.camera_distance, pose_source=sample.source,
                          body_shape=sample.body_shape, keypoints_3d=keypoints_human)

    def close(self):
        if self._renderer is not None:
            self._estimator.close()
            self._renderer.release()
            self._renderer = self._estimator = None

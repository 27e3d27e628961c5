"""The simulated RGB-D camera without ROS: parameters, renderer, depth sensor and the person.

camera_sim_node reads its private parameters into CameraSimConfig.from_params, builds a
CameraSimulator and, every frame, hands it the camera pose and the latest person state.
"""

from dataclasses import dataclass, field

import numpy as np

from ..camera import PinholeCamera, intrinsics_problems
from ..params import dataclass_from_params
from ..world import World, load_world
from .depth_sensor import DEPTH_ENCODINGS, DepthSensor, DepthSensorConfig, encode_depth
from .renderer import Renderer

PERSON_MASK_ID = 1
PERSON_MESH = "person"


@dataclass
class CameraSimConfig:
    # Intrinsics of the colour stream (a D435's at 640x480).
    width: int = 640
    height: int = 480
    fx: float = 615.0
    fy: float = 615.0
    cx: float = 319.5
    cy: float = 239.5
    rate: float = 15.0                 # Hz of sim time
    frame_id: str = "camera"           # optical frame: z forward, x right, y down
    # The depth stream's optical frame; empty: the colour camera's. A depth camera of its own (fixed to
    # the body, looking where the vehicle flies) is a second view, rendered from that frame's pose.
    depth_frame_id: str = ""
    world_frame: str = "world"
    world_description: str = ""        # world YAML of scripts/generate_world; empty: bare ground
    # The depth stream's own intrinsics; depth_width 0: aligned to the colour image (same intrinsics).
    # A D435's depth imager sees 87 x 58 deg, more than its colour camera (69 x 42): what the
    # mapping needs to see beside the flight path while the colour camera frames the person.
    depth_width: int = 0
    depth_height: int = 0
    depth_fx: float = 0.0
    depth_fy: float = 0.0
    depth_cx: float = 0.0
    depth_cy: float = 0.0
    depth_encoding: str = "32FC1"      # 32FC1 metres | 16UC1 millimetres; 0 = no return
    depth_min_range: float = 0.2
    depth_max_range: float = 10.0
    depth_noise: bool = False
    depth_noise_coefficient: float = 0.0042
    seed: int = 0
    shadows: bool = True
    render_far: float = 100.0          # m: the colour image sees this far (depth stops at depth_max_range)
    tf_timeout: float = 0.05           # s to wait for a frame's camera pose (sim or wall time, whichever ends first)
    render_person: bool = True         # draw the person of /human/state and publish its ground truth
    person_timeout: float = 0.5        # s: an older person state is stale and not drawn

    def validate(self):
        def need(condition, name, requirement):
            if not condition:
                raise ValueError(f"parameter {name} {requirement}, got {getattr(self, name)!r}")

        def need_intrinsics(prefix, note=""):
            for name in ("width", "height"):
                value = getattr(self, prefix + name)
                need(isinstance(value, int) and value > 0, prefix + name, "must be a positive integer" + note)
            for name, requirement in intrinsics_problems(**self._intrinsics(prefix)):
                need(False, prefix + name, requirement + note)

        need_intrinsics("")
        for name in ("rate", "render_far", "tf_timeout", "person_timeout"):
            need(np.isfinite(getattr(self, name)) and getattr(self, name) > 0, name, "must be > 0")
        need(self.depth_encoding in DEPTH_ENCODINGS, "depth_encoding", f"must be one of {DEPTH_ENCODINGS}")
        need(bool(self.frame_id), "frame_id", "must not be empty")
        need(bool(self.world_frame), "world_frame", "must not be empty")
        need(self.depth_frame_id != self.frame_id, "depth_frame_id", "must differ from frame_id (empty: the same frame)")
        need(self.depth_max_range < self.render_far, "depth_max_range", "must be below render_far")
        self.depth_sensor_config().validate()
        if not self.depth_aligned():
            need_intrinsics("depth_", " (or depth_width 0: aligned to the colour image)")

    def _intrinsics(self, prefix):
        """The intrinsics held in the parameters prefix + width, prefix + height, ..., by their PinholeCamera names."""
        return {name: getattr(self, prefix + name) for name in ("width", "height", "fx", "fy", "cx", "cy")}

    def camera(self):
        return PinholeCamera(**self._intrinsics(""))

    def depth_aligned(self):
        return self.depth_width == 0

    def depth_frame(self):
        """The depth stream's frame id."""
        return self.depth_frame_id or self.frame_id

    def depth_is_own_view(self):
        """Whether depth is rendered apart from colour (its own intrinsics or its own frame)."""
        return not self.depth_aligned() or bool(self.depth_frame_id)

    def depth_camera(self):
        """The depth stream's intrinsics (the colour camera's when aligned)."""
        return PinholeCamera(**self._intrinsics("" if self.depth_aligned() else "depth_"))

    def depth_sensor_config(self):
        return DepthSensorConfig(min_range=self.depth_min_range, max_range=self.depth_max_range,
                                 noise=self.depth_noise, noise_coefficient=self.depth_noise_coefficient, seed=self.seed)

    @classmethod
    def from_params(cls, params):
        """From a {name: value} mapping (the node's private parameters); ValueError naming a bad one."""
        config = dataclass_from_params(cls, params)
        config.validate()
        return config


@dataclass
class RgbdFrame:
    color: np.ndarray        # (H, W, 3) uint8 RGB
    depth: np.ndarray        # the depth stream (its own size unless aligned) in the configured encoding
                             # (float32 m or uint16 mm), 0 = no return
    depth_metres: np.ndarray  # (H, W) float32 exact rendered depth of the colour image (before the sensor model)
    mask: np.ndarray         # (H, W) uint8, PERSON_MASK_ID on the person


@dataclass
class CameraSimulator:
    """Renders a configured camera in a world, optionally with the person, and models the depth sensor."""
    config: CameraSimConfig
    world: World = field(default_factory=World)

    def __post_init__(self):
        self.config.validate()
        self.camera = self.config.camera()
        self.depth_camera = self.config.depth_camera()
        self.renderer = Renderer(self.camera, far=self.config.render_far, shadows=self.config.shadows)
        self.renderer.set_static_scene(self.world)
        # A depth stream of its own is a second view without shadows, culled at the sensor's range.
        self.depth_renderer = None
        if self.config.depth_is_own_view():
            self.depth_renderer = Renderer(self.depth_camera, far=self.config.depth_max_range * 1.01, shadows=False)
            self.depth_renderer.set_static_scene(self.world)
        self.sensor = DepthSensor(self.config.depth_sensor_config())

    def _renderers(self):
        return [self.renderer] + ([self.depth_renderer] if self.depth_renderer else [])

    @classmethod
    def from_config(cls, config):
        """Loads the configured world description (ValueError naming the parameter if it cannot)."""
        if not config.world_description:
            return cls(config)
        try:
            world = load_world(config.world_description)
        except (OSError, ValueError) as error:
            raise ValueError(f"parameter world_description: {error}") from error
        return cls(config, world)

    def set_person(self, vertices, faces, colors):
        for renderer in self._renderers():
            renderer.set_mesh(PERSON_MESH, vertices, faces, colors, PERSON_MASK_ID)

    def remove_person(self):
        for renderer in self._renderers():
            renderer.remove_mesh(PERSON_MESH)

    def capture(self, T_world_camera, T_world_depth=None):
        """One frame from the camera whose optical frame is at T_world_camera (4x4) in world; the depth
        stream from T_world_depth (its own frame), else from the colour camera's (the depth imager's
        offset from the colour camera neglected)."""
        if (T_world_depth is not None) != bool(self.config.depth_frame_id):
            raise ValueError("capture: T_world_depth is needed exactly when depth_frame_id is set")
        result = self.renderer.render(T_world_camera)
        depth_pose = T_world_camera if T_world_depth is None else T_world_depth
        exact_depth = self.depth_renderer.render(depth_pose).depth if self.depth_renderer else result.depth
        depth = encode_depth(self.sensor.measure(exact_depth), self.config.depth_encoding)
        return RgbdFrame(color=result.color, depth=depth, depth_metres=result.depth, mask=result.mask)

    def release(self):
        for renderer in self._renderers():
            renderer.release()

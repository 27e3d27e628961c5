"""What each pose of a generated dataset looks like, drawn from a seed: body pose, shape, clothes,
lighting, background, heading and camera distance.

Pose sources: "random" (every limb within joint limits), "walk" (a phase of the gait cycle),
"turn" (walking while leaning into a turn), "reach" (one arm stretched towards a random point) and the
gestures of the motion library (active_hpe.human.poses.GESTURES: raise the right arm over the face,
wave, crouch, arms crossed, point, the static challenging pose, standing), each jittered a little so
that no two samples are the same.
Pose i depends only on (seed, i): any worker can draw any pose and the dataset does not depend on the
schedule. Each sample also carries its motion (PoseMotion): the poses of the seconds before it, for
the clips of the video-mode (flight-like) targets.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from ..human.motion import NOMINAL_SPEED, NOMINAL_STRIDE
from ..human.poses import GESTURES, PoseSpec, relaxed_arms, walking
from ..render.renderer import Background, Lighting

PROCEDURAL_SOURCES = ("random", "walk", "turn", "reach")
SOURCES = PROCEDURAL_SOURCES + tuple(GESTURES)

DEFAULT_SOURCE_WEIGHTS = {"random": 0.35, "walk": 0.15, "turn": 0.05, "reach": 0.1, **{name: 0.05 for name in GESTURES}}

# Joint limits of the random source (degrees), in the human frame (x forward, y the side's outward
# direction, z up). Upper arm: azimuth from forward towards outward/behind, elevation above horizontal.
UPPER_ARM_AZIMUTH = (-40.0, 130.0)
UPPER_ARM_ELEVATION = (-85.0, 80.0)
ELBOW_FLEXION = (0.0, 140.0)
HIP_FLEXION = (-20.0, 110.0)
HIP_ABDUCTION = (-10.0, 45.0)
KNEE_FLEXION = (0.0, 130.0)
# A standing leg (most random poses keep one or both legs under the body).
STANDING_HIP_FLEXION = (-10.0, 25.0)
STANDING_HIP_ABDUCTION = (-5.0, 12.0)
STANDING_KNEE_FLEXION = (0.0, 30.0)
SPINE_BEND = ((-15.0, 15.0), (-10.0, 40.0), (-35.0, 35.0))   # lean sideways, bend forward, twist
NECK_BEND = ((-10.0, 10.0), (-20.0, 30.0), (-45.0, 45.0))
# The forearm bends forwards, inwards or upwards from the upper arm, never backwards past the body.
ELBOW_BEND_MIN_FORWARD = -0.3

GROUND_PALETTES = ((0.33, 0.45, 0.22), (0.58, 0.53, 0.40), (0.30, 0.30, 0.32), (0.45, 0.35, 0.25),
                   (0.50, 0.52, 0.48))


@dataclass
class PoseSamplerConfig:
    source_weights: dict = field(default_factory=lambda: dict(DEFAULT_SOURCE_WEIGHTS))
    library_jitter_deg: float = 8.0       # std of the random turn of each limb of a library pose
    standing_leg_probability: float = 0.7  # per leg, random source
    distance_min: float = 3.5             # m, camera to the torso centre (see config/datagen.yaml)
    distance_max: float = 6.0
    sun_elevation_deg: tuple = (20.0, 80.0)
    sun_intensity: tuple = (0.6, 1.15)    # scale of the renderer's default sun colour
    ambient_intensity: tuple = (0.25, 0.5)
    checker_size: tuple = (0.5, 2.0)      # m

    def validate(self):
        if not self.source_weights:
            raise ValueError("PoseSamplerConfig.source_weights must name at least one source")
        unknown = set(self.source_weights) - set(SOURCES)
        if unknown:
            raise ValueError(f"PoseSamplerConfig.source_weights: unknown sources {sorted(unknown)} (known: {SOURCES})")
        weights = np.array(list(self.source_weights.values()), dtype=np.float64)
        if not (np.all(np.isfinite(weights)) and np.all(weights >= 0) and weights.sum() > 0):
            raise ValueError(f"PoseSamplerConfig.source_weights must be >= 0 with a positive sum, got {self.source_weights}")
        if not 0 <= self.library_jitter_deg <= 45:
            raise ValueError(f"PoseSamplerConfig.library_jitter_deg must be in [0, 45], got {self.library_jitter_deg}")
        if not 0 <= self.standing_leg_probability <= 1:
            raise ValueError("PoseSamplerConfig.standing_leg_probability must be in [0, 1], "
                             f"got {self.standing_leg_probability}")
        if not 0 < self.distance_min <= self.distance_max:
            raise ValueError(f"PoseSamplerConfig.distance_min must be > 0 and <= distance_max, got "
                             f"{self.distance_min}, {self.distance_max}")
        for name, low, high in (("sun_elevation_deg", 5.0, 90.0), ("sun_intensity", 0.0, 1.5),
                                ("ambient_intensity", 0.0, 1.0), ("checker_size", 1e-3, 100.0)):
            value = getattr(self, name)
            if len(value) != 2 or not low <= value[0] <= value[1] <= high:
                raise ValueError(f"PoseSamplerConfig.{name} must be a range (lo, hi) within [{low}, {high}], got {value}")


def _uniform_deg(rng, limits):
    return np.radians(rng.uniform(*limits))


def _outward(azimuth, elevation, side):
    """Direction at an azimuth from forward towards the side's outward direction and an elevation."""
    return np.array([np.cos(elevation) * np.cos(azimuth), side * np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])


def _forearm(rng, upper_arm, flexion):
    """The forearm direction: the upper arm's turned by `flexion` towards a random allowed side."""
    u = upper_arm / np.linalg.norm(upper_arm)
    reference = np.array([1.0, 0.0, 0.0]) - u[0] * u
    if np.linalg.norm(reference) < 1e-3:
        reference = np.array([0.0, 0.0, 1.0]) - u[2] * u
    reference /= np.linalg.norm(reference)
    other = np.cross(u, reference)
    while True:
        angle = rng.uniform(0.0, 2.0 * np.pi)
        bend = np.cos(angle) * reference + np.sin(angle) * other
        if bend @ reference >= ELBOW_BEND_MIN_FORWARD:
            return np.cos(flexion) * u + np.sin(flexion) * bend


def _leg(rng, side, standing):
    flexion = _uniform_deg(rng, STANDING_HIP_FLEXION if standing else HIP_FLEXION)
    abduction = _uniform_deg(rng, STANDING_HIP_ABDUCTION if standing else HIP_ABDUCTION)
    knee = _uniform_deg(rng, STANDING_KNEE_FLEXION if standing else KNEE_FLEXION)
    thigh = np.array([np.sin(flexion) * np.cos(abduction), side * np.sin(abduction), -np.cos(flexion) * np.cos(abduction)])
    shin = np.array([np.sin(flexion - knee) * np.cos(abduction), side * np.sin(abduction),
                     -np.cos(flexion - knee) * np.cos(abduction)])
    return thigh, shin


def _random_arm(rng, side):
    upper = _outward(_uniform_deg(rng, UPPER_ARM_AZIMUTH), _uniform_deg(rng, UPPER_ARM_ELEVATION), side)
    return upper, _forearm(rng, upper, _uniform_deg(rng, ELBOW_FLEXION))


def _bend(rng, limits):
    return tuple(_uniform_deg(rng, axis_limits) for axis_limits in limits)


def random_pose(rng, standing_leg_probability):
    """A whole-body pose with every limb drawn within the joint limits above."""
    directions = {}
    for letter, side in (("L", 1.0), ("R", -1.0)):
        directions[f"upperarm01.{letter}"], directions[f"lowerarm01.{letter}"] = _random_arm(rng, side)
        standing = rng.uniform() < standing_leg_probability
        directions[f"upperleg01.{letter}"], directions[f"lowerleg01.{letter}"] = _leg(rng, side, standing)
    return PoseSpec(directions, spine_bend=_bend(rng, SPINE_BEND), neck_bend=_bend(rng, NECK_BEND))


def reach_pose(rng):
    """Standing with one arm stretched (elbow nearly straight) towards a random point."""
    spec = relaxed_arms()
    letter, side = (("L", 1.0), ("R", -1.0))[rng.integers(2)]
    upper = _outward(np.radians(rng.uniform(-30.0, 100.0)), np.radians(rng.uniform(-40.0, 70.0)), side)
    spec.directions[f"upperarm01.{letter}"] = upper
    spec.directions[f"lowerarm01.{letter}"] = _forearm(rng, upper, np.radians(rng.uniform(0.0, 25.0)))
    return PoseSpec(spec.directions, spine_bend=(0.0, np.radians(rng.uniform(0.0, 30.0)), 0.0))


@dataclass(frozen=True)
class Jitter:
    """The small random turn of a library pose: a rotation vector per aimed segment, spine and neck offsets."""
    segments: dict
    spine: np.ndarray
    neck: np.ndarray

    def apply(self, spec):
        directions = {bone: Rotation.from_rotvec(self.segments[bone]).apply(np.asarray(d, dtype=np.float64))
                      for bone, d in spec.directions.items()}
        return PoseSpec(directions, spine_bend=tuple(np.asarray(spec.spine_bend) + self.spine),
                        neck_bend=tuple(np.asarray(spec.neck_bend) + self.neck))


def draw_jitter(rng, bones, jitter_deg):
    sigma = np.radians(jitter_deg)
    segments = {bone: rng.normal(0.0, sigma, 3) for bone in bones}
    return Jitter(segments, spine=rng.normal(0.0, 0.5 * sigma, 3), neck=rng.normal(0.0, sigma, 3))


def jittered(rng, spec, jitter_deg):
    """A library pose with every aimed segment turned by a small random rotation."""
    return draw_jitter(rng, spec.directions, jitter_deg).apply(spec)


def gait_cadence(amplitude):
    """Gait cycles per second of the walk cycle at this amplitude, as active_hpe.human.motion walks it
    (amplitude = speed / nominal speed, the stride shortening with the speed down to half of it)."""
    return NOMINAL_SPEED * amplitude / (NOMINAL_STRIDE * max(amplitude, 0.5))


@dataclass(frozen=True)
class PoseMotion:
    """The person's motion around a sampled pose, for clips that end on it: spec_at(dt) is the pose dt
    seconds from the sample (dt <= 0 before it) and spec_at(0) is the sample's own pose.

    walk / turn follow the gait cycle at the sampled amplitude, gestures their own time course (a wave
    waves; a held pose stays still); random and reach poses have no motion of their own and are held.
    """
    source: str
    held: PoseSpec = None         # random / reach: the pose itself
    time: float = 0.0             # gait phase (walk / turn) or gesture time (s) of the sample
    amplitude: float = 1.0
    lean: float = 0.0
    jitter: Jitter = None

    def spec_at(self, dt):
        if self.held is not None:
            return self.held
        if self.source in ("walk", "turn"):
            spec = walking((self.time + dt * gait_cadence(self.amplitude)) % 1.0, amplitude=self.amplitude,
                           lean=self.lean)
        else:
            spec = GESTURES[self.source](self.time + dt)
        return self.jitter.apply(spec)


@dataclass(frozen=True)
class PoseSample:
    pose_index: int
    source: str
    spec: PoseSpec           # = motion.spec_at(0)
    motion: PoseMotion
    body_shape: int
    appearance_seed: int
    heading: float           # rad, world yaw the person faces
    camera_distance: float   # m
    lighting: Lighting
    background: Background


def _lighting(rng, config):
    elevation = _uniform_deg(rng, config.sun_elevation_deg)
    azimuth = rng.uniform(0.0, 2.0 * np.pi)
    travel = -np.array([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
    sun = np.clip(np.asarray(Lighting.sun_color) * rng.uniform(*config.sun_intensity), 0.0, 1.0)
    ambient = np.clip(rng.uniform(*config.ambient_intensity) * rng.uniform(0.9, 1.1, 3), 0.0, 1.0)
    return Lighting(light_direction=tuple(travel), sun_color=tuple(sun), ambient_color=tuple(ambient))


def _background(rng, config):
    ground = np.asarray(GROUND_PALETTES[rng.integers(len(GROUND_PALETTES))]) * rng.uniform(0.85, 1.15, 3)
    other = ground * rng.uniform(1.05, 1.25)
    zenith = np.asarray(Background.zenith_color) * rng.uniform(0.8, 1.15, 3)
    horizon = np.asarray(Background.horizon_color) * rng.uniform(0.85, 1.08, 3)
    clip = lambda c: tuple(np.clip(c, 0.0, 1.0))   # noqa: E731
    return Background(zenith_color=clip(zenith), horizon_color=clip(horizon), ground_color_a=clip(ground),
                      ground_color_b=clip(other), checker_size=float(rng.uniform(*config.checker_size)))


class PoseSampler:
    def __init__(self, config, seed, num_body_shapes):
        config.validate()
        if num_body_shapes < 1:
            raise ValueError(f"PoseSampler: need at least one body shape, got {num_body_shapes}")
        self.config = config
        self.seed = int(seed)
        self.num_body_shapes = int(num_body_shapes)
        self._sources = tuple(config.source_weights)
        weights = np.array([config.source_weights[s] for s in self._sources], dtype=np.float64)
        self._probabilities = weights / weights.sum()

    def rng(self, pose_index):
        return np.random.default_rng(np.random.SeedSequence([self.seed, int(pose_index)]))

    def motion_for(self, rng, source):
        if source == "random":
            return PoseMotion(source, held=random_pose(rng, self.config.standing_leg_probability))
        if source == "reach":
            return PoseMotion(source, held=reach_pose(rng))
        if source in ("walk", "turn"):
            lean = rng.uniform(-0.15, 0.15) if source == "turn" else 0.0
            phase, amplitude = rng.uniform(), rng.uniform(0.4, 1.0)
            timing = dict(time=phase, amplitude=amplitude, lean=lean)
            spec = walking(phase, amplitude=amplitude, lean=lean)
        else:
            time = rng.uniform(0.0, 2.0)
            spec, timing = GESTURES[source](time), dict(time=time)
        return PoseMotion(source, jitter=draw_jitter(rng, spec.directions, self.config.library_jitter_deg), **timing)

    def sample(self, pose_index):
        rng = self.rng(pose_index)
        source = self._sources[rng.choice(len(self._sources), p=self._probabilities)]
        motion = self.motion_for(rng, source)
        return PoseSample(pose_index=int(pose_index), source=source, spec=motion.spec_at(0.0), motion=motion,
                          body_shape=int(rng.integers(self.num_body_shapes)),
                          appearance_seed=int(rng.integers(2**31 - 1)),
                          heading=float(rng.uniform(0.0, 2.0 * np.pi)),
                          camera_distance=float(rng.uniform(self.config.distance_min, self.config.distance_max)),
                          lighting=_lighting(rng, self.config), background=_background(rng, self.config))

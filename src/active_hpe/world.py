"""The world description the simulator writes beside its OctoMap (format owned by src/sim).

Format version 1, as documented in src/sim/README.md and include/active_hpe/sim/world_description.h:

    format_version: 1
    world: dense                                 # name of the setting that made it
    seed: 3
    frame_id: world
    ground: {size_x: 30.0, size_y: 30.0, z: 0.0} # flat ground; the generated area, centred on the origin
    trunks: [[x, y, radius, height], ...]        # vertical cylinders standing on z = 0 (m)
    canopies: [[x, y, z, radius], ...]           # spheres of foliage (m)
    person_start: [x, y, yaw]
    person_path: [[x0, y0], [x1, y1]]            # a straight corridor kept free for the person
    path_half_width: 1.5
    clearing_radius: 3.0
    drone_start: [x, y, z, yaw]
    octomap: world.bt                            # relative to the YAML file
    octomap_resolution: 0.1

Every key is optional here (defaults below) and unknown keys are ignored, as the format asks of readers.
"""

import os
from dataclasses import dataclass, field
from typing import Optional, Tuple

import numpy as np
import yaml

FORMAT_VERSION = 1


def _rows(value, columns, name):
    """A (K, columns) float64 array from a list of rows, validated finite."""
    array = np.asarray(value if value is not None else [], dtype=np.float64)
    if array.size == 0:
        return np.zeros((0, columns))
    if array.ndim != 2 or array.shape[1] != columns:
        raise ValueError(f"World.{name} must be a list of rows of {columns} numbers, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"World.{name} contains a non-finite number")
    return array


def _vector(value, size, name):
    """A tuple of `size` finite floats, or None for None."""
    if value is None:
        return None
    vector = np.asarray(value, dtype=np.float64).ravel()
    if vector.shape != (size,) or not np.all(np.isfinite(vector)):
        raise ValueError(f"World.{name} must be {size} finite numbers, got {value}")
    return tuple(float(v) for v in vector)


@dataclass(frozen=True)
class Ground:
    size_x: float = 30.0   # m: the generated area, centred on the origin (the plane itself is unbounded)
    size_y: float = 30.0
    z: float = 0.0         # height of the flat ground plane

    def validate(self):
        for name in ("size_x", "size_y"):
            if not getattr(self, name) > 0:
                raise ValueError(f"World.ground.{name} must be > 0, got {getattr(self, name)}")
        if not np.isfinite(self.z):
            raise ValueError(f"World.ground.z must be finite, got {self.z}")


@dataclass(frozen=True)
class World:
    trunks: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))    # (K, 4): x, y, radius, height
    canopies: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))  # (K, 4): x, y, z, radius
    ground: Ground = field(default_factory=Ground)
    person_start: Optional[Tuple[float, float, float]] = None                # x, y, yaw
    person_path: Optional[Tuple[float, float, float, float]] = None          # x0, y0, x1, y1
    path_half_width: float = 0.0
    clearing_radius: float = 0.0
    drone_start: Optional[Tuple[float, float, float, float]] = None          # x, y, z, yaw
    octomap_path: Optional[str] = None                                       # absolute, or None
    octomap_resolution: float = 0.1
    name: str = "custom"
    seed: int = 0

    def __post_init__(self):
        object.__setattr__(self, "trunks", _rows(self.trunks, 4, "trunks"))
        object.__setattr__(self, "canopies", _rows(self.canopies, 4, "canopies"))
        object.__setattr__(self, "person_start", _vector(self.person_start, 3, "person_start"))
        object.__setattr__(self, "person_path", _vector(self.person_path, 4, "person_path"))
        object.__setattr__(self, "drone_start", _vector(self.drone_start, 4, "drone_start"))
        self.validate()

    def validate(self):
        if np.any(self.trunks[:, 2] <= 0) or np.any(self.trunks[:, 3] <= 0):
            raise ValueError("World.trunks: every radius and height must be > 0")
        if np.any(self.canopies[:, 3] <= 0):
            raise ValueError("World.canopies: every radius must be > 0")
        self.ground.validate()
        for name in ("path_half_width", "clearing_radius"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"World.{name} must be >= 0, got {getattr(self, name)}")
        if not self.octomap_resolution > 0:
            raise ValueError(f"World.octomap_resolution must be > 0, got {self.octomap_resolution}")

    @classmethod
    def from_trunks(cls, trunks, canopies=(), **kwargs):
        """A world from rows [x, y, radius, height] (and optional canopies [x, y, z, radius])."""
        return cls(trunks=trunks, canopies=canopies, **kwargs)

    @classmethod
    def from_dict(cls, description, base_directory="."):
        """From the parsed YAML mapping (see the module docstring); relative paths from base_directory."""
        if not isinstance(description, dict):
            raise ValueError(f"a world description must be a mapping, got {type(description).__name__}")
        version = description.get("format_version", FORMAT_VERSION)
        if version != FORMAT_VERSION:
            raise ValueError(f"World format_version {version} is not supported (this reader knows {FORMAT_VERSION})")
        ground = description.get("ground") or {}
        if not isinstance(ground, dict):
            raise ValueError("World.ground must be a mapping")
        path = description.get("person_path")
        octomap = description.get("octomap")
        return cls(
            trunks=description.get("trunks"),
            canopies=description.get("canopies"),
            ground=Ground(**{k: float(v) for k, v in ground.items() if k in Ground.__dataclass_fields__}),
            person_start=description.get("person_start"),
            person_path=None if path is None else _rows(path, 2, "person_path")[:2].ravel(),
            path_half_width=float(description.get("path_half_width", 0.0)),
            clearing_radius=float(description.get("clearing_radius", 0.0)),
            drone_start=description.get("drone_start"),
            octomap_path=None if octomap is None else os.path.join(base_directory, str(octomap)),
            octomap_resolution=float(description.get("octomap_resolution", 0.1)),
            name=str(description.get("world", "custom")),
            seed=int(description.get("seed", 0)))


def load_world(path):
    """Reads a world description YAML file; ValueError naming the file and the problem."""
    with open(path, "r", encoding="utf-8") as stream:
        try:
            return World.from_dict(yaml.safe_load(stream), os.path.dirname(os.path.abspath(path)))
        except (ValueError, TypeError) as error:
            raise ValueError(f"{path}: {error}") from error

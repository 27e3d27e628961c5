"""External multi-view captures -> dataset records: the paper's data path, usable with real captures.

A capture is a folder of images of ONE pose at one instant (a NeRF/HumanNeRF render, a calibrated
camera array) with a NeRF-convention `transforms.json`:

    {"camera_angle_x": 0.69,                       # or fl_x, fl_y, cx, cy (pixel edges at integers,
     "w": 640, "h": 480,                           #  as instant-ngp / nerfstudio write them)
     "frames": [{"file_path": "images/r_000.png",
                 "transform_matrix": [[...4 x 4 camera-to-world, OpenGL axes: x right, y up, z back]]},
                ...]}

Per-frame keys (fl_x, w, ...) override the top-level ones. 2-D keypoints come from a JSON file
{file_path: [[x, y, confidence] x 17 (COCO) or 18 (with neck)], ...} in pixels (centre of the first
pixel = 0): `annotations` (hand labels, used to triangulate the ground truth) and `estimates` (the HPE
output to score); without estimates the HPE runs on the images, without annotations the skeleton is
triangulated from the estimates (robust weighting discards their gross errors).
Each view is assigned to the nearest cell of the hemisphere grid (azimuth relative to the facing
direction of the triangulated skeleton, absolute elevation); cells without a view stay NaN.
"""

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..camera import PinholeCamera, transform_points
from ..hemisphere import HemisphereGrid
from ..keypoints import LEFT_HIP, LEFT_SHOULDER, NUM_COCO, NUM_KEYPOINTS, RIGHT_HIP, RIGHT_SHOULDER, with_neck
from ..render.projection import invert_transform
from .dataset import PoseRecord
from .render_task import torso_centre
from .scoring import score_views
from .triangulation import TriangulationConfig, projection_matrices, triangulate

IMPORT_VERSION = "import-1"
VISIBILITY_UNKNOWN = 0        # msg/Keypoints2D.msg: no depth to tell occlusion in a capture
VISIBILITY_OUT_OF_IMAGE = 4
# OpenGL camera axes (x right, y up, z backward) -> optical (x right, y down, z forward).
OPENGL_TO_OPTICAL = np.diag([1.0, -1.0, -1.0, 1.0])
UP_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass
class ImportConfig:
    grid: HemisphereGrid = field(default_factory=HemisphereGrid)
    up: str = "z"                            # world up axis of the capture (NeRF Blender scenes: z)
    azimuth_tolerance_deg: float = 7.5       # a view further than this from every cell is not used
    elevation_tolerance_deg: float = 10.0
    triangulation: TriangulationConfig = field(default_factory=TriangulationConfig)

    def validate(self):
        if self.up not in UP_AXES:
            raise ValueError(f"ImportConfig.up must be one of {sorted(UP_AXES)}, got {self.up!r}")
        for name in ("azimuth_tolerance_deg", "elevation_tolerance_deg"):
            if not 0 < getattr(self, name) <= 90:
                raise ValueError(f"ImportConfig.{name} must be in (0, 90], got {getattr(self, name)}")
        self.triangulation.validate()


@dataclass(frozen=True)
class CaptureView:
    file_path: str
    camera: PinholeCamera
    T_world_camera: np.ndarray   # 4x4, optical frame


def _frame_camera(transforms, frame):
    merged = {**transforms, **frame}
    width, height = merged.get("w"), merged.get("h")
    if width is None or height is None:
        raise ValueError(f"frame {frame.get('file_path')!r}: transforms.json needs the image size w and h")
    if "fl_x" in merged:
        fx = float(merged["fl_x"])
        fy = float(merged.get("fl_y", fx))
        # instant-ngp / nerfstudio put pixel edges at integers; this project puts pixel centres there.
        cx = float(merged.get("cx", width / 2.0)) - 0.5
        cy = float(merged.get("cy", height / 2.0)) - 0.5
    elif "camera_angle_x" in merged:
        fx = fy = 0.5 * width / np.tan(0.5 * float(merged["camera_angle_x"]))
        # The original NeRF casts the ray of pixel index i through (i - W / 2) / f.
        cx, cy = width / 2.0, height / 2.0
    else:
        raise ValueError(f"frame {frame.get('file_path')!r}: no focal length (fl_x or camera_angle_x)")
    return PinholeCamera(width=int(width), height=int(height), fx=fx, fy=fy, cx=cx, cy=cy)


def read_transforms(path):
    """CaptureViews of a NeRF-convention transforms.json."""
    with open(path, "r", encoding="utf-8") as stream:
        transforms = json.load(stream)
    frames = transforms.pop("frames", None)
    if not frames:
        raise ValueError(f"{path}: no frames")
    views = []
    for frame in frames:
        T = np.asarray(frame.get("transform_matrix"), dtype=np.float64)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValueError(f"{path}: frame {frame.get('file_path')!r} needs a finite 4x4 transform_matrix")
        camera = _frame_camera(transforms, {k: v for k, v in frame.items() if k != "transform_matrix"})
        views.append(CaptureView(str(frame["file_path"]), camera, T @ OPENGL_TO_OPTICAL))
    return views


def _as_schema(rows, where):
    """(18, 2) pixels and (18,) confidences from [[x, y, c], ...] of 17 or 18 keypoints."""
    rows = np.asarray(rows, dtype=np.float64)
    if rows.ndim != 2 or rows.shape[1] != 3 or rows.shape[0] not in (NUM_COCO, NUM_KEYPOINTS):
        raise ValueError(f"{where}: expected 17 or 18 rows of [x, y, confidence], got shape {rows.shape}")
    xy, confidence = rows[:NUM_COCO, :2], np.clip(np.nan_to_num(rows[:NUM_COCO, 2]), 0.0, 1.0)
    missing = (confidence <= 0) | ~np.all(np.isfinite(xy), axis=1)
    xy[missing], confidence[missing] = np.nan, 0.0
    return with_neck(xy, confidence)


def read_keypoints(path, views):
    """(V, 18, 2), (V, 18) from a keypoint JSON file {file_path: rows}; views it lacks are missing."""
    with open(path, "r", encoding="utf-8") as stream:
        table = json.load(stream)
    xy, confidence = np.full((len(views), NUM_KEYPOINTS, 2), np.nan), np.zeros((len(views), NUM_KEYPOINTS))
    for v, view in enumerate(views):
        if view.file_path in table:
            xy[v], confidence[v] = _as_schema(table[view.file_path], f"{path}: {view.file_path}")
    return xy, confidence


def estimate_keypoints(folder, views, estimator):
    """Runs an HPE (estimate(rgb) -> (xy, confidence)) on every image of the capture."""
    import cv2

    xy, confidence = np.full((len(views), NUM_KEYPOINTS, 2), np.nan), np.zeros((len(views), NUM_KEYPOINTS))
    for v, view in enumerate(views):
        candidates = [Path(folder) / view.file_path] + [Path(folder) / (view.file_path + s) for s in (".png", ".jpg")]
        image_path = next((p for p in candidates if p.exists()), None)
        image = cv2.imread(str(image_path)) if image_path else None
        if image is None:
            raise ValueError(f"{folder}: cannot read the image of frame {view.file_path!r}")
        xy[v], confidence[v] = estimator.estimate(cv2.cvtColor(image, cv2.COLOR_BGR2RGB))
    return xy, confidence


def body_frame(skeleton, up):
    """(origin, forward, left) of a triangulated skeleton: forward = left x up, horizontal."""
    up = np.asarray(up, dtype=np.float64)
    left = (skeleton[LEFT_SHOULDER] - skeleton[RIGHT_SHOULDER]) + (skeleton[LEFT_HIP] - skeleton[RIGHT_HIP])
    left -= (left @ up) * up
    if not (np.all(np.isfinite(left)) and np.linalg.norm(left) > 1e-6):
        raise ValueError("the skeleton's shoulders and hips are not all triangulated: no facing direction")
    left /= np.linalg.norm(left)
    forward = np.cross(left, up)
    hips = 0.5 * (skeleton[LEFT_HIP] + skeleton[RIGHT_HIP])
    lowest = np.nanmin(skeleton @ up)
    origin = hips - (hips @ up - lowest) * up
    return origin, forward, left


def assign_cells(grid, centre, forward, left, up, camera_positions, azimuth_tolerance, elevation_tolerance):
    """{(a, e): view index} of the view nearest each grid cell, within the tolerances (rad)."""
    best = {}
    for v, position in enumerate(camera_positions):
        d = position - centre
        azimuth = np.arctan2(d @ left, d @ forward) % (2.0 * np.pi)
        elevation = np.arcsin(np.clip((d @ up) / np.linalg.norm(d), -1.0, 1.0))
        a = int(np.rint(azimuth / grid.azimuth_step)) % grid.num_azimuth
        e = int(np.argmin(np.abs(grid.elevations - elevation)))
        da = abs((azimuth - a * grid.azimuth_step + np.pi) % (2.0 * np.pi) - np.pi)
        de = abs(elevation - grid.elevations[e])
        if da <= azimuth_tolerance and de <= elevation_tolerance:
            offset = np.hypot(da, de)
            if (a, e) not in best or offset < best[(a, e)][1]:
                best[(a, e)] = (v, offset)
    return {cell: v for cell, (v, _) in best.items()}


def import_capture(views, estimates, annotations, config, pose_id):
    """A PoseRecord from one capture: views, HPE estimates ((V, 18, 2), (V, 18)) and optional annotations."""
    config.validate()
    grid = config.grid
    up = np.asarray(UP_AXES[config.up])
    source_xy, source_confidence = annotations if annotations is not None else estimates
    P = np.array([projection_matrices(v.camera.matrix, v.T_world_camera[None])[0] for v in views])
    triangulated = triangulate(P, source_xy[:, :NUM_COCO], source_confidence[:, :NUM_COCO], config.triangulation)
    skeleton, _ = with_neck(triangulated.points, np.where(np.isfinite(triangulated.points[:, 0]), 1.0, 0.0))
    origin, forward, left = body_frame(skeleton, up)
    centre = torso_centre(skeleton)
    positions = np.array([v.T_world_camera[:3, 3] for v in views])
    cells = assign_cells(grid, centre, forward, left, up, positions, np.radians(config.azimuth_tolerance_deg),
                         np.radians(config.elevation_tolerance_deg))
    if not cells:
        raise ValueError("no view of the capture falls into a cell of the hemisphere grid")
    shape = grid.shape
    keypoints, gt = np.full(shape + (NUM_KEYPOINTS, 2), np.nan), np.full(shape + (NUM_KEYPOINTS, 2), np.nan)
    confidence = np.zeros(shape + (NUM_KEYPOINTS,))
    visibility = np.zeros(shape + (NUM_KEYPOINTS,), np.uint8)
    for cell, v in cells.items():
        view = views[v]
        gt[cell] = view.camera.project(transform_points(invert_transform(view.T_world_camera), skeleton))
        inside = np.all(np.isfinite(gt[cell]), axis=1)
        inside[inside] = view.camera.contains(gt[cell][inside])
        visibility[cell] = np.where(inside, VISIBILITY_UNKNOWN, VISIBILITY_OUT_OF_IMAGE)
        keypoints[cell], confidence[cell] = estimates[0][v], estimates[1][v]
    errors, bbox = score_views(gt, keypoints, confidence)
    # The skeleton in the human frame (x forward, y left, z up, origin on the ground under the pelvis).
    rotation = np.stack([forward, left, up])
    distance = float(np.mean([np.linalg.norm(positions[v] - centre) for v in cells.values()]))
    return PoseRecord(pose_id=int(pose_id), keypoints=keypoints, confidence=confidence, gt_keypoints=gt,
                      visibility=visibility, errors=errors, bbox_size=bbox, camera_distance=distance,
                      pose_source="import", body_shape=-1, keypoints_3d=(skeleton - origin) @ rotation.T)

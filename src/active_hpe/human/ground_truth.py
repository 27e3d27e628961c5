"""Ground-truth 2-D keypoints of the person in a rendered image, with per-keypoint visibility.

A keypoint is a joint centre inside the body, so it is visible when the first surface along its pixel's
ray lies no nearer than the body's own thickness around that joint; nearer surfaces hide it, and the
mesh mask tells whether they are the person's (self-occlusion) or the scene's (a trunk, the ground).
"""

from functools import lru_cache

import numpy as np

from ..camera import transform_points
from ..keypoints import NUM_KEYPOINTS
from ..render.projection import invert_transform
from .body import default_body_model

# msg/Keypoints2D.msg
VISIBILITY_VISIBLE = 1
VISIBILITY_SELF_OCCLUDED = 2
VISIBILITY_OCCLUDED = 3
VISIBILITY_OUT_OF_IMAGE = 4

# A joint lies deeper under the surface along an oblique ray than its nearest-surface distance says
# (torso cross-sections are ellipses): scale that distance, plus a margin for depth discretisation.
DEPTH_SCALE = 1.5
DEPTH_MARGIN = 0.03   # m
WINDOW = 1            # pixels each side of the keypoint's pixel that may show it


@lru_cache(maxsize=None)
def keypoint_depth_tolerance():
    """(18,) how far behind the visible surface each keypoint may lie and still be seen (m)."""
    body = default_body_model()
    depth = np.zeros(NUM_KEYPOINTS)
    for shape in range(body.num_shapes):
        rest = body.rest_vertices(shape)
        keypoints = body.regress_keypoints(rest)
        nearest = np.array([np.min(np.linalg.norm(rest - k, axis=1)) for k in keypoints])
        depth = np.maximum(depth, nearest)
    return DEPTH_SCALE * depth + DEPTH_MARGIN


def ground_truth_keypoints(keypoints_world, T_world_camera, camera, depth, mask, person_mask_id):
    """Pixels and visibility of the person's 3-D keypoints in one rendered image.

    keypoints_world (18, 3); T_world_camera 4x4 (optical frame); camera a PinholeCamera; depth (H, W)
    metres along optical z, 0 = no return; mask (H, W) the renderer's mesh ids; person_mask_id the
    person's id. Returns (xy (18, 2) float64, NaN for points behind the camera; visibility (18,) uint8,
    the VISIBILITY_* values of msg/Keypoints2D.msg).
    """
    keypoints_world = np.asarray(keypoints_world, dtype=np.float64)
    if keypoints_world.shape != (NUM_KEYPOINTS, 3):
        raise ValueError(f"expected ({NUM_KEYPOINTS}, 3) keypoints, got {keypoints_world.shape}")
    depth, mask = np.asarray(depth), np.asarray(mask)
    if depth.shape != (camera.height, camera.width) or mask.shape != depth.shape:
        raise ValueError(f"depth {depth.shape} and mask {mask.shape} must be ({camera.height}, {camera.width})")
    points = transform_points(invert_transform(T_world_camera), keypoints_world)
    xy = camera.project(points)
    visibility = np.full(NUM_KEYPOINTS, VISIBILITY_OUT_OF_IMAGE, dtype=np.uint8)
    inside = np.all(np.isfinite(xy), axis=1)
    inside[inside] = camera.contains(xy[inside])
    tolerance = keypoint_depth_tolerance()
    for k in np.flatnonzero(inside):
        u, v = (int(c) for c in np.rint(xy[k]))
        rows = slice(max(v - WINDOW, 0), v + WINDOW + 1)
        cols = slice(max(u - WINDOW, 0), u + WINDOW + 1)
        window = depth[rows, cols]
        seen = np.any((window <= 0) | (window >= points[k, 2] - tolerance[k]))
        if seen:
            visibility[k] = VISIBILITY_VISIBLE
        elif mask[v, u] == person_mask_id:
            visibility[k] = VISIBILITY_SELF_OCCLUDED
        else:
            visibility[k] = VISIBILITY_OCCLUDED
    return xy, visibility

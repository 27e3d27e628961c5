"""The matrices that turn a pinhole camera and a sun into OpenGL clip space (pure numpy).

The camera's view space is its OPTICAL frame (z forward, x right, y down), not OpenGL's (z backward,
y up): the projection below maps it straight to clip space with w = z, so the rendered pixel (u, v)
matches PinholeCamera.project exactly (pixel centres at integer coordinates, the OpenCV / ROS
convention). Image row v goes to framebuffer row v: OpenGL reads rows back from its row 0 first, so
the image comes out top row first with no flip. The price is a mirrored winding: faces that wind
counter-clockwise in the world wind clockwise in this framebuffer.
"""

import numpy as np


def optical_projection(camera, near, far):
    """4x4 clip-from-optical matrix of a pinhole camera; depth in [-1, 1] over [near, far]."""
    if not 0 < near < far:
        raise ValueError(f"need 0 < near < far, got near={near}, far={far}")
    w, h = camera.width, camera.height
    projection = np.zeros((4, 4))
    # x_ndc = 2 (u + 0.5) / W - 1 with u = fx x / z + cx, and the same for y and v.
    projection[0, 0] = 2.0 * camera.fx / w
    projection[0, 2] = 2.0 * (camera.cx + 0.5) / w - 1.0
    projection[1, 1] = 2.0 * camera.fy / h
    projection[1, 2] = 2.0 * (camera.cy + 0.5) / h - 1.0
    projection[2, 2] = (far + near) / (far - near)
    projection[2, 3] = -2.0 * far * near / (far - near)
    projection[3, 2] = 1.0
    return projection


def invert_transform(T):
    """Inverse of a 4x4 rigid transform."""
    T = np.asarray(T, dtype=np.float64)
    inverse = np.eye(4)
    inverse[:3, :3] = T[:3, :3].T
    inverse[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return inverse


def validate_pose(T_world_camera):
    """A finite 4x4 rigid transform as float64, or ValueError."""
    T = np.asarray(T_world_camera, dtype=np.float64)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise ValueError(f"T_world_camera must be a finite 4x4 matrix, got shape {T.shape}")
    rotation = T[:3, :3]
    if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-4) or np.linalg.det(rotation) < 0 or \
            not np.allclose(T[3], [0, 0, 0, 1]):
        raise ValueError("T_world_camera must be a rigid transform (a rotation, not a mirror; last row 0 0 0 1)")
    return T


def sun_view(light_direction):
    """4x4 rigid transform from world to the sun's frame: x, y across the light, z along it."""
    forward = np.asarray(light_direction, dtype=np.float64)
    forward = forward / np.linalg.norm(forward)
    helper = np.array([1.0, 0.0, 0.0]) if abs(forward[2]) > 0.9 else np.array([0.0, 0.0, 1.0])
    right = np.cross(forward, helper)
    right /= np.linalg.norm(right)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = right, np.cross(right, forward), forward
    return view


# Receivers lie further along the light than the casters that shadow them (down to the ground): the
# depth range reaches this far beyond the deepest caster.
RECEIVER_DEPTH_MARGIN = 1000.0   # m


def sun_clip_from_world(light_direction, caster_points, margin):
    """4x4 clip-from-world orthographic matrix of a directional sun fitted to a set of casters.

    In the sun's frame a caster and its shadow share x and y, so a box around the casters' x, y
    (plus margin, m) holds every shadow they cast; along z it spans from just before the first caster to
    RECEIVER_DEPTH_MARGIN beyond the last.
    """
    view = sun_view(light_direction)
    points = np.asarray(caster_points, dtype=np.float64) @ view[:3, :3].T
    low = points.min(axis=0) - [margin, margin, margin]
    high = points.max(axis=0) + [margin, margin, RECEIVER_DEPTH_MARGIN]
    ortho = np.eye(4)
    ortho[:3, :3] = np.diag(2.0 / (high - low))
    ortho[:3, 3] = -(high + low) / (high - low)
    return ortho @ view


def spheres_in_view(camera, near, far, centres_camera, radii):
    """True for the spheres (centres in the optical frame, radii) that may touch the view frustum."""
    c = np.atleast_2d(np.asarray(centres_camera, dtype=np.float64))
    r = np.asarray(radii, dtype=np.float64)
    x, y, z = c[:, 0], c[:, 1], c[:, 2]
    # Side planes through the optical centre and the outer edges of the border pixels.
    left, right = (camera.cx + 0.5) / camera.fx, (camera.width - 0.5 - camera.cx) / camera.fx
    top, bottom = (camera.cy + 0.5) / camera.fy, (camera.height - 0.5 - camera.cy) / camera.fy
    inside = (z > near - r) & (z < far + r)
    inside &= (x + left * z) / np.hypot(1.0, left) > -r
    inside &= (right * z - x) / np.hypot(1.0, right) > -r
    inside &= (y + top * z) / np.hypot(1.0, top) > -r
    inside &= (bottom * z - y) / np.hypot(1.0, bottom) > -r
    return inside

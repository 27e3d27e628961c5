"""A picture of the perception field (the paper's Fig. 5): arrows on a hemisphere around the person,
pointing at them from every view, coloured green (low predicted error) to red (high)."""

import cv2
import numpy as np

from .overlay import error_colour

CAMERA_COLOUR = (255, 128, 0)     # BGR
RING_COLOUR = (90, 90, 90)
BEST_COLOUR = (255, 255, 255)


class HemisphereView:
    """Orthographic view of the subject's surroundings from (view_azimuth, view_elevation), in the
    camera-relative frame: x towards the camera that took the image, z up."""

    def __init__(self, size=480, view_azimuth_deg=-50.0, view_elevation_deg=30.0, radius=1.0):
        self.size = size
        az, el = np.radians(view_azimuth_deg), np.radians(view_elevation_deg)
        self.right = np.array([-np.sin(az), np.cos(az), 0.0])
        self.up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
        self.towards_viewer = np.cross(self.right, self.up)
        self.scale = 0.36 * size / radius
        self.centre = np.array([0.45 * size, 0.6 * size])

    def pixels(self, points):
        points = np.atleast_2d(points)
        return np.column_stack([points @ self.right, -(points @ self.up)]) * self.scale + self.centre

    def depth(self, points):
        return np.atleast_2d(points) @ self.towards_viewer


def _pt(p):
    return tuple(int(round(v)) for v in p)


def draw_field(grid, errors, elevation=None, best_cells=(), size=480):
    """BGR picture (size x size) of a camera-relative (A, E) field; errors are coloured relative to the
    field's own range (what matters to the planner is which views are better). elevation (rad): where
    the camera was, drawn as a marker at azimuth 0."""
    errors = np.asarray(errors, dtype=np.float64)
    view = HemisphereView(size)
    image = np.full((size, size, 3), 30, np.uint8)
    circle = np.linspace(0.0, 2.0 * np.pi, 73)
    for el in grid.elevations:
        ring = np.column_stack([np.cos(el) * np.cos(circle), np.cos(el) * np.sin(circle), np.full_like(circle, np.sin(el))])
        cv2.polylines(image, [np.round(view.pixels(ring)).astype(np.int32)], False, RING_COLOUR, 1, cv2.LINE_AA)
    cv2.line(image, _pt(view.pixels([0, 0, 0])[0]), _pt(view.pixels([0, 0, 0.35])[0]), (200, 200, 200), 3)
    low, high = errors.min(), errors.max()
    normalised = (errors - low) / (high - low) if high > low else np.zeros_like(errors)
    directions = grid.directions()
    cells = [(a, e) for a in range(grid.num_azimuth) for e in range(grid.num_elevation)]
    cells.sort(key=lambda c: view.depth(directions[c])[0])   # far ones first
    best = {(c % grid.num_azimuth, c // grid.num_azimuth) for c in best_cells if c >= 0}
    for a, e in cells:
        tail, head = view.pixels([directions[a, e], 0.7 * directions[a, e]])
        cv2.arrowedLine(image, _pt(tail), _pt(head), error_colour(normalised[a, e]), 2, cv2.LINE_AA, tipLength=0.35)
        if (a, e) in best:
            cv2.circle(image, _pt(tail), 7, BEST_COLOUR, 1, cv2.LINE_AA)
    if elevation is not None and np.isfinite(elevation):
        camera = view.pixels([np.cos(elevation) * 1.15, 0.0, np.sin(elevation) * 1.15])[0]
        cv2.drawMarker(image, _pt(camera), CAMERA_COLOUR, cv2.MARKER_TRIANGLE_UP, 14, 2)
        cv2.putText(image, "camera", _pt(camera + [-20, 22]), cv2.FONT_HERSHEY_SIMPLEX, 0.45, CAMERA_COLOUR, 1, cv2.LINE_AA)
    cv2.putText(image, f"predicted error {low:.2f} (green) .. {high:.2f} (red)", (8, size - 12),
                cv2.FONT_HERSHEY_SIMPLEX, 0.45, (220, 220, 220), 1, cv2.LINE_AA)
    return image

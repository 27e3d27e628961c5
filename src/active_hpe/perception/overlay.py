"""The video overlay for rviz: the estimated skeleton and the best view the field suggests."""

import cv2
import numpy as np

from ..keypoints import SKELETON_EDGES, missing_mask

BONE_COLOUR = (0, 255, 255)      # BGR
JOINT_COLOUR = (0, 0, 255)
TEXT_COLOUR = (255, 255, 255)


def error_colour(value):
    """BGR from green (0) through yellow to red (1), for errors normalised to [0, 1]."""
    value = float(np.clip(value, 0.0, 1.0))
    return (0, int(round(255 * min(1.0, 2.0 * (1.0 - value)))), int(round(255 * min(1.0, 2.0 * value))))


def cell_description(grid, cell, errors):
    """"az +45 el 20: 0.12" of a flat cell index (e * A + a) of a camera-relative field."""
    a, e = cell % grid.num_azimuth, cell // grid.num_azimuth
    azimuth = np.degrees(a * grid.azimuth_step)
    azimuth = azimuth - 360.0 if azimuth > 180.0 else azimuth
    return f"az {azimuth:+.0f} el {grid.elevations_deg[e]:.0f}: {errors[a, e]:.2f}"


def draw_skeleton(bgr, xy, confidence):
    """Draws bones and joints of the detected keypoints onto bgr (in place)."""
    missing = missing_mask(xy, confidence)
    for i, j in SKELETON_EDGES:
        if not (missing[i] or missing[j]):
            cv2.line(bgr, tuple(int(round(v)) for v in xy[i]), tuple(int(round(v)) for v in xy[j]),
                     BONE_COLOUR, 2, cv2.LINE_AA)
    for i in np.flatnonzero(~missing):
        cv2.circle(bgr, tuple(int(round(v)) for v in xy[i]), 3, JOINT_COLOUR, -1, cv2.LINE_AA)
    return bgr


def draw_overlay(rgb, result, grid):
    """A BGR copy of the image with the skeleton and a line of text: the best and second-best views
    (azimuth relative to the camera, elevation, predicted error) or why there is no field."""
    bgr = np.ascontiguousarray(rgb[..., ::-1])
    draw_skeleton(bgr, result.xy, result.confidence)
    if result.valid:
        text = (f"best {cell_description(grid, result.best_cell, result.errors)} | "
                f"2nd {cell_description(grid, result.second_best_cell, result.errors)} | "
                f"here {result.errors[0, int(np.argmin(np.abs(grid.elevations - result.elevation)))]:.2f}")
    else:
        text = f"no field: {result.status}"
    cv2.putText(bgr, text, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(bgr, text, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, TEXT_COLOUR, 1, cv2.LINE_AA)
    return bgr

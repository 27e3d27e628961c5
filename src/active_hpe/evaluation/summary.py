"""The summary of a run: HPE accuracy, perception coverage, flight safety and replanning times."""

import math

import numpy as np

from .run_log import RunLog


def clearance_to_world(positions, world):
    """Distance (m) of each drone position (N, 3) to the nearest surface of the world's true
    obstacles: trunks (vertical cylinders on z = 0, counted only below their top) and canopies
    (spheres). inf where there is no obstacle."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    clearance = np.full(len(p), np.inf)
    if len(world.trunks):
        t = world.trunks
        radial = np.hypot(p[:, None, 0] - t[None, :, 0], p[:, None, 1] - t[None, :, 1]) - t[None, :, 2]
        above_top = p[:, None, 2] - t[None, :, 3]
        # Below the top: the side surface; above it: the distance to the top disc.
        to_trunk = np.where(above_top <= 0, radial, np.hypot(np.maximum(radial, 0.0), above_top))
        clearance = np.minimum(clearance, to_trunk.min(axis=1))
    if len(world.canopies):
        c = world.canopies
        to_canopy = np.linalg.norm(p[:, None, :] - c[None, :, :3], axis=2) - c[None, :, 3]
        clearance = np.minimum(clearance, to_canopy.min(axis=1))
    return clearance


def _count_entries(flags):
    """Number of runs of True in a boolean sequence (separate collisions, not samples)."""
    flags = np.asarray(flags, dtype=bool)
    if flags.size == 0:
        return 0
    return int(flags[0]) + int(np.count_nonzero(flags[1:] & ~flags[:-1]))


def _finite_mean(values):
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else float("nan")


def _percentiles(values):
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return {"count": 0, "median": float("nan"), "p95": float("nan"), "p99": float("nan"), "max": float("nan")}
    median, p95, p99 = np.percentile(values, [50, 95, 99])
    return {"count": int(values.size), "median": float(median), "p95": float(p95), "p99": float(p99),
            "max": float(values.max())}


def _pose_summary(log):
    pose = log.array("pose")
    in_view = pose[:, 1] > 0.5 if len(pose) else np.zeros(0, dtype=bool)
    scored = pose[in_view]
    frames = log.array("camera_frames")
    frames_in_view = int(np.count_nonzero(frames[:, 1] > 0.5))
    return {
        "camera_frames": int(len(frames)),
        "frames_person_in_view": frames_in_view,
        "person_in_view_rate": frames_in_view / len(frames) if len(frames) else float("nan"),
        "scored_frames": int(len(scored)),
        # Frames with the person in view that the HPE answered and the metrics node scored.
        "scored_rate": len(scored) / frames_in_view if frames_in_view else float("nan"),
        "pck": _finite_mean(scored[:, 3]),
        "mse_px2": _finite_mean(scored[:, 4]),
        "detection_rate": _finite_mean(scored[:, 5]),
        "person_detected_rate": _finite_mean(scored[:, 2]),
        "view_error": _finite_mean(scored[:, 6]),
    }


def _flight_summary(log, world, collision_radius):
    drone = log.array("drone")
    clearance = clearance_to_world(drone[:, 1:4], world) if len(drone) else np.zeros(0)
    colliding = clearance < collision_radius
    path = float(np.linalg.norm(np.diff(drone[:, 1:4], axis=0), axis=1).sum()) if len(drone) > 1 else 0.0
    subject = log.array("subject")
    distance = []
    if len(subject) and len(drone):
        # The subject's position at each drone sample (both are sampled densely; nearest in time).
        index = np.clip(np.searchsorted(subject[:, 0], drone[:, 0]), 0, len(subject) - 1)
        distance = np.linalg.norm(drone[:, 1:3] - subject[index, 1:3], axis=1)
    return {
        "duration_s": float(drone[-1, 0] - drone[0, 0]) if len(drone) > 1 else 0.0,
        "path_length_m": path,
        "collision_radius_m": float(collision_radius),
        "collisions": _count_entries(colliding),
        "time_in_collision_s": float(np.count_nonzero(colliding[1:]) * np.median(np.diff(drone[:, 0])))
        if len(drone) > 1 else 0.0,
        "min_clearance_m": float(clearance.min()) if clearance.size else float("nan"),
        "median_horizontal_distance_to_person_m": float(np.median(distance)) if len(distance) else float("nan"),
    }


def summarize(log: RunLog, world, collision_radius, mode="", world_name=""):
    """A JSON-ready dict of the run (see summary_markdown for the meaning of each figure)."""
    if not collision_radius > 0:
        raise ValueError(f"collision_radius must be > 0, got {collision_radius}")
    fields = log.array("fields")
    plans = log.array("plans")
    return {
        "world": world_name or world.name,
        "mode": mode,
        "pose": _pose_summary(log),
        "flight": _flight_summary(log, world, collision_radius),
        "perception_fields": {"count": int(len(fields)),
                              "valid_rate": _finite_mean(fields[:, 1]) if len(fields) else float("nan")},
        "replanning": {"plans": int(len(plans)),
                       "success_rate": _finite_mean(plans[:, 1]) if len(plans) else float("nan"),
                       "total_ms": _percentiles(plans[:, 2]),
                       "total_cpu_ms": _percentiles(plans[:, 9]),
                       "front_end_ms": _percentiles(plans[:, 3]),
                       "optimization_ms": _percentiles(plans[:, 4])},
    }


def _fmt(value, digits=3):
    if isinstance(value, float):
        return "n/a" if math.isnan(value) else f"{value:.{digits}f}"
    return str(value)


def summary_markdown(summary):
    """A short markdown report of a summary dict."""
    pose, flight = summary["pose"], summary["flight"]
    fields, plans = summary["perception_fields"], summary["replanning"]
    total, cpu = plans["total_ms"], plans["total_cpu_ms"]
    lines = [
        f"# Run summary: world `{summary['world']}`, mode `{summary['mode']}`",
        "",
        "| metric | value |",
        "|---|---|",
        f"| simulated time | {_fmt(flight['duration_s'], 1)} s |",
        f"| camera frames (person in view) | {pose['camera_frames']} ({_fmt(pose['person_in_view_rate'])}) |",
        f"| frames scored by the metrics node | {pose['scored_frames']} ({_fmt(pose['scored_rate'])} of in-view) |",
        f"| PCK@0.1 | {_fmt(pose['pck'])} |",
        f"| MSE (detected keypoints) | {_fmt(pose['mse_px2'], 1)} px^2 |",
        f"| keypoint detection rate | {_fmt(pose['detection_rate'])} |",
        f"| person detected | {_fmt(pose['person_detected_rate'])} of scored frames |",
        f"| per-view error | {_fmt(pose['view_error'])} |",
        f"| perception fields (valid) | {fields['count']} ({_fmt(fields['valid_rate'])}) |",
        f"| collisions with the true trunks/canopies (radius {_fmt(flight['collision_radius_m'], 2)} m) | "
        f"{flight['collisions']} ({_fmt(flight['time_in_collision_s'], 2)} s) |",
        f"| minimum clearance | {_fmt(flight['min_clearance_m'], 2)} m |",
        f"| path length | {_fmt(flight['path_length_m'], 1)} m |",
        f"| median horizontal distance to the person | {_fmt(flight['median_horizontal_distance_to_person_m'], 2)} m |",
        f"| replans (success rate) | {plans['plans']} ({_fmt(plans['success_rate'])}) |",
        f"| replanning time median / p95 / p99 / max | {_fmt(total['median'], 2)} / {_fmt(total['p95'], 2)} / "
        f"{_fmt(total['p99'], 2)} / {_fmt(total['max'], 2)} ms |",
        f"| replanning CPU time (planner thread) median / p95 / p99 / max | {_fmt(cpu['median'], 2)} / "
        f"{_fmt(cpu['p95'], 2)} / {_fmt(cpu['p99'], 2)} / {_fmt(cpu['max'], 2)} ms |",
        "",
    ]
    return "\n".join(lines)

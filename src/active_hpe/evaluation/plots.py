"""Figures of a run (matplotlib, no display): the flight from above, PCK over time, and where the
drone watched from against where the field pointed, over time."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from .viewing import goal_azimuths  # noqa: E402

MARGIN = 4.0   # m around the flown area in the top view


def plot_top_view(log, world, path, title=""):
    """Drone and person trajectories over the trunks (true radii) and canopies, seen from above."""
    drone, subject = log.array("drone"), log.array("subject")
    figure, axes = plt.subplots(figsize=(7, 7))
    points = np.vstack([drone[:, 1:3], subject[:, 1:3]]) if len(drone) + len(subject) else np.zeros((1, 2))
    low, high = points.min(axis=0) - MARGIN, points.max(axis=0) + MARGIN
    for x, y, _, radius in world.canopies:
        axes.add_patch(plt.Circle((x, y), radius, color="tab:green", alpha=0.15, linewidth=0))
    for x, y, radius, _ in world.trunks:
        axes.add_patch(plt.Circle((x, y), radius, color="saddlebrown"))
    if len(subject):
        axes.plot(subject[:, 1], subject[:, 2], color="tab:blue", label="person")
        axes.plot(*subject[0, 1:3], "o", color="tab:blue")
    if len(drone):
        axes.plot(drone[:, 1], drone[:, 2], color="tab:red", label="drone")
        axes.plot(*drone[0, 1:3], "o", color="tab:red")
    goals = log.array("plans")[:, 5:7]
    goals = goals[np.all(np.isfinite(goals), axis=1)]
    if len(goals):
        axes.plot(goals[:, 0], goals[:, 1], "x", color="tab:purple", markersize=3, alpha=0.4,
                  label="planner's goal (chosen view)")
    axes.set_xlim(low[0], high[0])
    axes.set_ylim(low[1], high[1])
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(title or "trajectories from above (dots: start)")
    axes.legend(loc="upper right")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def plot_pose_over_time(log, path, title=""):
    """PCK per scored frame (and its 1 s running mean) and the keypoint detection rate over sim time."""
    pose = log.array("pose")
    scored = pose[pose[:, 1] > 0.5] if len(pose) else pose
    figure, axes = plt.subplots(figsize=(9, 4))
    if len(scored):
        t = scored[:, 0] - log.array("drone")[0, 0] if len(log.array("drone")) else scored[:, 0]
        pck = scored[:, 3]
        axes.plot(t, pck, ".", color="tab:blue", alpha=0.4, markersize=3, label="PCK per frame")
        window = max(1, int(round(1.0 / max(np.median(np.diff(t)), 1e-3)))) if len(t) > 1 else 1
        window = min(window, len(pck))   # np.convolve "same" returns the longer of the two
        kernel = np.ones(window)
        # Divided by the samples inside the window, so the mean does not sag at the ends.
        running = np.convolve(pck, kernel, mode="same") / np.convolve(np.ones_like(pck), kernel, mode="same")
        axes.plot(t, running, color="tab:blue", label="PCK, 1 s mean")
        axes.plot(t, scored[:, 5], color="tab:orange", alpha=0.7, label="detection rate")
    axes.set_ylim(-0.02, 1.02)
    axes.set_xlabel("sim time since start (s)")
    axes.set_ylabel("fraction of the 17 keypoints")
    axes.set_title(title or "HPE accuracy over time")
    axes.legend(loc="lower right")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def _start_time(log):
    drone = log.array("drone")
    return drone[0, 0] if len(drone) else 0.0


def plot_views_over_time(log, path, title=""):
    """Top: the drone's azimuth around the person (relative to the person's facing: 0 front, 90 their
    left, +-180 behind) at every scored frame, the field's best and second-best views and the goal the
    planner flew to (the viewpoint it chose, or the fixed view); bottom: PCK
    per frame. Shows why a flight went where it did and what it cost."""
    start = _start_time(log)
    views, fields, pose = log.array("views"), log.array("fields"), log.array("pose")
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    if len(fields):
        top.plot(fields[:, 0] - start, fields[:, 2], ".", color="tab:green", markersize=3, alpha=0.5,
                 label="field's best view")
        top.plot(fields[:, 0] - start, fields[:, 4], ".", color="tab:olive", markersize=2, alpha=0.3,
                 label="field's second best")
    goals = goal_azimuths(log.array("plans"), log.array("subject"))
    if len(goals):
        top.plot(goals[:, 0] - start, goals[:, 1], "x", color="tab:blue", markersize=3, alpha=0.5,
                 label="planner's goal")
    if len(views):
        top.plot(views[:, 0] - start, views[:, 1], ".", color="tab:red", markersize=3, label="drone")
    top.set_ylim(-185, 185)
    top.set_yticks(range(-180, 181, 90), ["behind", "right", "front", "left", "behind"])
    top.set_ylabel("azimuth around the person")
    top.legend(loc="upper right", fontsize=8)
    top.grid(alpha=0.3)
    scored = pose[pose[:, 1] > 0.5] if len(pose) else pose
    if len(scored):
        bottom.plot(scored[:, 0] - start, scored[:, 3], ".", color="tab:blue", markersize=3, label="PCK per frame")
    bottom.set_ylim(-0.02, 1.02)
    bottom.set_xlabel("sim time since start (s)")
    bottom.set_ylabel("PCK@0.1")
    bottom.grid(alpha=0.3)
    top.set_title(title or "where the drone watched from, and where the field pointed")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)

"""Figures of a run (matplotlib, no display): the flight from above and PCK over time."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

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

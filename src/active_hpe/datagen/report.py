"""A dataset's report: per-view mean error and detection maps, error histograms, per-source numbers.

summarise() gives the numbers (summary.json); write_report() draws them (matplotlib, Agg, PNG).
Maps are over the stored ABSOLUTE grid: azimuth 0 = the person's front, counter-clockwise from above.
"""

import json
from pathlib import Path

import numpy as np

from ..keypoints import COCO17_NAMES, NUM_COCO, missing_mask
from ..metrics import ERROR_BINS, PCK_THRESHOLD, quantise_error


def person_detected(dataset):
    """(P, A, E) True where the HPE reported any keypoint."""
    return ~np.all(missing_mask(dataset.keypoints, dataset.confidence), axis=-1)


def _view_exists(dataset):
    return np.isfinite(dataset.errors)


def summarise(dataset):
    """Plain numbers of a dataset (NaN cells of imported captures left out)."""
    exists = _view_exists(dataset)
    detected = person_detected(dataset)
    errors = np.where(exists, dataset.errors, np.nan)
    keypoint_detected = ~missing_mask(dataset.keypoints, dataset.confidence)[..., :NUM_COCO]
    pixel_error = np.linalg.norm(dataset.keypoints - dataset.gt_keypoints, axis=-1)[..., :NUM_COCO]
    with np.errstate(invalid="ignore"):
        correct = keypoint_detected & (pixel_error <= PCK_THRESHOLD * dataset.bbox_size[..., None])
        keypoint_rate = np.sum(keypoint_detected & exists[..., None], axis=(0, 1, 2)) / exists.sum()
        keypoint_pck = np.sum(correct & exists[..., None], axis=(0, 1, 2)) / exists.sum()
    sources = {}
    for source in np.unique(dataset.pose_source):
        chosen = dataset.pose_source == source
        sources[str(source)] = {"poses": int(chosen.sum()), "mean_error": float(np.nanmean(errors[chosen])),
                                "detection_rate": float(detected[chosen][exists[chosen]].mean())}
    return {
        "poses": len(dataset), "views": int(exists.sum()),
        "mean_error": float(np.nanmean(errors)), "median_error": float(np.nanmedian(errors)),
        "person_detection_rate": float(detected[exists].mean()),
        "mean_error_map": np.nanmean(errors, axis=0).tolist(),
        "detection_rate_map": (np.sum(detected & exists, axis=0) / np.maximum(exists.sum(axis=0), 1)).tolist(),
        "keypoint_detection_rate": dict(zip(COCO17_NAMES, np.asarray(keypoint_rate, dtype=float).tolist())),
        "keypoint_pck": dict(zip(COCO17_NAMES, np.asarray(keypoint_pck, dtype=float).tolist())),
        "error_histogram": np.bincount(quantise_error(errors[exists]), minlength=ERROR_BINS).tolist(),
        "sources": sources,
    }


def _grid_image(axis, values, grid, title, vmin, vmax, cmap):
    azimuth_deg = np.degrees(grid.azimuths)
    image = axis.imshow(np.asarray(values).T, origin="lower", aspect="auto", cmap=cmap, vmin=vmin, vmax=vmax,
                        extent=(azimuth_deg[0] - 0.5 * np.degrees(grid.azimuth_step),
                                azimuth_deg[-1] + 0.5 * np.degrees(grid.azimuth_step), -0.5, grid.num_elevation - 0.5))
    axis.set_yticks(range(grid.num_elevation), [f"{e:g}" for e in grid.elevations_deg])
    axis.set_xlabel("azimuth (deg, 0 = front, counter-clockwise)")
    axis.set_ylabel("elevation (deg)")
    axis.set_title(title)
    return image


def write_report(dataset, folder):
    """Writes summary.json and the PNGs into folder; returns their paths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    summary = summarise(dataset)
    grid = dataset.grid
    paths = [folder / "summary.json"]
    paths[0].write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")

    figure, axes = plt.subplots(2, 1, figsize=(10, 6), constrained_layout=True)
    figure.colorbar(_grid_image(axes[0], summary["mean_error_map"], grid, "mean per-view error", 0.0,
                                max(0.05, float(np.nanmax(summary["mean_error_map"]))), "magma"), ax=axes[0])
    figure.colorbar(_grid_image(axes[1], summary["detection_rate_map"], grid, "person detection rate", 0.0, 1.0,
                                "viridis"), ax=axes[1])
    paths.append(folder / "error_maps.png")
    figure.savefig(paths[-1], dpi=100)
    plt.close(figure)

    sources = sorted(summary["sources"])
    columns = min(3, len(sources))
    rows = -(-len(sources) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(5 * columns, 2.6 * rows), squeeze=False, constrained_layout=True)
    errors = np.where(_view_exists(dataset), dataset.errors, np.nan)
    for axis, source in zip(axes.ravel(), sources):
        chosen = dataset.pose_source == source
        _grid_image(axis, np.nanmean(errors[chosen], axis=0), grid, f"{source} ({chosen.sum()} poses)", 0.0, 1.0, "magma")
    for axis in axes.ravel()[len(sources):]:
        axis.axis("off")
    paths.append(folder / "error_maps_by_source.png")
    figure.savefig(paths[-1], dpi=80)
    plt.close(figure)

    figure, axes = plt.subplots(1, 2, figsize=(12, 4), constrained_layout=True)
    edges = np.linspace(0.0, 1.0, ERROR_BINS + 1)
    axes[0].bar(edges[:-1], summary["error_histogram"], width=edges[1] - edges[0], align="edge")
    axes[0].set_yscale("log")
    axes[0].set_xlabel(f"per-view error ({ERROR_BINS} bins; 1 = undetected)")
    axes[0].set_ylabel("views")
    axes[0].set_title(f"error histogram ({summary['views']} views)")
    names = np.arange(NUM_COCO)
    axes[1].barh(names - 0.2, list(summary["keypoint_detection_rate"].values()), height=0.4, label="detected")
    axes[1].barh(names + 0.2, list(summary["keypoint_pck"].values()), height=0.4,
                 label=f"within {PCK_THRESHOLD:g} s (PCK)")
    axes[1].set_yticks(names, COCO17_NAMES)
    axes[1].set_xlim(0.0, 1.0)
    axes[1].invert_yaxis()
    axes[1].legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), ncol=2)
    axes[1].set_title("per keypoint, over all views")
    paths.append(folder / "histograms.png")
    figure.savefig(paths[-1], dpi=100)
    plt.close(figure)
    return paths

"""Robustness of PoseErrNet's output to image perturbations (the paper's Table II).

Each held-out frame is warped by a random similarity (translation, rotation about the image centre,
scale) of a level T1/T2/T3, one component at a time and all together; the HPE, the normalisation and
PoseErrNet run again, every predicted view error is quantised into the 21 bins of
active_hpe.metrics.quantise_error, and the table reports the percentage of bins that differ from the
unperturbed frame's. A perturbed frame whose skeleton is lost counts all its bins as changed.
"""

from dataclasses import dataclass

import cv2
import numpy as np

from ..metrics import quantise_error

KINDS = ("translation", "rotation", "scale", "all")


@dataclass(frozen=True)
class PerturbationLevel:
    name: str
    max_translation_px: float
    max_rotation_deg: float
    max_scale: float


# The paper's levels: uniform translation 0-t px, rotation 0-r deg, scale 1-s.
LEVELS = (PerturbationLevel("T1", 5.0, 5.0, 1.05), PerturbationLevel("T2", 10.0, 10.0, 1.10),
          PerturbationLevel("T3", 20.0, 20.0, 1.15))
# The paper's Table II (% of bins changed), the numbers to beat.
PAPER_TABLE = {"T1": (5, 8, 12, 17), "T2": (11, 12, 16, 25), "T3": (19, 18, 21, 34)}


def random_similarity(rng, level, kind, image_size):
    """A 2x3 affine matrix (pixels -> pixels) drawn for one perturbation of `kind` at `level`.

    Translation: a length uniform in [0, max] in a uniform direction; rotation: an angle uniform in
    [0, max] of a random sign, about the image centre; scale: uniform in [1, max], about the centre.
    """
    if kind not in KINDS:
        raise ValueError(f"perturbation kind must be one of {KINDS}, got {kind!r}")
    width, height = image_size
    angle = rng.uniform(0.0, level.max_rotation_deg) * rng.choice((-1.0, 1.0)) if kind in ("rotation", "all") else 0.0
    scale = rng.uniform(1.0, level.max_scale) if kind in ("scale", "all") else 1.0
    matrix = cv2.getRotationMatrix2D(((width - 1) / 2.0, (height - 1) / 2.0), angle, scale)
    if kind in ("translation", "all"):
        length, direction = rng.uniform(0.0, level.max_translation_px), rng.uniform(0.0, 2.0 * np.pi)
        matrix[:, 2] += length * np.array([np.cos(direction), np.sin(direction)])
    return matrix


def warp_image(image, matrix):
    """The image under the affine matrix; borders repeat the edge so no black frame appears."""
    height, width = image.shape[:2]
    return cv2.warpAffine(image, matrix, (width, height), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def changed_bins(reference_map, perturbed_map):
    """(number of cells whose error bin changed, number of cells); a lost map (None) changes all."""
    cells = int(np.size(reference_map))
    if perturbed_map is None:
        return cells, cells
    return int(np.count_nonzero(quantise_error(reference_map) != quantise_error(perturbed_map))), cells


@dataclass
class RobustnessCell:
    changed: int = 0
    cells: int = 0
    lost_frames: int = 0

    @property
    def percent(self):
        return 100.0 * self.changed / self.cells if self.cells else float("nan")


def robustness_table(frames, predict_image, seed=0, repeats=1):
    """frames: iterable of (rgb uint8 image, elevation_rad); predict_image(rgb, elevation_rad) -> map or None.

    Returns (table {(level name, kind): RobustnessCell}, number of frames used, number skipped because
    the unperturbed frame gave no map). Every frame is perturbed `repeats` times per cell.
    """
    rng = np.random.default_rng(seed)
    table = {(level.name, kind): RobustnessCell() for level in LEVELS for kind in KINDS}
    used = skipped = 0
    for image, elevation in frames:
        reference = predict_image(image, elevation)
        if reference is None:
            skipped += 1
            continue
        used += 1
        size = (image.shape[1], image.shape[0])
        for level in LEVELS:
            for kind in KINDS:
                cell = table[(level.name, kind)]
                for _ in range(repeats):
                    perturbed = predict_image(warp_image(image, random_similarity(rng, level, kind, size)), elevation)
                    changed, cells = changed_bins(reference, perturbed)
                    cell.changed += changed
                    cell.cells += cells
                    cell.lost_frames += perturbed is None
    return table, used, skipped


def markdown_table(table):
    """Ours next to the paper's, one row per level."""
    lines = ["| level | " + " | ".join(f"{kind} (%) ours / paper" for kind in KINDS) + " |",
             "| --- |" + " --- |" * len(KINDS)]
    for level in LEVELS:
        cells = [f"{table[(level.name, kind)].percent:.1f} / {paper}" for kind, paper in zip(KINDS, PAPER_TABLE[level.name])]
        lines.append(f"| {level.name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)

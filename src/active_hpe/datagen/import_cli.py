"""scripts/import_multiview: multi-view captures (NeRF transforms.json) -> a hemisphere dataset.

Each CAPTURE folder holds one pose: transforms.json, the images, and optionally
  annotations.json  2-D keypoint labels {file_path: [[x, y, confidence] x 17]}: triangulated into the
                    3-D ground truth (default: triangulate the HPE estimates, robustly)
  estimates.json    the HPE output in the same format (default: run BlazePose on the images)
The triangulated skeleton is reprojected into every view as ground truth and each view is scored as
in scripts/generate_dataset; views are put into the grid cells by their direction from the person.

Example:
  scripts/import_multiview --output output/datasets/capture_v1 captures/pose_*/
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from ..hemisphere import HemisphereGrid
from .dataset import make_metadata, write_metadata, write_shard
from .multiview_import import (IMPORT_VERSION, UP_AXES, ImportConfig, estimate_keypoints, import_capture,
                               read_keypoints, read_transforms)
from .render_task import STATIC_HPE_BACKEND


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="import_multiview", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("captures", nargs="+", type=Path, help="capture folders (one pose each)")
    parser.add_argument("--output", required=True, type=Path, help="dataset folder to write (must be new)")
    parser.add_argument("--annotations", default="annotations.json", help="label file name inside each capture")
    parser.add_argument("--estimates", default="estimates.json", help="HPE output file name inside each capture")
    parser.add_argument("--hpe-backend", default=STATIC_HPE_BACKEND,
                        help="what produced estimates.json (recorded in dataset.json)")
    parser.add_argument("--up", choices=sorted(UP_AXES), default="z", help="world up axis of the captures")
    parser.add_argument("--num-azimuth", type=int, default=24)
    parser.add_argument("--elevations-deg", type=float, nargs="+", default=[0.0, 20.0, 40.0])
    parser.add_argument("--azimuth-tolerance-deg", type=float, default=7.5)
    parser.add_argument("--elevation-tolerance-deg", type=float, default=10.0)
    parser.add_argument("--poses-per-shard", type=int, default=10)
    return parser.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    if (args.output / "dataset.json").exists():
        sys.exit(f"import_multiview: {args.output} already holds a dataset")
    try:
        config = ImportConfig(grid=HemisphereGrid(args.num_azimuth, tuple(args.elevations_deg)), up=args.up,
                              azimuth_tolerance_deg=args.azimuth_tolerance_deg,
                              elevation_tolerance_deg=args.elevation_tolerance_deg)
        config.validate()
    except ValueError as error:
        sys.exit(f"import_multiview: {error}")
    if args.poses_per_shard < 1:
        sys.exit("import_multiview: --poses-per-shard must be >= 1")
    estimator, records, first_camera, hpe_backend = None, [], None, args.hpe_backend
    for pose_id, folder in enumerate(args.captures):
        try:
            views = read_transforms(folder / "transforms.json")
            if (folder / args.estimates).exists():
                estimates = read_keypoints(folder / args.estimates, views)
            else:
                if estimator is None:
                    from ..hpe.blazepose import BlazePoseEstimator
                    estimator, hpe_backend = BlazePoseEstimator(static_image_mode=True), STATIC_HPE_BACKEND
                estimates = estimate_keypoints(folder, views, estimator)
            annotations = read_keypoints(folder / args.annotations, views) if (folder / args.annotations).exists() else None
            records.append(import_capture(views, estimates, annotations, config, pose_id))
        except (OSError, ValueError, KeyError) as error:
            print(f"import_multiview: skipping {folder}: {error}", file=sys.stderr)
            continue
        first_camera = first_camera or views[0].camera
        filled = int(np.isfinite(records[-1].errors).sum())
        print(f"import_multiview: {folder}: {len(views)} views, {filled} grid cells filled")
    if not records:
        sys.exit("import_multiview: no capture could be imported")
    write_metadata(args.output, make_metadata(config.grid, first_camera, source="import", seed=None,
                                              hpe_backend=hpe_backend, generator_version=IMPORT_VERSION,
                                              num_poses=len(records), poses_per_shard=args.poses_per_shard,
                                              captures=[str(c) for c in args.captures]))
    for shard, start in enumerate(range(0, len(records), args.poses_per_shard)):
        write_shard(args.output, shard, records[start:start + args.poses_per_shard], config.grid)
    print(f"import_multiview: wrote {len(records)} poses to {args.output}")


if __name__ == "__main__":
    main()

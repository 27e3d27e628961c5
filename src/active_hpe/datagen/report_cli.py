"""scripts/dataset_report: per-view mean error maps, detection rates and error histograms of a dataset.

Writes summary.json, error_maps.png, error_maps_by_source.png and histograms.png into --output
(default: DATASET/report). Works on a dataset that is still being generated (the shards so far).

Example:
  scripts/dataset_report output/datasets/hemi_v1
"""

import argparse
import sys
from pathlib import Path

from .dataset import load_dataset
from .report import write_report


def main(argv=None):
    parser = argparse.ArgumentParser(prog="dataset_report", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", type=Path, help="dataset folder")
    parser.add_argument("--output", type=Path, help="report folder (default: DATASET/report)")
    args = parser.parse_args(argv)
    try:
        dataset = load_dataset(args.dataset)
    except (OSError, ValueError) as error:
        sys.exit(f"dataset_report: {error}")
    for path in write_report(dataset, args.output or args.dataset / "report"):
        print(path)


if __name__ == "__main__":
    main()

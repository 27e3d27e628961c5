"""scripts/evaluate_poseerrnet: the quality table of an exported PoseErrNet on the held-out poses of
the dataset it was trained on (the split is re-made from the model's metadata), and a benchmark of
one runtime call (normalisation + onnxruntime) pinned to one core."""

import argparse
import json
import os
import sys
import time

import numpy as np

from ..datagen.dataset import load_dataset
from .evaluation import evaluate
from .runtime import PoseErrNetRuntime
from .samples import PoseSet, build_samples, split_pose_ids

SPLIT_KEY = "active_hpe.split"


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="evaluate_poseerrnet", description=__doc__,
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", required=True, help="an exported PoseErrNet .onnx")
    parser.add_argument("--dataset", help="dataset folder; default: the one in the model's metadata")
    parser.add_argument("--split", default="test", choices=("train", "val", "test", "all"),
                        help="which poses to evaluate on (all: every pose, for a dataset the model never saw)")
    parser.add_argument("--benchmark", type=int, default=0, metavar="CALLS",
                        help="instead, time CALLS predict() calls on core 1 and print median / p95 / p99")
    return parser.parse_args(argv)


def benchmark(runtime, pose_set, calls):
    """Per-call latency of PoseErrNetRuntime.predict over skeletons of the dataset (seconds)."""
    if hasattr(os, "sched_setaffinity") and os.cpu_count() > 1:
        os.sched_setaffinity(0, {1})   # one core, as the HPE node would have it
    views = [(p, a, e) for p in range(min(len(pose_set.pose_id), 20)) for a in range(pose_set.grid.num_azimuth)
             for e in range(pose_set.grid.num_elevation)]
    for p, a, e in views[:50]:   # warm-up
        runtime.predict(pose_set.keypoints[p, a, e], pose_set.confidence[p, a, e], pose_set.grid.elevations[e])
    times = []
    for i in range(calls):
        p, a, e = views[i % len(views)]
        start = time.perf_counter()
        runtime.predict(pose_set.keypoints[p, a, e], pose_set.confidence[p, a, e], pose_set.grid.elevations[e])
        times.append(time.perf_counter() - start)
    return np.asarray(times)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    runtime = PoseErrNetRuntime(args.model)
    dataset_path = args.dataset or runtime.metadata.get("active_hpe.dataset")
    if dataset_path is None:
        raise SystemExit("evaluate_poseerrnet: the model names no dataset; give --dataset")
    pose_set = PoseSet.from_dataset(load_dataset(dataset_path))
    if pose_set.grid != runtime.grid:
        raise SystemExit(f"evaluate_poseerrnet: the dataset's grid {pose_set.grid} is not the model's {runtime.grid}")
    if args.benchmark:
        t = benchmark(runtime, pose_set, args.benchmark) * 1e3
        print(f"PoseErrNetRuntime.predict (normalise + onnxruntime, 1 thread, core 1), {len(t)} calls: "
              f"median {np.median(t):.3f} ms, p95 {np.percentile(t, 95):.3f} ms, p99 {np.percentile(t, 99):.3f} ms")
        return 0
    split = json.loads(runtime.metadata.get(SPLIT_KEY, '{"fractions": [0.8, 0.1, 0.1], "seed": 0}'))
    if split.get("max_poses") is not None:
        pose_set = pose_set.subset(np.sort(pose_set.pose_id)[:split["max_poses"]])
    splits = split_pose_ids(pose_set.pose_id, split["fractions"], split["seed"])
    held_out = build_samples(pose_set if args.split == "all" else pose_set.subset(splits[args.split]))
    mean_map = np.nanmean(build_samples(pose_set.subset(splits["train"])).targets, axis=0)
    quality = evaluate(runtime.predict_features(held_out.features), held_out, mean_map)
    print(f"{args.model} on {dataset_path}, split {args.split}:")
    print(quality.markdown())
    return 0


if __name__ == "__main__":
    sys.exit(main())

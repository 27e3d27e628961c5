"""scripts/evaluate_poseerrnet: the quality table of an exported PoseErrNet on the held-out poses of
the dataset it was trained on (the split is re-made from the model's metadata) or on every pose of
another dataset (--split all), against the training set's mean map stored in the model; the noise
floor of the dataset's targets (when it renders every view more than once); the field's best views
for a scenario's pose against its rendered truth (--scenario); and a benchmark of one runtime call
(normalisation + onnxruntime) pinned to one core."""

import argparse
import json
import os
import sys
import time

import numpy as np

from ..datagen.dataset import load_dataset
from .evaluation import evaluate
from .noise_floor import noise_floor
from .pose_neighbours import PoseNeighbourBaseline, absolute_target_maps, camera_relative_predictions
from .runtime import PoseErrNetRuntime
from .samples import PoseSet, build_samples, split_pose_ids

DEFAULT_SCENARIO_DISTANCE = 4.25   # m: the middle of the planner's viewing band (config/planner.yaml)

SPLIT_KEY = "active_hpe.split"
DEFAULT_NEIGHBOURS = 10


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="evaluate_poseerrnet", description=__doc__,
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", required=True, help="an exported PoseErrNet .onnx")
    parser.add_argument("--dataset", help="dataset folder; default: the one in the model's metadata")
    parser.add_argument("--split", default="test", choices=("train", "val", "test", "all"),
                        help="which poses to evaluate on (all: every pose, for a dataset the model never saw)")
    parser.add_argument("--benchmark", type=int, default=0, metavar="CALLS",
                        help="instead, time CALLS predict() calls on core 1 and print median / p95 / p99")
    parser.add_argument("--scenario", help="instead, render this scenario's pose (config/scenarios/*.yaml) and "
                                           "compare the field's best views with the rendered truth's")
    parser.add_argument("--scenario-distance", type=float, default=DEFAULT_SCENARIO_DISTANCE,
                        help="camera distance of the scenario's renders (m)")
    parser.add_argument("--scenario-renders", type=int, default=3, help="renders of every view of the scenario's pose")
    parser.add_argument("--reference-dataset",
                        help="the model's training dataset, for the predictors that know the true pose; default: the "
                             "one in the model's metadata when it exists, none with 'none'")
    parser.add_argument("--neighbours", type=int, default=DEFAULT_NEIGHBOURS,
                        help="training poses the true-pose predictor averages")
    parser.add_argument("--output", help="also write the figures as JSON here")
    return parser.parse_args(argv)


def scenario_check(runtime, path, distance=DEFAULT_SCENARIO_DISTANCE, renders=3):
    """(markdown, [BestViewCheck as dict]) of the field against a scenario pose's rendered truth."""
    from ..datagen.render_task import HemisphereRenderTask, RenderTaskConfig
    from .pose_check import check_best_views, checks_markdown, scenario_pose_sample

    os.environ.setdefault("LP_NUM_THREADS", "1")
    task = HemisphereRenderTask(RenderTaskConfig(grid=runtime.grid, repeats=renders))
    try:
        record = task.render_sample(scenario_pose_sample(path, distance))
    finally:
        task.close()
    checks = check_best_views(record, runtime)
    within = sum(c.angle_deg <= 30.0 for c in checks)
    text = (f"`{path}`, {renders} renders of every view at {distance} m; the truth's best view is the least mean "
            f"error over them.\n\n{checks_markdown(checks, runtime.grid)}\n\nWithin 30 deg of the truth's best "
            f"view: {within} of {len(checks)} input views.")
    return text, [c.__dict__ for c in checks]


def benchmark(runtime, pose_set, calls):
    """Per-call latency of PoseErrNetRuntime.predict over skeletons of the dataset (seconds)."""
    if hasattr(os, "sched_setaffinity") and os.cpu_count() > 1:
        os.sched_setaffinity(0, {1})   # one core, as the HPE node would have it
    views = [(p, a, e) for p in range(min(len(pose_set.pose_id), 20)) for a in range(pose_set.grid.num_azimuth)
             for e in range(pose_set.grid.num_elevation)]
    for p, a, e in views[:50]:   # warm-up
        runtime.predict(pose_set.keypoints[p, 0, a, e], pose_set.confidence[p, 0, a, e], pose_set.grid.elevations[e])
    times = []
    for i in range(calls):
        p, a, e = views[i % len(views)]
        start = time.perf_counter()
        runtime.predict(pose_set.keypoints[p, 0, a, e], pose_set.confidence[p, 0, a, e], pose_set.grid.elevations[e])
        times.append(time.perf_counter() - start)
    return np.asarray(times)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    runtime = PoseErrNetRuntime(args.model)
    if args.scenario:
        text, checks = scenario_check(runtime, args.scenario, args.scenario_distance, args.scenario_renders)
        print(text)
        if args.output:
            with open(args.output, "w", encoding="utf-8") as stream:
                json.dump({"model": args.model, "scenario": args.scenario, "checks": checks}, stream, indent=2)
        return 0
    dataset_path = args.dataset or runtime.metadata.get("active_hpe.dataset")
    if dataset_path is None:
        raise SystemExit("evaluate_poseerrnet: the model names no dataset; give --dataset")
    dataset = load_dataset(dataset_path)
    if dataset.grid != runtime.grid:
        raise SystemExit(f"evaluate_poseerrnet: the dataset's grid {dataset.grid} is not the model's {runtime.grid}")
    if args.benchmark:
        t = benchmark(runtime, PoseSet.from_dataset(dataset), args.benchmark) * 1e3
        print(f"PoseErrNetRuntime.predict (normalise + onnxruntime, 1 thread, core 1), {len(t)} calls: "
              f"median {np.median(t):.3f} ms, p95 {np.percentile(t, 95):.3f} ms, p99 {np.percentile(t, 99):.3f} ms")
        return 0
    reference_path = args.reference_dataset or runtime.metadata.get("active_hpe.dataset")
    reference = None
    if reference_path and reference_path != "none" and os.path.isdir(reference_path):
        reference = dataset if os.path.samefile(reference_path, dataset_path) else load_dataset(reference_path)
    elif args.reference_dataset not in (None, "none"):
        raise SystemExit(f"evaluate_poseerrnet: no dataset at --reference-dataset {args.reference_dataset}")
    figures = dataset_figures(runtime, dataset, args.split, reference, args.neighbours)
    print(f"{args.model} on {dataset_path}, split {args.split}:")
    print(figures["markdown"])
    if args.output:
        with open(args.output, "w", encoding="utf-8") as stream:
            json.dump({"model": args.model, "dataset": dataset_path, **figures_json(figures)}, stream, indent=2,
                      default=float)
    return 0


def model_split(runtime, dataset, split):
    """The PoseSet of one split of a dataset as the model's training made it ("all": every pose)."""
    pose_set = PoseSet.from_dataset(dataset)
    if pose_set.grid != runtime.grid:
        raise ValueError(f"the dataset's grid {pose_set.grid} is not the model's {runtime.grid}")
    if split == "all":
        return pose_set
    layout = json.loads(runtime.metadata.get(SPLIT_KEY, '{"fractions": [0.8, 0.1, 0.1], "seed": 0}'))
    if layout.get("max_poses") is not None:
        pose_set = pose_set.subset(np.sort(pose_set.pose_id)[:layout["max_poses"]])
    return pose_set.subset(split_pose_ids(pose_set.pose_id, layout["fractions"], layout["seed"])[split])


def skeletons(dataset, pose_ids):
    """(P, 18, 3) human-frame skeletons of the given poses of a loaded dataset."""
    row = {int(pose_id): i for i, pose_id in enumerate(dataset.pose_id)}
    return np.asarray(dataset.keypoints_3d)[[row[int(pose_id)] for pose_id in pose_ids]]


def pose_baselines(runtime, reference, pose_set, dataset, samples, neighbours):
    """{name: Quality} of the predictors that know the true 3-D pose or facing, from the model's
    training poses of `reference`."""
    reference_set = model_split(runtime, reference, "train")
    reference_maps = absolute_target_maps(reference_set)
    baseline = PoseNeighbourBaseline.from_reference(skeletons(reference, reference_set.pose_id), reference_maps,
                                                    neighbours)
    queries = skeletons(dataset, pose_set.pose_id)
    person_frame_mean = np.broadcast_to(np.nanmean(reference_maps, axis=0), (len(queries),) + runtime.grid.shape)
    predictions = {
        f"{neighbours} nearest of {len(reference_set.pose_id)} training poses by the true 3-D skeleton":
            baseline.predict(queries),
        "the mean map in the person's frame (the true facing known)": person_frame_mean}
    return {name: evaluate(camera_relative_predictions(maps, samples, pose_set.pose_id, runtime.grid), samples,
                           runtime.mean_map)
            for name, maps in predictions.items()}


def dataset_figures(runtime, dataset, split="all", reference=None, neighbours=DEFAULT_NEIGHBOURS):
    """{"quality" (a Quality), "noise_floor" (None with one render per view), "pose_baselines", "markdown"} of
    a model on a loaded dataset's poses of one split (re-made from the model's metadata; "all": every
    pose); with `reference` (the model's training dataset, loaded), also the predictors that know the
    true pose (pose_neighbours.py)."""
    pose_set = model_split(runtime, dataset, split)
    samples = build_samples(pose_set)
    quality = evaluate(runtime.predict_features(samples.features), samples, runtime.mean_map)
    text = [f"{len(pose_set.pose_id)} poses, {pose_set.num_renders} render(s) of every view; the targets of a "
            "sample are the renders its input is not", "", quality.markdown()]
    floor = None
    if pose_set.num_renders > 1:
        floor = noise_floor(pose_set.errors)
        averaged = pose_set.num_renders - 1
        text += ["", floor.markdown(), "", f"Least MSE of any predictor on these targets (means of {averaged} "
                 f"render(s)): {floor.mse_floor(averaged):.5f}; the map's: {quality.mse:.5f}, the mean map's: "
                 f"{quality.mean_map_mse:.5f}."]
    baselines = {}
    if reference is not None:
        baselines = pose_baselines(runtime, reference, pose_set, dataset, samples, neighbours)
        text += ["", "Predictors given what no field has in flight (pose_neighbours.py), on the same samples:", "",
                 "| predictor | MSE | true error at its best view |", "| --- | --- | --- |",
                 f"| the field (PoseErrNet) | {quality.mse:.5f} | {quality.predicted_best_error:.4f} |",
                 f"| the mean map (camera-relative) | {quality.mean_map_mse:.5f} | {quality.mean_map_best_error:.4f} |"]
        text += [f"| {name} | {q.mse:.5f} | {q.predicted_best_error:.4f} |" for name, q in baselines.items()]
    return {"quality": quality, "noise_floor": None if floor is None else floor.__dict__,
            "pose_baselines": baselines, "markdown": "\n".join(text)}


def figures_json(figures):
    """dataset_figures' result as plain data."""
    return {**figures, "quality": figures["quality"].__dict__,
            "pose_baselines": {name: q.__dict__ for name, q in figures["pose_baselines"].items()}}


if __name__ == "__main__":
    sys.exit(main())

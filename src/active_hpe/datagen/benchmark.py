"""Data generation speed: per-view stage times on one core, then end-to-end views/s with N workers.

    python3 -m active_hpe.datagen.benchmark [--poses 2] [--throughput-poses 8] [--workers 2]

Part 1 runs in this process (pin it with taskset): render, ground-truth projection and HPE per view,
median / p95 / p99. Part 2 runs scripts/generate_dataset's code path with --workers processes into a
temporary folder and reports views/s and the projected time of a 1,000-pose x 72-view dataset.
"""

import argparse
import functools
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from .dataset import make_metadata
from .render_task import HemisphereRenderTask, RenderTaskConfig
from .runner import ShardPlan, generate

TARGET_VIEWS = 1000 * 72


def stage_report(poses):
    task = HemisphereRenderTask(RenderTaskConfig(seed=1))
    task(0)                                   # warm-up: GL shaders, the HPE model
    task.view_seconds.clear()
    for index in range(1, poses + 1):
        task(index)
    task.close()
    times = 1e3 * np.array(task.view_seconds)
    print(f"per view, one process ({len(times)} views of {poses} poses):")
    for name, column in (("render", times[:, 0]), ("ground truth", times[:, 1]), ("HPE (BlazePose)", times[:, 2]),
                         ("total", times.sum(axis=1))):
        p50, p95, p99 = np.percentile(column, [50, 95, 99])
        print(f"  {name:<16} median {p50:6.1f} ms   p95 {p95:6.1f} ms   p99 {p99:6.1f} ms")


def throughput_report(poses, workers):
    config = RenderTaskConfig(seed=2)
    views = poses * config.grid.num_azimuth * config.grid.num_elevation
    metadata = make_metadata(config.grid, config.camera, "render", config.seed, "benchmark", "benchmark")
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        generate(folder, metadata, ShardPlan(poses, poses), functools.partial(HemisphereRenderTask, config),
                 config.grid, workers=workers, progress=False, log=lambda *_: None)
        seconds = time.perf_counter() - start
    rate = views / seconds
    print(f"end to end, --workers {workers}: {views} views in {seconds:.1f} s (worker start-up included) = "
          f"{rate:.1f} views/s; 1,000 poses x 72 views would take {TARGET_VIEWS / rate / 60:.0f} min")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--poses", type=int, default=2, help="poses of 72 views for the per-stage times")
    parser.add_argument("--throughput-poses", type=int, default=8, help="poses for the end-to-end rate (0: skip)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--core", type=int, default=1, help="core to pin the per-stage part to")
    args = parser.parse_args(argv)
    os.environ.setdefault("LP_NUM_THREADS", "1")
    # The per-stage part runs pinned to one core in a child process; the throughput part needs every core.
    subprocess.run(["taskset", "-c", str(args.core), sys.executable, "-c",
                    f"from active_hpe.datagen.benchmark import stage_report; stage_report({args.poses})"], check=True)
    if args.throughput_poses > 0:
        throughput_report(args.throughput_poses, args.workers)


if __name__ == "__main__":
    main()

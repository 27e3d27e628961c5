"""Per-stage latency of the HPE node's pipeline (scripts/benchmark_hpe runs this on one core).

Plays a sequence of images (the rendered views of test/data/hpe by default, each held for a few
frames, as a camera would see them) through image decoding and PerceptionPipeline, and times
PoseErrNet alone over many calls. Prints median / p95 / p99 per stage and the end-to-end rate.
"""

import argparse
import os
import time

import cv2
import numpy as np

from ..camera import PinholeCamera
from ..hpe.backends import make_backend
from ..poseerrnet import PoseErrNetRuntime
from ..poseerrnet.features import NUM_FEATURES
from .image import rgb_from_image
from .pipeline import PerceptionPipeline

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")


def percentiles_ms(seconds):
    return np.percentile(np.asarray(seconds) * 1e3, [50, 95, 99])


def load_views(folder):
    views = np.load(os.path.join(folder, "views.npz"))
    w, h, fx, fy, cx, cy = views["intrinsics"]
    camera = PinholeCamera(int(w), int(h), fx, fy, cx, cy)
    # As the node gets them: bgr8 message payloads.
    images = [cv2.imread(os.path.join(folder, str(name))) for name in views["names"]]
    return camera, [(bgr.tobytes(), bgr.shape, T) for bgr, T in zip(images, views["T_world_camera"])]


def time_pipeline(pipeline, camera, views, frames, hold):
    """{stage: [seconds]} over `frames` frames, each view held for `hold` frames, and frame statuses."""
    timings = {"decode": [], "hpe": [], "normalization": [], "network": [], "total": []}
    statuses = []
    for k in range(frames):
        data, shape, T = views[(k // hold) % len(views)]
        start = time.perf_counter()
        rgb = rgb_from_image("bgr8", shape[1], shape[0], 3 * shape[1], data)
        decode = time.perf_counter() - start
        result = pipeline.process(rgb, camera, T, k / 15.0)
        timings["decode"].append(decode)
        for stage, seconds in result.timings.items():
            timings[stage].append(seconds)
        timings["total"][-1] += decode
        statuses.append(result.status)
    return timings, statuses


def time_network(runtime, calls):
    features = np.zeros((1, NUM_FEATURES), np.float32)
    features[0, :2 * 18] = np.random.default_rng(0).normal(size=36)
    features[0, 36:54] = 1.0
    runtime.predict_features(features)   # first call allocates
    seconds = []
    for _ in range(calls):
        start = time.perf_counter()
        runtime.predict_features(features)
        seconds.append(time.perf_counter() - start)
    return seconds


def main():
    default_model = os.path.join(ROOT, "models", "poseerrnet.onnx")
    parser = argparse.ArgumentParser(description="HPE + PoseErrNet per-stage latency")
    parser.add_argument("--images", default=os.path.join(ROOT, "test", "data", "hpe"))
    parser.add_argument("--model", default=default_model if os.path.isfile(default_model)
                        else os.path.join(ROOT, "test", "data", "hpe", "known_poseerrnet.onnx"))
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--hold", type=int, default=10, help="frames per view")
    parser.add_argument("--network-calls", type=int, default=5000)
    args = parser.parse_args()

    camera, views = load_views(args.images)
    runtime = PoseErrNetRuntime(args.model)
    backend = make_backend("blazepose", static_image_mode=False)
    try:
        pipeline = PerceptionPipeline(backend, runtime)
        time_pipeline(pipeline, camera, views, 10, args.hold)       # warm-up: model loading, first detection
        timings, statuses = time_pipeline(pipeline, camera, views, args.frames, args.hold)
    finally:
        backend.close()
    network = time_network(runtime, args.network_calls)

    print(f"model {os.path.relpath(args.model)}, backend {backend.name} (video mode), {args.frames} frames of "
          f"{camera.width}x{camera.height}, {len(views)} views x {args.hold} frames; valid fields "
          f"{statuses.count('ok')}/{len(statuses)}")
    print(f"{'stage':<24}{'median ms':>10}{'p95 ms':>10}{'p99 ms':>10}{'n':>8}")
    for stage in ("decode", "hpe", "normalization", "network", "total"):
        if timings[stage]:
            median, p95, p99 = percentiles_ms(timings[stage])
            print(f"{stage:<24}{median:>10.3f}{p95:>10.3f}{p99:>10.3f}{len(timings[stage]):>8}")
    median, p95, p99 = percentiles_ms(network)
    print(f"{'PoseErrNet alone':<24}{median:>10.3f}{p95:>10.3f}{p99:>10.3f}{len(network):>8}")
    total = np.asarray(timings["total"])
    print(f"end-to-end rate: {1.0 / total.mean():.1f} Hz (mean), {1.0 / np.median(total):.1f} Hz (median), "
          f"{1.0 / np.percentile(total, 95):.1f} Hz (p95 frame time); targets >= 15 Hz and PoseErrNet <= 0.5 ms")


if __name__ == "__main__":
    main()

"""A run repeats: one short flight of the large-scale forest on the map from depth (mode active, in
lockstep, each run on a ROS master of its own through the benchmark's runner), flown twice, gives the
same flight and the same metrics. Two cores loaded by the other run's startup or by anything else
must not change a thing: every decision reads the inputs of a given sim time."""

import os

import numpy as np
import pytest

from active_hpe.evaluation.benchmark_cli import settings_dir
from active_hpe.evaluation.benchmark_runs import BenchmarkConfig, BenchmarkRun, execute_run, prepare_world

DURATION = 5.0   # s of sim time: the person walks off, the drone follows through the trees


def fly(tmp_path, name):
    config = BenchmarkConfig(worlds=("large_scale",), modes=("active",), seeds=(0,), duration=DURATION,
                             out=str(tmp_path / name), run_timeout=400.0)
    config.validate()
    run = BenchmarkRun("large_scale", "active", 0)
    prepare_world(config, run.world, run.seed, settings_dir())
    result = execute_run(config, run)
    assert result.ok, result.message
    return result.summary, np.load(os.path.join(config.run_dir(run), "run.npz"))


def test_the_same_run_twice_flies_the_same_flight(tmp_path):
    first, first_log = fly(tmp_path, "first")
    second, second_log = fly(tmp_path, "second")
    assert first["pose"]["camera_frames"] >= 0.9 * 15 * DURATION
    for key in ("pck", "person_detected_rate", "detection_rate", "view_error"):
        assert second["pose"][key] == pytest.approx(first["pose"][key], abs=0.01), key
    assert second["flight"]["path_length_m"] == pytest.approx(first["flight"]["path_length_m"], abs=0.01)
    assert first["flight"]["path_length_m"] > 0.5, "the drone did not fly: nothing was compared"
    # Frame for frame: the drone's positions and the estimated keypoints.
    for series in ("drone", "hpe_keypoints"):
        a, b = first_log[series], second_log[series]
        n = min(len(a), len(b))
        assert n >= 0.9 * max(len(a), len(b)), series
        assert np.allclose(a[:n], b[:n], atol=1e-3, equal_nan=True), series

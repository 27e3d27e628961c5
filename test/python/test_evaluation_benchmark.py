"""The benchmark (scripts/benchmark) without ROS: its run matrix, resuming, running a command, and the
Table III report from synthetic runs whose figures are known."""

import csv
import dataclasses
import json
import os
import sys
import threading
import time

import numpy as np
import pytest

from active_hpe.evaluation import RunLog
from active_hpe.evaluation.benchmark_cli import parse_args
from active_hpe.evaluation.benchmark_runs import (RUN_SPEC, BenchmarkConfig, BenchmarkRun, execute_run, is_done,
                                                  launch_command, pending_runs)
from active_hpe.evaluation.benchmark_table import aggregate, load_results, table_markdown, write_benchmark_report
from active_hpe.evaluation.report import FILES, write_report
from active_hpe.world import World

TRUNK_WORLD = World.from_trunks([[0.0, 5.0, 0.5, 8.0]])   # a trunk on the drone's path at x = 0, y = 5


def synthetic_run_log(pck, mse, duration, clearance=3.0):
    """A run of duration s: the drone flies along x at y = 5 - 0.5 - clearance past the trunk, every
    pose frame scored with the given PCK and MSE, detection 0.9, one 1 ms plan per second."""
    log = RunLog()
    for i in range(int(round(duration * 10)) + 1):
        t = 0.1 * i
        log.append("drone", t, -3.0 + t, 5.0 - 0.5 - clearance, 1.5)
        log.append("subject", t, 0.0, 0.0, 0.0, 0.0)
        log.append("camera_frames", t, 1)
        log.append("pose", t, 1, 1, pck, mse, 0.9, 0.1)
        if i % 10 == 0:
            log.append("plans", t, 1, 1.0, 0.5, 0.5, 0.0, 0.0, 1.5, 0, 0.9)
    return log


def write_synthetic_run(config, run, pck, mse, duration=None, clearance=3.0):
    """The files a finished run leaves (the recorder's, and the benchmark's spec)."""
    folder = config.run_dir(run)
    write_report(synthetic_run_log(pck, mse, config.duration if duration is None else duration, clearance),
                 TRUNK_WORLD, folder, collision_radius=0.25, mode=run.mode, world_name=run.world)
    with open(os.path.join(folder, RUN_SPEC), "w", encoding="utf-8") as stream:
        json.dump(config.run_spec(run), stream)


def small_config(tmp_path, **kwargs):
    settings = dict(worlds=("open", "dense"), modes=("front", "active"), seeds=(0, 1), duration=4.0,
                    out=str(tmp_path / "bench"))
    settings.update(kwargs)
    config = BenchmarkConfig(**settings)
    config.validate()
    return config


def test_the_default_matrix_is_three_worlds_four_methods_three_seeds():
    config = BenchmarkConfig()
    config.validate()
    runs = config.runs()
    assert len(runs) == 36 and len(set(runs)) == 36
    assert {r.world for r in runs} == {"open", "large_scale", "dense"}
    assert {r.mode for r in runs} == {"front", "side", "back", "active"}
    assert {r.seed for r in runs} == {0, 1, 2}
    assert runs[0] == BenchmarkRun("open", "front", 0) and runs[-1] == BenchmarkRun("dense", "active", 2)
    assert config.duration == 30.0 and config.jobs == 1 and config.out == "output/benchmark"


@pytest.mark.parametrize("bad", [dict(worlds=("moon",)), dict(modes=()), dict(modes=("front", "front")),
                                 dict(seeds=(-1,)), dict(seeds=(0.5,)), dict(duration=0.0), dict(jobs=0),
                                 dict(run_timeout=-1.0), dict(out="")])
def test_nonsense_settings_are_refused(bad):
    with pytest.raises(ValueError, match="BenchmarkConfig"):
        BenchmarkConfig(**bad).validate()


def test_launch_command_flies_the_seeds_world_in_lockstep_with_the_recorder(tmp_path):
    config = small_config(tmp_path)
    command = launch_command(config, BenchmarkRun("dense", "side", 1), 12345)
    assert command[:5] == ["roslaunch", "-p", "12345", "active_hpe", "dense.launch"]
    args = dict(a.split(":=", 1) for a in command[5:])
    assert args["world_dir"] == os.path.abspath(config.world_dir("dense", 1))
    assert args["world_dir"].endswith(os.path.join("worlds", "dense_seed1"))
    assert args["output_dir"] == os.path.abspath(config.run_dir(BenchmarkRun("dense", "side", 1)))
    assert (args["mode"], args["seed"], args["duration"]) == ("side", "1", "4")
    # The map from depth alone unless asked for the world's OctoMap.
    assert (args["record"], args["lockstep"], args["prior_map"], args["rviz"]) == ("true", "true", "false", "false")
    prior = launch_command(dataclasses.replace(config, prior_map=True), BenchmarkRun("dense", "side", 1), 12345)
    assert "prior_map:=true" in prior


def test_resume_skips_finished_runs_only(tmp_path):
    config = small_config(tmp_path)
    runs = config.runs()
    assert pending_runs(config) == runs
    write_synthetic_run(config, runs[0], 0.8, 30.0)
    write_synthetic_run(config, runs[1], 0.8, 30.0, duration=2.0)    # interrupted: the recorder wrote early
    write_synthetic_run(config, runs[2], 0.8, 30.0)
    os.remove(os.path.join(config.run_dir(runs[2]), "top_view.png"))   # stopped while writing its files
    assert pending_runs(config) == runs[1:]
    assert is_done(config, runs[0]) and not is_done(config, runs[1])
    # The same folder asked for another duration: refused, not silently mixed or overwritten.
    with pytest.raises(ValueError, match="another --out"):
        pending_runs(small_config(tmp_path, duration=8.0))


def test_a_run_is_a_command_that_must_leave_a_finished_summary(tmp_path):
    config = small_config(tmp_path, run_timeout=60.0)
    run = BenchmarkRun("open", "active", 0)
    script = ("import sys; sys.path[:0] = {path!r}; from test_evaluation_benchmark import *; "
              "write_report(synthetic_run_log(0.7, 20.0, {duration}), TRUNK_WORLD, {folder!r}, 0.25)")
    paths = [os.path.dirname(__file__)] + sys.path
    finished = [sys.executable, "-c", script.format(path=paths, duration=4.0, folder=config.run_dir(run))]
    result = execute_run(config, run, command=finished)
    assert result.ok and result.summary["pose"]["pck"] == pytest.approx(0.7)
    assert is_done(config, run)
    short = [sys.executable, "-c", script.format(path=paths, duration=1.0, folder=config.run_dir(run))]
    result = execute_run(config, run, command=short)   # earlier files are removed first, the short run fails
    assert not result.ok and "exit code 0" in result.message
    assert not is_done(config, run)


def test_a_hanging_run_is_stopped_by_the_timeout_and_by_the_stop_event(tmp_path):
    # A command that would run for 10 minutes: "stopped" well before that (the stop's grace periods
    # take tens of seconds on a loaded machine) is the behaviour, not a speed.
    hanging = ["sleep", "600"]
    config = small_config(tmp_path, run_timeout=1.0)
    run = BenchmarkRun("open", "front", 0)
    started = time.monotonic()
    result = execute_run(config, run, command=hanging)
    assert not result.ok and "stopped" in result.message and time.monotonic() - started < 300.0
    stop = threading.Event()
    threading.Timer(0.5, stop.set).start()
    result = execute_run(small_config(tmp_path, run_timeout=3600.0), run, command=hanging, stop=stop)
    assert not result.ok and "stopped" in result.message and result.wall_s < 300.0


def fill(config, figures):
    """figures: {(world, mode): [(pck, mse), ... per seed]}"""
    for (world, mode), per_seed in figures.items():
        for seed, (pck, mse) in zip(config.seeds, per_seed):
            write_synthetic_run(config, BenchmarkRun(world, mode, seed), pck, mse)


FIGURES = {("open", "front"): [(0.8, 30.0), (0.6, 50.0)], ("open", "active"): [(1.0, 20.0), (0.9, 22.0)],
           ("dense", "front"): [(0.5, 40.0), (0.7, 44.0)], ("dense", "active"): [(0.9, 25.0), (0.8, 27.0)]}


def test_aggregation_means_spreads_and_the_all_column(tmp_path):
    config = small_config(tmp_path)
    fill(config, FIGURES)
    table = aggregate(load_results(config), list(config.worlds), list(config.modes))
    front_open = table[("open", "front")]["pck"]
    assert front_open.mean == pytest.approx(0.7) and front_open.count == 2
    assert front_open.spread == pytest.approx(np.std([0.8, 0.6], ddof=1))
    assert table[("dense", "active")]["mse"].mean == pytest.approx(26.0)
    # All: the mean of the world means; its spread is over the per-seed means over worlds.
    assert table[("all", "front")]["pck"].mean == pytest.approx((0.7 + 0.6) / 2)
    assert table[("all", "front")]["pck"].spread == pytest.approx(np.std([(0.8 + 0.5) / 2, (0.6 + 0.7) / 2], ddof=1))
    assert table[("all", "active")]["mse"].mean == pytest.approx((21.0 + 26.0) / 2)
    assert table[("all", "active")]["detection"].mean == pytest.approx(0.9)
    assert table[("open", "active")]["replan_median"].mean == pytest.approx(1.0)


def test_safety_figures_are_worst_cases_not_averages(tmp_path):
    config = small_config(tmp_path)
    fill(config, FIGURES)
    write_synthetic_run(config, BenchmarkRun("dense", "front", 1), 0.7, 44.0, clearance=-0.1)   # into the trunk
    write_synthetic_run(config, BenchmarkRun("dense", "active", 0), 0.9, 25.0, clearance=0.6)
    table = aggregate(load_results(config), list(config.worlds), list(config.modes))
    assert table[("dense", "front")]["collisions"].mean == 1
    assert table[("all", "front")]["collisions"].mean == 1
    assert table[("dense", "active")]["collisions"].mean == 0
    assert table[("dense", "active")]["min_clearance"].mean == pytest.approx(0.6, abs=1e-6)
    assert table[("all", "active")]["min_clearance"].mean == pytest.approx(0.6, abs=1e-6)
    assert table[("open", "active")]["min_clearance"].mean == pytest.approx(3.0, abs=1e-6)


def test_table_has_the_papers_layout_with_the_best_in_bold_and_lists_missing_runs(tmp_path):
    config = small_config(tmp_path, modes=("front", "side", "active"))
    fill(config, FIGURES)
    text = table_markdown(config, load_results(config))
    header = next(line for line in text.splitlines() if line.startswith("| Method |"))
    assert header.count("PCK") == 3 and header.count("MSE") == 3   # open, dense, all
    assert header.index("Challenging pose") < header.index("Dense") < header.index("All")
    ours = next(line for line in text.splitlines() if line.startswith("| Ours (active) |"))
    cells = [c.strip() for c in ours.strip("|").split("|")]
    assert cells[1] == f"**0.950 ± {np.std([1.0, 0.9], ddof=1):.3f}**" and cells[2].startswith("**21.0 ±")
    front = next(line for line in text.splitlines() if line.startswith("| Auto-Filmer-style front |"))
    assert "**" not in front
    side = next(line for line in text.splitlines() if line.startswith("| Auto-Filmer-style side |"))
    assert side.count("n/a") == 6
    assert "Missing runs (4): open_side_seed0, open_side_seed1, dense_side_seed0, dense_side_seed1." in text


def test_report_files_with_every_frame_in_the_csv(tmp_path):
    config = small_config(tmp_path)
    fill(config, FIGURES)
    text = write_benchmark_report(config)
    assert (tmp_path / "bench" / "table.md").read_text() == text
    assert (tmp_path / "bench" / "summary.png").stat().st_size > 10_000
    with open(tmp_path / "bench" / "frames.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    frames_per_run = int(round(config.duration * 10)) + 1
    assert len(rows) == 8 * frames_per_run
    dense_front_1 = [float(r["pck"]) for r in rows if (r["world"], r["mode"], r["seed"]) == ("dense", "front", "1")]
    assert dense_front_1 == [0.7] * frames_per_run
    assert set(FILES) <= set(os.listdir(config.run_dir(BenchmarkRun("dense", "front", 1))))


def test_command_line_options_make_the_config_and_nonsense_stops_it(capsys):
    config, report_only = parse_args(["--worlds", "open", "--modes", "front", "active", "--seeds", "1",
                                      "--duration", "10", "--jobs", "2", "--out", "x"])
    assert (config.worlds, config.modes, config.seeds, config.duration, config.jobs, config.out) == \
        (("open",), ("front", "active"), (1,), 10.0, 2, "x")
    assert not report_only and len(config.runs()) == 2
    with pytest.raises(SystemExit):
        parse_args(["--jobs", "0"])
    assert "jobs" in capsys.readouterr().err

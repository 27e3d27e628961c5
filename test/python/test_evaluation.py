"""active_hpe.evaluation: clearance to the true geometry, the run summary and the report files."""

import json
import math

import numpy as np
import pytest

from active_hpe.evaluation import RunLog, clearance_to_world, summarize, summary_markdown
from active_hpe.evaluation.report import FILES, write_report
from active_hpe.evaluation.summary import _count_entries
from active_hpe.world import World

TRUNK = [0.0, 0.0, 0.5, 5.0]     # x, y, radius, height
CANOPY = [10.0, 0.0, 6.0, 1.0]   # x, y, z, radius


def one_tree_world():
    return World.from_trunks([TRUNK], canopies=[CANOPY])


def brute_force_clearance(point, trunk, canopy, samples=400):
    """Nearest distance to densely sampled surfaces: the trunk's side and top disc, the canopy sphere."""
    x, y, r, h = trunk
    angles = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    heights = np.linspace(0, h, samples // 4)
    side = np.stack(np.broadcast_arrays(x + r * np.cos(angles)[:, None], y + r * np.sin(angles)[:, None],
                                        heights[None, :]), axis=-1).reshape(-1, 3)
    radii = np.linspace(0, r, samples // 8)
    top = np.stack(np.broadcast_arrays(x + radii[None, :] * np.cos(angles)[:, None],
                                       y + radii[None, :] * np.sin(angles)[:, None], h), axis=-1).reshape(-1, 3)
    surface = np.vstack([side, top])
    to_trunk = np.linalg.norm(surface - point, axis=1).min()
    to_canopy = np.linalg.norm(point - np.asarray(canopy[:3])) - canopy[3]
    return min(to_trunk, to_canopy)


def test_clearance_known_points():
    world = one_tree_world()
    points = [[2.0, 0.0, 1.0],    # beside the trunk: 2 - 0.5
              [0.0, 0.0, 6.0],    # 1 m above the top disc
              [1.5, 0.0, 7.0],    # above and beside the top edge: hypot(1, 2)
              [0.3, 0.0, 1.0],    # inside the trunk: negative
              [10.0, 0.0, 4.5]]   # 1.5 m below the canopy centre, radius 1
    expected = [1.5, 1.0, math.sqrt(5.0), -0.2, 0.5]
    np.testing.assert_allclose(clearance_to_world(points, world), expected, atol=1e-12)


def test_clearance_matches_brute_force_outside():
    rng = np.random.default_rng(4)
    world = one_tree_world()
    points = rng.uniform([-3, -3, 0], [12, 3, 9], size=(40, 3))
    points = points[clearance_to_world(points, world) > 0.05]
    for point, clearance in zip(points, clearance_to_world(points, world)):
        assert clearance == pytest.approx(brute_force_clearance(point, TRUNK, CANOPY), abs=0.01)


def test_clearance_without_obstacles_is_infinite():
    assert np.all(np.isinf(clearance_to_world([[0.0, 0.0, 1.0]], World())))


def test_count_entries_counts_separate_runs():
    assert _count_entries([False, True, True, False, True]) == 2
    assert _count_entries([True]) == 1
    assert _count_entries([]) == 0


def test_run_log_rejects_wrong_arity_and_round_trips(tmp_path):
    log = RunLog()
    with pytest.raises(ValueError, match="drone"):
        log.append("drone", 0.0, 1.0, 2.0)
    log.append("drone", 1.0, 1.0, 2.0, 3.0)
    log.append("drone", 0.5, 0.0, 0.0, 0.0)
    np.testing.assert_array_equal(log.times("drone"), [0.5, 1.0])    # sorted by time
    log.save(tmp_path / "run.npz")
    loaded = RunLog.load(tmp_path / "run.npz")
    np.testing.assert_array_equal(loaded.array("drone"), log.array("drone"))
    assert len(loaded) == 2


def test_a_run_log_from_before_a_column_was_added_loads_with_nan_there(tmp_path):
    old_plans = np.array([[0.5, 1.0, 2.0, 1.5, 0.5, 0.0, 4.0, 1.5, 0.0]])   # no total_cpu_ms yet
    np.savez_compressed(tmp_path / "run.npz", plans=old_plans)
    plans = RunLog.load(tmp_path / "run.npz").array("plans")
    np.testing.assert_array_equal(plans[0, :9], old_plans[0])
    assert plans.shape == (1, 10) and np.isnan(plans[0, 9])


def synthetic_log():
    """The drone flies along y = 0 from x = -3 to 3 through the trunk at the origin at 1 m height
    (one collision), 10 samples per second for 6 s; the person stands at (0, 4)."""
    log = RunLog()
    for i in range(61):
        t = 0.1 * i
        log.append("drone", t, -3.0 + t, 0.0, 1.0)
        log.append("subject", t, 0.0, 4.0, 0.0, 0.0)
    for i, in_view in enumerate([1, 1, 1, 1, 0]):
        log.append("camera_frames", 0.2 * i, in_view)
    nan = float("nan")
    log.append("pose", 0.0, 1, 1, 1.0, 4.0, 1.0, 0.0)
    log.append("pose", 0.2, 1, 1, 0.5, 16.0, 0.5, 0.5)
    log.append("pose", 0.4, 1, 0, 0.0, nan, 0.0, 1.0)    # nothing detected: no MSE
    log.append("pose", 0.8, 0, 0, nan, nan, nan, nan)    # the person out of view: not scored
    for t, ok, total in [(0.0, 1, 1.0), (0.1, 1, 2.0), (0.2, 0, 3.0)]:
        log.append("plans", t, ok, total, total / 2, total / 2, 0.0, 0.0, 1.5, 0, 0.9 * total)
    log.append("fields", 0.0, 1, 30.0, 20.0, -15.0, 0.0)
    log.append("fields", 0.2, 0, nan, nan, nan, nan)
    log.append("views", 0.0, -90.0, 4.0, 4.1)
    return log


def test_summary_figures_of_a_synthetic_run():
    summary = summarize(synthetic_log(), one_tree_world(), collision_radius=0.25, mode="active")
    pose, flight = summary["pose"], summary["flight"]
    assert pose["camera_frames"] == 5 and pose["frames_person_in_view"] == 4
    assert pose["person_in_view_rate"] == pytest.approx(0.8)
    assert pose["scored_frames"] == 3 and pose["scored_rate"] == pytest.approx(0.75)
    assert pose["pck"] == pytest.approx(0.5)
    assert pose["mse_px2"] == pytest.approx(10.0)
    assert pose["detection_rate"] == pytest.approx(0.5)
    assert pose["person_detected_rate"] == pytest.approx(2 / 3)
    assert flight["collisions"] == 1
    # Within 0.25 m of the 0.5 m trunk: |x| < 0.75, x = -3 + t on a 0.1 s grid: 15 samples.
    assert flight["time_in_collision_s"] == pytest.approx(1.5, abs=0.11)
    assert flight["min_clearance_m"] == pytest.approx(-0.5, abs=1e-9)
    assert flight["path_length_m"] == pytest.approx(6.0)
    assert flight["duration_s"] == pytest.approx(6.0)
    # |x| has median 1.5 over x in [-3, 3]: hypot(1.5, 4).
    assert flight["median_horizontal_distance_to_person_m"] == pytest.approx(math.hypot(1.5, 4.0), abs=1e-9)
    assert summary["replanning"]["plans"] == 3
    assert summary["replanning"]["success_rate"] == pytest.approx(2 / 3)
    assert summary["replanning"]["total_ms"]["median"] == pytest.approx(2.0)
    assert summary["replanning"]["total_ms"]["max"] == pytest.approx(3.0)
    assert summary["replanning"]["total_cpu_ms"]["median"] == pytest.approx(1.8)
    assert summary["perception_fields"] == {"count": 2, "valid_rate": 0.5}
    text = summary_markdown(summary)
    assert "| PCK@0.1 | 0.500 |" in text and "mode `active`" in text


def test_summary_of_an_empty_run_has_no_numbers():
    summary = summarize(RunLog(), World(), collision_radius=0.25)
    assert summary["pose"]["scored_frames"] == 0 and math.isnan(summary["pose"]["pck"])
    assert summary["flight"]["collisions"] == 0
    assert "n/a" in summary_markdown(summary)


def test_summary_rejects_a_bad_collision_radius():
    with pytest.raises(ValueError, match="collision_radius"):
        summarize(RunLog(), World(), collision_radius=0.0)


def test_report_writes_every_file_with_json_nulls(tmp_path):
    log = synthetic_log()
    log.append("pose", 1.0, 1, 0, 0.0, float("nan"), 0.0, 1.0)
    write_report(log, one_tree_world(), tmp_path / "out", collision_radius=0.25, mode="front")
    for name in FILES:
        assert (tmp_path / "out" / name).stat().st_size > 0, name
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["mode"] == "front" and summary["flight"]["collisions"] == 1
    write_report(RunLog(), World(), tmp_path / "empty", collision_radius=0.25)
    empty = json.loads((tmp_path / "empty" / "summary.json").read_text())   # strict JSON: no NaN
    assert empty["pose"]["pck"] is None and empty["flight"]["collisions"] == 0

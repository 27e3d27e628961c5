import math

import numpy as np
import pytest

from active_hpe.reliability.soak import (MB, MemorySeries, SequenceGaps, memory_growth, replanning_histogram,
                                         soak_markdown)


def series(times, rss_mb):
    s = MemorySeries()
    for t, mb in zip(times, rss_mb):
        s.add(t, mb * MB)
    return s


def test_memory_that_settles_after_the_warm_up_is_flat():
    t = np.arange(0.0, 600.0, 5.0)
    # Grows by 100 MB while loading, then stays at 300 MB with 1 MB of noise.
    rss = np.where(t < 60.0, 200.0 + t * 100.0 / 60.0, 300.0) + np.random.default_rng(0).uniform(-1, 1, t.size)
    growth = memory_growth(series(t, rss), warm_up=60.0)
    assert growth.samples == np.count_nonzero(t >= 60.0)
    assert growth.start_mb == pytest.approx(300.0, abs=1.0)
    assert abs(growth.growth_mb) < 2.0 and abs(growth.slope_mb_per_min) < 0.2
    assert not growth.grows(tolerance_mb=10.0, tolerance_fraction=0.05)


def test_a_leak_after_the_warm_up_grows():
    t = np.arange(0.0, 600.0, 5.0)
    rss = 300.0 + 0.1 * t            # 6 MB per sim minute
    growth = memory_growth(series(t, rss), warm_up=60.0)
    assert growth.slope_mb_per_min == pytest.approx(6.0, rel=1e-6)
    assert growth.growth_mb == pytest.approx(0.1 * (600.0 - 60.0) * 0.9, rel=0.05)
    assert growth.grows(tolerance_mb=10.0, tolerance_fraction=0.05)
    assert growth.peak_mb == pytest.approx(300.0 + 0.1 * 595.0)


def test_growth_below_the_relative_tolerance_is_no_growth():
    growth = memory_growth(series(np.arange(100.0, 200.0, 1.0), np.linspace(1000.0, 1030.0, 100)), warm_up=0.0)
    assert growth.growth_mb == pytest.approx(27.0, abs=1.0)
    assert not growth.grows(tolerance_mb=10.0, tolerance_fraction=0.05)   # 27 MB < 5 % of 1 GB
    assert growth.grows(tolerance_mb=10.0, tolerance_fraction=0.01)


def test_too_few_samples_after_the_warm_up_give_nothing():
    assert memory_growth(series([0.0, 10.0, 70.0, 80.0], [1, 2, 3, 4]), warm_up=60.0) is None


def test_sequence_gaps_count_missed_messages_and_restarts():
    gaps = SequenceGaps()
    for seq in [5, 6, 7, 10, 11, 15]:     # 8, 9 and 12-14 missed
        gaps.add(seq)
    assert (gaps.received, gaps.missed, gaps.restarts) == (6, 5, 0)
    for seq in [1, 2, 4]:                 # the publisher restarted, then 3 went missing
        gaps.add(seq)
    assert (gaps.received, gaps.missed, gaps.restarts) == (9, 6, 1)
    assert gaps.missed_fraction == pytest.approx(6 / 15)
    assert math.isnan(SequenceGaps().missed_fraction)


def test_replanning_histogram_bins_every_finite_time():
    histogram = dict(replanning_histogram([0.4, 0.9, 1.5, 3.0, 3.0, 12.0, 80.0, float("nan")]))
    assert histogram["0-1 ms"] == 2 and histogram["1-2 ms"] == 1 and histogram["2-5 ms"] == 2
    assert histogram["10-20 ms"] == 1 and histogram[">= 50 ms"] == 1
    assert sum(histogram.values()) == 7


def test_the_report_names_the_growing_process():
    t = np.arange(0.0, 300.0, 5.0)
    growth = {"/hpe_node": memory_growth(series(t, 400.0 + 0.2 * t), 60.0),
              "/sim_manager": memory_growth(series(t, 50.0 + 0 * t), 60.0), "/fast_exit": None}
    gaps = {"/sim/odom": SequenceGaps()}
    for seq in (1, 2, 4):
        gaps["/sim/odom"].add(seq)
    replanning = {"plans": 3, "success_rate": 1.0, "total_ms": {"median": 1.0, "p95": 2.0, "p99": 2.5, "max": 3.0},
                  "total_cpu_ms": {"median": 0.9, "p95": 1.8, "p99": 2.2, "max": 2.9}}
    text = soak_markdown("Soak", 300.0, 900.0, growth, gaps, [("camera frames rendered", 4500)], replanning,
                         replanning_histogram([1.0, 2.0, 3.0]), 10.0, 0.05, 60.0)
    assert "| /hpe_node |" in text and "GROWS" in text.split("/hpe_node")[1].split("\n")[0]
    assert "flat" in text.split("/sim_manager")[1].split("\n")[0]
    assert "too few samples" in text and "| /sim/odom | 3 | 1 |" in text and "| camera frames rendered | 4500 |" in text

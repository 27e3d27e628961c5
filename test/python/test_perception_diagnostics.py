"""Latency statistics and the diagnostics they publish."""

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus

from active_hpe.perception.diagnostics import LatencyMonitor


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_median_p95_and_rate_over_the_window():
    monitor = LatencyMonitor(window=100)
    for k in range(100):
        monitor.record(k / 20.0, {"hpe": (k + 1) * 1e-3, "total": 0.05}, "ok")
    median, p95 = monitor.latency_ms("hpe")
    assert median == pytest.approx(np.percentile(np.arange(1, 101), 50))
    assert p95 == pytest.approx(np.percentile(np.arange(1, 101), 95))
    assert monitor.rate_hz() == pytest.approx(20.0)
    assert np.isnan(monitor.latency_ms("network")[0])


def test_old_frames_leave_the_window():
    monitor = LatencyMonitor(window=3)
    for k, seconds in enumerate([1.0, 1.0, 1.0, 0.002, 0.002, 0.002]):
        monitor.record(float(k), {"hpe": seconds}, "ok")
    assert monitor.latency_ms("hpe")[0] == pytest.approx(2.0)
    assert monitor.frames == 6


def test_status_levels_and_counts():
    monitor = LatencyMonitor(window=10)
    assert monitor.status("hpe_node", "camera", 10.0).level == DiagnosticStatus.STALE
    for k in range(5):
        monitor.record(k * 0.2, {"hpe": 0.02}, "ok" if k % 2 else "no_person")
    monitor.count("stale")
    status = monitor.status("hpe_node", "camera", 10.0)      # 5 Hz < 10 Hz
    assert status.level == DiagnosticStatus.WARN
    v = values(status)
    assert v["frames_ok"] == "2" and v["frames_no_person"] == "3" and v["frames_stale"] == "1"
    assert float(v["rate_hz"]) == pytest.approx(5.0)
    assert float(v["hpe_ms_median"]) == pytest.approx(20.0)
    assert monitor.status("hpe_node", "camera", 4.0).level == DiagnosticStatus.OK

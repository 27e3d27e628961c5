"""Per-stage latency and rate of the perception pipeline, as diagnostic_msgs/DiagnosticStatus."""

import threading
from collections import Counter, deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue

STAGES = ("hpe", "normalization", "network", "total")


class LatencyMonitor:
    """Keeps the last `window` frames' stage latencies (s, wall clock) and image stamps (s, sim time).

    rate_hz is processed frames per second of the image stamps, i.e. of sim time: what the planner gets.
    Thread-safe: the node records from its image callback and reports from a timer.
    """

    def __init__(self, window=100):
        if not (isinstance(window, int) and window >= 2):
            raise ValueError(f"LatencyMonitor window must be an integer >= 2, got {window!r}")
        self._latencies = {stage: deque(maxlen=window) for stage in STAGES}
        self._stamps = deque(maxlen=window)
        self.frames = 0
        self.outcomes = Counter()   # "ok", "no_person", ..., and dropped-frame reasons
        self._lock = threading.Lock()

    def record(self, stamp, timings, outcome):
        """One processed frame: its image stamp (s), {stage: seconds} and its outcome."""
        with self._lock:
            self.frames += 1
            self.outcomes[outcome] += 1
            self._stamps.append(stamp)
            for stage, seconds in timings.items():
                if stage in self._latencies:
                    self._latencies[stage].append(seconds)

    def count(self, outcome):
        """A frame that was not processed (stale, bad image, no transform)."""
        with self._lock:
            self.outcomes[outcome] += 1

    def latency_ms(self, stage):
        """(median, p95) in ms of a stage over the window, NaN if none yet."""
        with self._lock:
            values = list(self._latencies[stage])
        if not values:
            return float("nan"), float("nan")
        median, p95 = np.percentile(np.asarray(values) * 1e3, [50, 95])
        return float(median), float(p95)

    def rate_hz(self):
        with self._lock:
            stamps = list(self._stamps)
        if len(stamps) < 2 or not stamps[-1] > stamps[0]:
            return float("nan")
        return (len(stamps) - 1) / (stamps[-1] - stamps[0])

    def status(self, name, hardware_id, min_rate_hz):
        """A DiagnosticStatus: OK, WARN when the rate falls below min_rate_hz, STALE before two frames."""
        rate = self.rate_hz()
        values = [KeyValue(key="rate_hz", value=f"{rate:.2f}"), KeyValue(key="frames", value=str(self.frames))]
        for stage in STAGES:
            median, p95 = self.latency_ms(stage)
            values += [KeyValue(key=f"{stage}_ms_median", value=f"{median:.2f}"),
                       KeyValue(key=f"{stage}_ms_p95", value=f"{p95:.2f}")]
        with self._lock:
            outcomes = sorted(self.outcomes.items())
        values += [KeyValue(key=f"frames_{outcome}", value=str(n)) for outcome, n in outcomes]
        if not np.isfinite(rate):
            level, message = DiagnosticStatus.STALE, "waiting for images"
        elif rate < min_rate_hz:
            level, message = DiagnosticStatus.WARN, f"{rate:.1f} Hz < {min_rate_hz:.1f} Hz"
        else:
            level, message = DiagnosticStatus.OK, f"{rate:.1f} Hz"
        return DiagnosticStatus(level=level, name=name, message=message, hardware_id=hardware_id, values=values)

"""The soak run's bookkeeping, ROS-free: each process's memory over time and whether it still grows
after a warm-up, and the messages a subscriber never saw (gaps in a topic's header sequence numbers).
active_hpe.ros.soak_monitor feeds them from a running system; scripts/soak runs the dense forest with them."""

import math
from dataclasses import dataclass, field

import numpy as np

MB = 1024.0 * 1024.0


@dataclass
class MemorySeries:
    """RSS samples of one process: (sim time s, bytes)."""
    times: list = field(default_factory=list)
    rss: list = field(default_factory=list)

    def add(self, t, rss_bytes):
        self.times.append(float(t))
        self.rss.append(float(rss_bytes))


@dataclass(frozen=True)
class MemoryGrowth:
    samples: int             # after the warm-up
    start_mb: float          # median RSS of the first `window` of the samples after the warm-up
    end_mb: float            # median RSS of the last `window`
    growth_mb: float         # end - start
    slope_mb_per_min: float  # least-squares slope over the samples after the warm-up, per sim minute
    peak_mb: float

    def grows(self, tolerance_mb, tolerance_fraction):
        """Whether the end is higher than the start by more than both tolerances allow."""
        return self.growth_mb > max(tolerance_mb, tolerance_fraction * self.start_mb)


def memory_growth(series, warm_up, window=0.1):
    """MemoryGrowth of the samples at sim time >= warm_up (s); window is the fraction of them whose
    median makes the start and the end (at least 3 samples each). None with fewer than 6 samples."""
    t = np.asarray(series.times, dtype=np.float64)
    rss = np.asarray(series.rss, dtype=np.float64) / MB
    keep = t >= warm_up
    t, rss = t[keep], rss[keep]
    if len(t) < 6:
        return None
    n = max(3, int(math.ceil(window * len(t))))
    start, end = float(np.median(rss[:n])), float(np.median(rss[-n:]))
    slope = float(np.polyfit(t / 60.0, rss, 1)[0]) if np.ptp(t) > 0 else 0.0
    return MemoryGrowth(int(len(t)), start, end, end - start, slope, float(rss.max()))


class SequenceGaps:
    """Messages of one topic that a subscriber missed, from the header sequence numbers the publisher
    sets. A number at or below the last one starts a new stream (a restarted publisher)."""

    def __init__(self):
        self.received = 0
        self.missed = 0
        self.restarts = 0
        self._last = None

    def add(self, seq):
        self.received += 1
        if self._last is not None:
            if seq > self._last:
                self.missed += seq - self._last - 1
            else:
                self.restarts += 1
        self._last = seq

    @property
    def missed_fraction(self):
        total = self.received + self.missed
        return self.missed / total if total else float("nan")


# ms: the bins of the replanning-time histogram (the last one is open).
REPLANNING_BINS_MS = (0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0)


def replanning_histogram(total_ms):
    """[(bin label, count)] of replanning times (ms) over REPLANNING_BINS_MS; NaN times are not counted."""
    values = np.asarray(total_ms, dtype=np.float64)
    values = values[np.isfinite(values)]
    edges = list(REPLANNING_BINS_MS) + [math.inf]
    counts, _ = np.histogram(values, bins=edges)
    labels = [f"{lo:g}-{hi:g} ms" for lo, hi in zip(edges[:-2], edges[1:-1])] + [f">= {edges[-2]:g} ms"]
    return list(zip(labels, (int(c) for c in counts)))


def _fmt(value, digits=1):
    return "n/a" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}f}"


def soak_markdown(title, sim_seconds, wall_seconds, growth, gaps, pipeline, replanning, histogram, tolerance_mb,
                  tolerance_fraction, warm_up):
    """A markdown report. growth: {process: MemoryGrowth or None}; gaps: {topic: SequenceGaps};
    pipeline: [(what, value)] about the run; replanning: the run summary's replanning dict (evaluation.summary);
    histogram: replanning_histogram()."""
    lines = [f"# {title}", "",
             f"{_fmt(sim_seconds)} s of sim time in {_fmt(wall_seconds / 60.0)} min of wall time; memory after a "
             f"warm-up of {_fmt(warm_up, 0)} s, growing = end above start by more than "
             f"max({_fmt(tolerance_mb, 0)} MB, {100 * tolerance_fraction:.0f} %).", "",
             "| process | RSS start (MB) | end (MB) | growth (MB) | slope (MB/min) | peak (MB) | verdict |",
             "|---|---|---|---|---|---|---|"]
    for name, g in sorted(growth.items()):
        if g is None:
            lines.append(f"| {name} | n/a | n/a | n/a | n/a | n/a | too few samples |")
            continue
        verdict = "GROWS" if g.grows(tolerance_mb, tolerance_fraction) else "flat"
        lines.append(f"| {name} | {_fmt(g.start_mb)} | {_fmt(g.end_mb)} | {_fmt(g.growth_mb)} | "
                     f"{_fmt(g.slope_mb_per_min, 2)} | {_fmt(g.peak_mb)} | {verdict} |")
    lines += ["", "| topic | received | missed (sequence gaps) | missed | publisher restarts |", "|---|---|---|---|---|"]
    for topic, g in sorted(gaps.items()):
        lines.append(f"| {topic} | {g.received} | {g.missed} | {_fmt(100 * g.missed_fraction, 2)} % | {g.restarts} |")
    lines += ["", "| run | value |", "|---|---|"] + [f"| {what} | {value} |" for what, value in pipeline]
    total, cpu = replanning["total_ms"], replanning["total_cpu_ms"]
    lines += ["", f"Replanning: {replanning['plans']} plans, success rate {_fmt(replanning['success_rate'], 3)}; "
                  f"total time median {_fmt(total['median'], 2)} ms, p95 {_fmt(total['p95'], 2)} ms, "
                  f"p99 {_fmt(total['p99'], 2)} ms, max {_fmt(total['max'], 2)} ms; the planner thread's CPU time "
                  f"median {_fmt(cpu['median'], 2)} ms, p95 {_fmt(cpu['p95'], 2)} ms, p99 {_fmt(cpu['p99'], 2)} ms, "
                  f"max {_fmt(cpu['max'], 2)} ms.", "",
              "| replanning time | plans |", "|---|---|"] + [f"| {label} | {count} |" for label, count in histogram]
    return "\n".join(lines + [""])

"""Where the CPU of a simulated second goes: per-thread CPU times of the loop's processes, read twice
(at the start and the end of a stretch of sim time) and turned into CPU ms per simulated second, by
process and by what its threads do (their names: llvmpipe's rasteriser threads, mediapipe's
inference threads, the rest of the process).

Linux only: thread names come from /proc/<pid>/task/<tid>/comm. ROS-free; active_hpe.ros.profile_monitor
finds the processes of a running loop and takes the readings."""

import re
from dataclasses import dataclass

import psutil

# Thread name -> what the thread does; the first pattern that matches names it.
THREAD_ROLES = (
    (re.compile(r"^llvmpipe-\d+$"), "rasterisation (llvmpipe threads)"),
    (re.compile(r"^mediapipe"), "BlazePose inference (mediapipe threads)"),
)
OTHER_THREADS = "the process's other threads"


def thread_role(name):
    for pattern, role in THREAD_ROLES:
        if pattern.search(name):
            return role
    return OTHER_THREADS


def _thread_name(pid, tid):
    try:
        with open(f"/proc/{pid}/task/{tid}/comm", encoding="utf-8") as stream:
            return stream.read().strip()
    except OSError:
        return ""


def read_threads(pid):
    """{(tid, name): CPU s (user + system)} of every thread of a live process; psutil.Error if it is gone."""
    return {(t.id, _thread_name(pid, t.id)): t.user_time + t.system_time for t in psutil.Process(pid).threads()}


@dataclass(frozen=True)
class ComponentCpu:
    process: str            # the node (or master) the process runs
    role: str               # what its threads do (THREAD_ROLES, or OTHER_THREADS)
    cpu_ms_per_sim_s: float


def cpu_per_sim_second(before, after, sim_seconds):
    """ComponentCpus, most CPU first, from two readings {process: read_threads(...)} over sim_seconds.
    A thread that started between the readings counts from 0; one that ended counts nothing (its CPU
    stays in no reading). A process in one reading only is left out."""
    if not sim_seconds > 0:
        raise ValueError(f"sim_seconds must be > 0, got {sim_seconds}")
    totals = {}
    for process in set(before) & set(after):
        for thread, cpu in after[process].items():
            used = cpu - before[process].get(thread, 0.0)
            key = (process, thread_role(thread[1]))
            totals[key] = totals.get(key, 0.0) + max(used, 0.0)
    rows = [ComponentCpu(process, role, 1000.0 * seconds / sim_seconds) for (process, role), seconds in totals.items()]
    return sorted(rows, key=lambda row: -row.cpu_ms_per_sim_s)


def profile_markdown(rows, sim_seconds, wall_seconds, cores, title):
    """The table of a profile: CPU ms per sim s by component, their sum against what the cores gave."""
    total = sum(row.cpu_ms_per_sim_s for row in rows)
    wall_ms_per_sim_s = 1000.0 * wall_seconds / sim_seconds
    available = cores * wall_ms_per_sim_s
    lines = [f"## {title}", "",
             f"{sim_seconds:.1f} s of sim time in {wall_seconds:.1f} s of wall time: real-time factor "
             f"{sim_seconds / wall_seconds:.2f}; a simulated second took {wall_ms_per_sim_s:.0f} ms of wall time, "
             f"{available:.0f} ms of CPU on {cores} cores, of which the loop used {total:.0f} ms "
             f"({100.0 * total / available:.0f} %); the rest is waiting (lockstep hand-overs, idle cores).", "",
             "| process | threads | CPU ms per sim s | share of the loop's CPU |", "|---|---|---|---|"]
    for row in rows:
        if row.cpu_ms_per_sim_s < 0.5:
            continue
        lines.append(f"| {row.process} | {row.role} | {row.cpu_ms_per_sim_s:.0f} | {100.0 * row.cpu_ms_per_sim_s / total:.1f} % |")
    lines.append(f"| all | | {total:.0f} | 100 % |")
    return "\n".join(lines) + "\n"

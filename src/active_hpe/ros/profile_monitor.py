"""The profile's monitor (needs rospy and a master): reads the CPU time of every thread of the
launch's processes once the warm-up's sim time has passed and again `duration` s of sim time later,
and writes profile.md and profile.json (active_hpe.reliability.cpu_profile) into --out.

    python3 -m active_hpe.ros.profile_monitor --out DIR --launch-pid PID [--warm-up 3] [--duration 10]
        [--title TITLE]
(scripts/profile starts the launch and this.)"""

import argparse
import json
import os
import threading
import time
from dataclasses import asdict

import psutil
import rosgraph
import rosnode
import rospy
from rosgraph_msgs.msg import Clock

from ..reliability.cpu_profile import cpu_per_sim_second, profile_markdown, read_threads
from ..reliability.sim_time import SimTimeTracker
from .processes import node_pid
from .soak_monitor import wait_for_sim_time_parameter

WALL_TIMEOUT = 1800.0   # s: a loop that makes no sim time in this long is stuck


def process_labels(launch_pid):
    """{pid: label} of every process the launch started: its node's name, a nodelet manager's with
    the nodelets it runs (their work is its CPU; each `nodelet load` process only keeps the bond), else
    the program's name (the master)."""
    names = {}
    for name in rosnode.get_node_names():
        if name == rospy.get_name():
            continue
        try:
            names.setdefault(node_pid(name, rospy.get_name()), []).append(name)
        except (RuntimeError, OSError, rosgraph.MasterError):
            continue
    children, hosted = [], {}
    for child in psutil.Process(launch_pid).children(recursive=True):
        try:
            command = child.cmdline()
            children.append((child, command))
        except psutil.Error:
            continue
        if len(command) >= 4 and os.path.basename(command[0]) == "nodelet" and command[1] == "load":
            hosted.setdefault(command[3].lstrip("/"), []).extend(names.get(child.pid, []))
    labels = {}
    for child, command in children:
        nodes = sorted(names.get(child.pid, []))
        label = ", ".join(nodes) if nodes else child.name()
        if len(command) >= 2 and os.path.basename(command[0]) == "nodelet":
            if command[1] == "manager":
                inside = sorted(hosted.get(label.lstrip("/"), []))
                label += f" (runs {', '.join(inside)})" if inside else ""
            elif command[1] == "load":
                label += " (nodelet loader)"
        labels[child.pid] = label
    return labels


def read_all(labels):
    reading = {}
    for pid, label in labels.items():
        try:
            reading[label] = read_threads(pid)
        except psutil.Error:
            continue
    return reading


class SimClock:
    def __init__(self):
        self.lock = threading.Lock()
        self.tracker = SimTimeTracker()
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=100)

    def on_clock(self, msg):
        with self.lock:
            self.tracker.update(msg.clock.to_sec())

    def elapsed(self):
        with self.lock:
            return self.tracker.elapsed

    def wait_until(self, seconds, deadline):
        while self.elapsed() < seconds:
            if time.monotonic() > deadline or rospy.is_shutdown():
                raise SystemExit(f"profile_monitor: sim time stopped at {self.elapsed():.1f} s (waiting for {seconds} s)")
            time.sleep(0.05)
        return self.elapsed()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--launch-pid", type=int, required=True)
    parser.add_argument("--warm-up", type=float, default=3.0, help="s of sim time before the first reading")
    parser.add_argument("--duration", type=float, default=10.0, help="s of sim time between the readings")
    parser.add_argument("--title", default="Where a simulated second goes")
    args = parser.parse_args(argv)
    if not (args.warm_up >= 0 and args.duration > 0):
        parser.error("--warm-up must be >= 0 and --duration > 0")
    wait_for_sim_time_parameter(timeout=120.0, caller_id="/profile_monitor")
    rospy.init_node("profile_monitor", disable_signals=True)
    clock = SimClock()
    deadline = time.monotonic() + WALL_TIMEOUT
    start_sim = clock.wait_until(args.warm_up, deadline)
    labels = process_labels(args.launch_pid)
    before, start_wall = read_all(labels), time.monotonic()
    end_sim = clock.wait_until(args.warm_up + args.duration, deadline)
    after, end_wall = read_all(labels), time.monotonic()
    sim_seconds, wall_seconds = end_sim - start_sim, end_wall - start_wall
    rows = cpu_per_sim_second(before, after, sim_seconds)
    cores = len(os.sched_getaffinity(0))
    markdown = profile_markdown(rows, sim_seconds, wall_seconds, cores, args.title)
    with open(os.path.join(args.out, "profile.md"), "w", encoding="utf-8") as stream:
        stream.write(markdown)
    with open(os.path.join(args.out, "profile.json"), "w", encoding="utf-8") as stream:
        json.dump({"sim_seconds": sim_seconds, "wall_seconds": wall_seconds, "cores": cores,
                   "components": [asdict(row) for row in rows]}, stream, indent=1)
    print(markdown)
    rospy.signal_shutdown("profile taken")


if __name__ == "__main__":
    main()

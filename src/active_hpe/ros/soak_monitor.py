"""The soak run's monitor (needs rospy and a master): samples every node's RSS, counts what each
watched topic's subscriber missed, records the run (evaluation's RosRunRecorder: replanning times,
the drone's path) and writes soak.json and soak.md when the launch it watches ends.

    python3 -m active_hpe.ros.soak_monitor --out DIR --world-file WORLD.yaml --launch-pid PID
        [--warm-up 60] [--sample-period 5] [--tolerance-mb 10] [--tolerance-fraction 0.05]
(scripts/soak starts the launch and this.)"""

import argparse
import json
import re
import threading
import time
from dataclasses import asdict

import psutil
import rosgraph
import rosnode
import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import CameraInfo

from ..evaluation.summary import summarize
from ..msg import Bspline, HumanState, Keypoints2D, PerceptionField, PoseMetrics, PositionCommand
from ..reliability.sim_time import SimTimeTracker
from ..reliability.soak import MemorySeries, SequenceGaps, memory_growth, replanning_histogram, soak_markdown
from ..world import load_world
from .processes import node_pid
from .recorder import RosRunRecorder

# Topics whose sequence numbers are watched (no images: a second copy of them would load the machine).
WATCHED = {
    "/sim/odom": Odometry, "/sim/position_cmd": PositionCommand, "/human/state": HumanState,
    "/camera/depth/camera_info": CameraInfo, "/camera/gt_keypoints": Keypoints2D, "/hpe/keypoints": Keypoints2D,
    "/hpe/perception_field": PerceptionField, "/planning/bspline": Bspline, "/metrics/pose": PoseMetrics,
}
UNACKNOWLEDGED = re.compile(r"lockstep: (\d+) camera frames went unacknowledged")


class SoakMonitor:
    def __init__(self):
        self.recorder = RosRunRecorder()
        self.clock = SimTimeTracker()
        self.lock = threading.Lock()
        self.gaps = {topic: SequenceGaps() for topic in WATCHED}
        self.memory = {}        # node name -> MemorySeries
        self.pids = {}          # node name -> pid
        self.unacknowledged = 0
        # Read now: the master is gone by the time of the report.
        self.collision_radius = rospy.get_param("/quadrotor_sim/collision_radius", 0.25)
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=100)
        for topic, message in WATCHED.items():
            rospy.Subscriber(topic, message, self.on_message, callback_args=topic, queue_size=200)

    def on_clock(self, msg):
        with self.lock:
            self.clock.update(msg.clock.to_sec())

    def on_message(self, msg, topic):
        with self.lock:
            self.gaps[topic].add(msg.header.seq)

    def on_log(self, msg):
        found = UNACKNOWLEDGED.search(msg.msg)
        if found:
            self.unacknowledged = max(self.unacknowledged, int(found.group(1)))

    def sample_memory(self):
        """One RSS reading of every node's process (nodelets: their manager's), this monitor's own aside:
        it keeps the whole run in memory by design."""
        t = self.clock.elapsed
        for name in set(rosnode.get_node_names()) - {rospy.get_name()}:
            try:
                if name not in self.pids:
                    self.pids[name] = node_pid(name, rospy.get_name())
                rss = psutil.Process(self.pids[name]).memory_info().rss
            except (RuntimeError, OSError, psutil.Error, rosgraph.MasterError):
                self.pids.pop(name, None)   # gone, or not answering: asked again next time
                continue
            self.memory.setdefault(name, MemorySeries()).add(t, rss)

    def report(self, args, wall_seconds):
        world = load_world(args.world_file)
        log = self.recorder.snapshot()
        summary = summarize(log, world, self.collision_radius, mode="active")
        growth = {name: memory_growth(series, args.warm_up) for name, series in self.memory.items()}
        frames = self.gaps["/camera/depth/camera_info"].received
        pipeline = [("camera frames rendered", frames),
                    ("perception fields (frames hpe_node answered)", self.gaps["/hpe/perception_field"].received),
                    ("frames the simulator went on without an acknowledgement", self.unacknowledged),
                    ("collisions with the true trunks and canopies", summary["flight"]["collisions"]),
                    ("minimum clearance (m)", round(summary["flight"]["min_clearance_m"], 2))]
        histogram = replanning_histogram(log.column("plans", "total_ms"))
        markdown = soak_markdown(f"Soak: {world.name}, {self.clock.elapsed:.0f} s of sim time", self.clock.elapsed,
                                 wall_seconds, growth, self.gaps, pipeline, summary["replanning"], histogram,
                                 args.tolerance_mb, args.tolerance_fraction, args.warm_up)
        memory = {}
        for name, series in self.memory.items():
            g = growth[name]
            memory[name] = {"growth": asdict(g) if g else None,
                            "grows": bool(g and g.grows(args.tolerance_mb, args.tolerance_fraction)),
                            "samples_sim_s_rss_bytes": list(zip(series.times, series.rss))}
        data = {"sim_seconds": self.clock.elapsed, "wall_seconds": wall_seconds, "warm_up_s": args.warm_up,
                "memory": memory,
                "sequence_gaps": {topic: {"received": g.received, "missed": g.missed, "restarts": g.restarts}
                                  for topic, g in self.gaps.items()},
                "pipeline": dict(pipeline), "replanning": summary["replanning"],
                "replanning_histogram": dict(histogram), "flight": summary["flight"]}
        with open(f"{args.out}/soak.json", "w") as f:
            json.dump(data, f, indent=1)
        with open(f"{args.out}/soak.md", "w") as f:
            f.write(markdown)
        return markdown


def wait_for_sim_time_parameter(timeout, caller_id="/soak_monitor"):
    """rospy reads /use_sim_time once, at init_node: wait until the launch has set it."""
    master = rosgraph.Master(caller_id)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if master.hasParam("/use_sim_time"):
                return
        except (OSError, rosgraph.MasterError):
            pass
        time.sleep(0.5)
    raise SystemExit(f"{caller_id.lstrip('/')}: no /use_sim_time on the master: did the launch start?")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--world-file", required=True)
    parser.add_argument("--launch-pid", type=int, required=True, help="the roslaunch whose end ends the soak")
    parser.add_argument("--warm-up", type=float, default=60.0, help="s of sim time before memory must stay flat")
    parser.add_argument("--sample-period", type=float, default=5.0, help="wall s between memory readings")
    parser.add_argument("--tolerance-mb", type=float, default=10.0)
    parser.add_argument("--tolerance-fraction", type=float, default=0.05)
    args = parser.parse_args(argv)
    if not (args.warm_up >= 0 and args.sample_period > 0 and args.tolerance_mb >= 0 and args.tolerance_fraction >= 0):
        parser.error("--warm-up, --tolerance-* must be >= 0 and --sample-period > 0")
    wait_for_sim_time_parameter(timeout=120.0)
    rospy.init_node("soak_monitor", disable_signals=True)
    monitor = SoakMonitor()
    start = time.monotonic()
    while psutil.pid_exists(args.launch_pid) and psutil.Process(args.launch_pid).status() != psutil.STATUS_ZOMBIE:
        try:
            monitor.sample_memory()
        except (OSError, rosgraph.MasterError, rosnode.ROSNodeIOException):
            break   # the master is gone: the launch is ending
        time.sleep(args.sample_period)
    print(monitor.report(args, time.monotonic() - start))
    rospy.signal_shutdown("soak over")


if __name__ == "__main__":
    main()

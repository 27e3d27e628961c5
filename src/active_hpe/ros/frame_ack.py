"""A node's part in the simulator's lockstep (config/sim.yaml clock/acknowledgers).

The simulator holds sim time at every camera frame until each acknowledger has acknowledged that
frame on /sim/frame_ack (a std_msgs/Header stamped with the frame's time, frame_id = the node's name),
and holds time 0 until each has said it is ready (an acknowledgement stamped 0). A node says it is
ready, again and again while sim time stands at 0 (a restarted simulator starts there too), once
its own condition holds, e.g. that its input topics are connected.
"""

import threading

import rospy
from std_msgs.msg import Header

TOPIC = "/sim/frame_ack"
READY_PERIOD = 0.25   # wall s between two "ready" acknowledgements while sim time is 0


def pop_frame_ack(params):
    """The ~frame_ack flag taken out of a node's private parameters (the node's wiring, not its
    library's config); ValueError if it is not a bool."""
    frame_ack = params.pop("frame_ack", False)
    if not isinstance(frame_ack, bool):
        raise ValueError(f"parameter ~frame_ack must be a bool, got {frame_ack!r}")
    return frame_ack


class FrameAcknowledger:
    def __init__(self, ready, name=None):
        """ready: a callable, true once the node can handle a frame; name: the node's name."""
        self.name = name or rospy.get_name()
        self.ready = ready
        self.publisher = rospy.Publisher(TOPIC, Header, queue_size=10)
        self.thread = threading.Thread(target=self.announce, name="frame_ack_ready", daemon=True)
        self.thread.start()

    def acknowledge(self, stamp):
        """This node is done with the frame stamped stamp (rospy.Time)."""
        self.publisher.publish(Header(stamp=stamp, frame_id=self.name))

    def announce(self):
        # Wall time: sim time does not move until every acknowledger is ready.
        while not rospy.is_shutdown():
            if rospy.Time.now().is_zero() and self.ready():
                self.acknowledge(rospy.Time(0))
            rospy.rostime.wallsleep(READY_PERIOD)

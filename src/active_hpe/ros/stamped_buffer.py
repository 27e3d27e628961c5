"""The latest stamped messages of a topic, to pick the one that belongs to a given time.

A node that renders or estimates a frame needs the person as they were at the frame's time, not
the newest state that happens to have arrived: with the simulator in lockstep, which one that is
depends on the order of messages on different connections, and the result would not repeat.
"""

import collections
import threading


class StampedBuffer:
    def __init__(self, maxlen):
        self.messages = collections.deque(maxlen=maxlen)
        self.lock = threading.Lock()
        self.arrived = threading.Condition(self.lock)

    def append(self, msg):
        """msg: a message with a header; kept in arrival order."""
        with self.arrived:
            self.messages.append(msg)
            self.arrived.notify_all()

    def nearest(self, stamp, max_offset, wait=0.0):
        """The message whose stamp is nearest stamp (rospy.Time), None if none within max_offset s;
        first waiting up to `wait` wall s for one stamped at or after stamp (wait_until)."""
        if wait > 0.0:
            self.wait_until(stamp, wait)
        with self.lock:
            best = min(self.messages, key=lambda m: abs((m.header.stamp - stamp).to_sec()), default=None)
        if best is None or abs((best.header.stamp - stamp).to_sec()) > max_offset:
            return None
        return best

    def wait_until(self, stamp, timeout):
        """Waits up to timeout wall s for a message stamped at or after stamp; True if there is one."""
        with self.arrived:
            return self.arrived.wait_for(lambda: any(m.header.stamp >= stamp for m in self.messages), timeout)

"""StampedBuffer: the message of a given time among the latest, and the wait for one not yet come."""

import threading
import time
from types import SimpleNamespace

import rospy

from active_hpe.ros.stamped_buffer import StampedBuffer


def stamped(seconds):
    return SimpleNamespace(header=SimpleNamespace(stamp=rospy.Time.from_sec(seconds)))


def test_nearest_picks_the_closest_stamp_within_the_offset():
    buffer = StampedBuffer(maxlen=3)
    assert buffer.nearest(rospy.Time.from_sec(1.0), 0.5) is None
    for t in (0.9, 1.0, 1.1, 1.2):      # the oldest falls out
        buffer.append(stamped(t))
    assert buffer.nearest(rospy.Time.from_sec(1.04), 0.5).header.stamp.to_sec() == 1.0
    assert buffer.nearest(rospy.Time.from_sec(0.9), 0.05) is None     # 0.9 is gone, 1.0 too far
    assert buffer.nearest(rospy.Time.from_sec(5.0), 0.5) is None


def test_wait_until_returns_once_a_message_of_that_time_arrives():
    buffer = StampedBuffer(maxlen=3)
    buffer.append(stamped(1.0))
    assert buffer.wait_until(rospy.Time.from_sec(1.0), 0.0)
    start = time.monotonic()
    assert not buffer.wait_until(rospy.Time.from_sec(2.0), 0.05)       # times out
    assert time.monotonic() - start >= 0.05
    threading.Timer(0.05, buffer.append, args=(stamped(2.0),)).start()
    assert buffer.wait_until(rospy.Time.from_sec(2.0), 5.0)
    assert buffer.nearest(rospy.Time.from_sec(2.0), 0.01) is not None
    threading.Timer(0.05, buffer.append, args=(stamped(3.0),)).start()
    assert buffer.nearest(rospy.Time.from_sec(3.0), 0.01, wait=5.0) is not None   # waited for it

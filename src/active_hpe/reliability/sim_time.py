"""SimTimeTracker: how much sim time has passed, across a clock that can jump backwards.

A restarted simulator starts its clock again from 0: rospy.sleep then raises and "now - start" goes
negative. The tracker sums the forward steps of the times it is shown and counts the jumps back, so
a test can wait for "N s of sim time" however often the clock restarts."""


class SimTimeTracker:
    def __init__(self):
        self.last = None        # s: the latest time seen
        self.elapsed = 0.0      # s of sim time seen to pass, forward steps only
        self.jumps_back = 0

    def update(self, t):
        """Shows the tracker sim time t (s); returns True when t is earlier than the last time."""
        jumped = self.last is not None and t < self.last
        if jumped:
            self.jumps_back += 1
        elif self.last is not None:
            self.elapsed += t - self.last
        self.last = t
        return jumped

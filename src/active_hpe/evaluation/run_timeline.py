"""RunTimeline: one forward-running time axis for a run whose sim clock can jump backwards.

A restarted simulator starts its clock again from 0. The other nodes drop what they kept of the old
clock and carry on; the recorder carries on too but keeps what it recorded before, so the summary
(durations, path lengths, nearest-in-time matches) must see one axis on which time runs forward.
Each stamp is shifted by the size of the jumps back so far (the run time), and a message stamped on
the old clock that arrives after a jump (ahead of the new clock) is dropped, as the planner drops
the inputs of the old clock."""

from ..reliability.sim_time import SimTimeTracker


class RunTimeline:
    def __init__(self, tolerance=1.0):
        self.tolerance = tolerance   # s: how far a stamp may lead the clock (a publisher's newer /clock)
        self.clock = SimTimeTracker()
        self.offset = 0.0            # s: run time minus the current clock's time
        self.dropped = 0             # messages of an old clock dropped after a jump

    def tick(self, now):
        """Shows the timeline the clock's time now (s); returns True when the clock jumped back."""
        previous = self.clock.last
        jumped = self.clock.update(now)
        if jumped:
            self.offset += previous - now
        return jumped

    def run_time(self, stamp):
        """The run time (s) of a message stamp (s) on the current clock; None for a stamp of an old clock."""
        if self.clock.jumps_back and stamp > self.clock.last + self.tolerance:
            self.dropped += 1
            return None
        return stamp + self.offset

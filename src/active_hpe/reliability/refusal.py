"""Runs a node with a nonsense parameter and tells whether it refused to start, naming the parameter
(the bad-parameter rostests, test/rostest/params_*.test)."""

import subprocess
from dataclasses import dataclass


@dataclass(frozen=True)
class Refusal:
    command: tuple
    returncode: object      # None: still running at the timeout (then killed)
    output: str             # stdout and stderr together

    def refused_naming(self, text):
        """It stopped by itself with a failure, and said `text`."""
        return self.returncode not in (None, 0) and text in self.output


def start_refused(command, timeout):
    """Runs `command` (a list) for up to `timeout` wall seconds; a Refusal of what it did."""
    process = subprocess.Popen(list(command), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               errors="replace")
    try:
        output, _ = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        output, _ = process.communicate()
        return Refusal(tuple(command), None, output)
    return Refusal(tuple(command), process.returncode, output)

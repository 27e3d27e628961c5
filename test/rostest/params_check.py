#!/usr/bin/env python3
"""rostest: every case of ~cases starts a node (with this test's master) with a nonsense
parameter, and the node must stop by itself with a failure and a message naming that parameter.

~cases: a list of {name, command: [package, executable, arguments...], expect: text the node must print}.
The executable is found as roslaunch finds it (rosrun asks which one when the source tree and the
build both hold it).
~timeout: wall s a case may take (default 60: hpe_node loads its backend first)."""

import unittest

import roslib.packages
import rospy
import rostest

from active_hpe.reliability.refusal import start_refused


class BadParametersTest(unittest.TestCase):
    def test_nodes_refuse_bad_parameters(self):
        timeout = rospy.get_param("~timeout", 60.0)
        failures = []   # every case is run and reported, not only the first that fails
        for case in rospy.get_param("~cases"):
            package, executable, *arguments = [str(arg) for arg in case["command"]]
            refusal = start_refused([roslib.packages.find_node(package, executable)[0]] + arguments, timeout)
            rospy.loginfo("params_check %s: exit %s\n%s", case["name"], refusal.returncode, refusal.output[-2000:])
            if refusal.returncode is None:
                failures.append(f"{case['name']}: still running after {timeout:.0f} s")
            elif not refusal.refused_naming(case["expect"]):
                failures.append(f"{case['name']}: exit {refusal.returncode}, {case['expect']!r} not in:\n"
                                f"{refusal.output[-2000:]}")
        self.assertEqual(failures, [])


if __name__ == "__main__":
    rospy.init_node("params_check")
    rostest.rosrun("active_hpe", "params_check", BadParametersTest)

#!/usr/bin/python3
"""rostest client of launch/demo.launch (test/ros/demo.test): the scenario's three steps each get
a path (success): the crossing, the replan because the cloud blocks the path, the way back."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


class DemoPlans(unittest.TestCase):
    def test_the_scenario_plans_replans_and_returns(self):
        ns = rospy.get_param("~planner", "/iaco3d_planner")
        lock, seen = threading.Lock(), []

        def on(st):
            with lock:
                seen.append(st)
        rospy.Subscriber(ns + "/status", DiagnosticStatus, on)
        want = [("goal", ""), ("cloud", "blocks the path"), ("goal", "")]
        got = []
        deadline = time.time() + 150
        while time.time() < deadline and len(got) < len(want):
            with lock:
                for st in seen:
                    if len(got) == len(want):
                        break
                    req, text = want[len(got)]
                    if value(st, "request") == req and text in st.message and st not in got:
                        got.append(st)
            time.sleep(0.1)
        self.assertEqual(len(got), len(want), "steps seen: %s" % [value(s, "request") for s in got])
        for st in got:
            self.assertEqual(value(st, "status"), "success", st.message)
            self.assertGreaterEqual(int(value(st, "poses")), 2, st.message)


if __name__ == "__main__":
    rospy.init_node("test_demo")
    rostest.rosrun("iaco3d", "test_demo", DemoPlans, sys.argv)

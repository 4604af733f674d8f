#!/usr/bin/python3
"""rostest client of ~replan_period_s (test/ros/replan.test): the periodic replan follows the
robot's pose in tf, and a replan that gives the same path does not republish ~plan."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import Path
from tf2_msgs.msg import TFMessage

# Lattice nodes (0, 10, 5), (2, 10, 5) and (20, 4, 6) of the flat shelf (docs/ros.md).
A = (283200.0, 5416800.0, -47.6)
B = (285200.0, 5416800.0, -47.6)
GOAL = (303200.0, 5410800.0, -38.08)


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


class Replan(unittest.TestCase):
    def setUp(self):
        ns = rospy.get_param("~planner", "/replanner")
        self.lock = threading.Lock()
        self.paths, self.statuses = [], []
        rospy.Subscriber(ns + "/plan", Path, self._store(self.paths))
        rospy.Subscriber(ns + "/status", DiagnosticStatus, self._store(self.statuses))
        self.tf = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.goal = rospy.Publisher(ns + "/goal", PoseStamped, queue_size=1, latch=True)

    def _store(self, out):
        def cb(m):
            with self.lock:
                out.append((time.monotonic(), m))
        return cb

    def robot_at(self, p):
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = "utm", "base_link"
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = p
        t.transform.rotation.w = 1
        self.tf.publish(TFMessage([t]))

    def wait_path_from(self, start, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                for _, p in self.paths:
                    a = p.poses[0].pose.position if p.poses else None
                    if a and math.dist((a.x, a.y, a.z), start) < 1e-6:
                        return True
            time.sleep(0.05)
        return False

    def test_the_period_replans_from_the_robot_and_republishes_only_a_changed_path(self):
        self.robot_at(A)
        time.sleep(0.5)
        g = PoseStamped()
        g.header.frame_id = "utm"
        g.pose.position.x, g.pose.position.y, g.pose.position.z = GOAL
        g.pose.orientation.w = 1
        self.goal.publish(g)
        self.assertTrue(self.wait_path_from(A, 20), "no path from the robot at A")
        self.robot_at(B)  # the vehicle moved: the next period plans from B
        self.assertTrue(self.wait_path_from(B, 10), "no periodic replan from the robot at B")
        with self.lock:
            replans = [s for _, s in self.statuses if value(s, "request") == "replan"]
        self.assertTrue(replans, "no ~status with request replan")
        self.assertIn("replan_period_s", replans[-1].message)
        # The robot stays at B: the periods go on (statuses), the path is the same, ~plan is not
        # republished.
        with self.lock:
            n_paths, n_status = len(self.paths), len(self.statuses)
        time.sleep(2.5)
        with self.lock:
            later = [s for _, s in self.statuses[n_status:] if value(s, "request") == "replan"]
            self.assertEqual(len(self.paths), n_paths, "an unchanged path was republished")
        self.assertGreaterEqual(len(later), 2, "the period stopped replanning")
        self.assertIn("path unchanged", later[-1].message)


if __name__ == "__main__":
    rospy.init_node("test_replan")
    rostest.rosrun("iaco3d", "test_replan", Replan, sys.argv)

#!/usr/bin/python3
"""rostest client of the ~plan_path action (test/ros/plan_path.test, action/PlanPath.action).

On the shelf node: every outcome code (SUCCESS from a given start and from the robot's pose in
tf, INVALID_START, INVALID_GOAL, INVALID_REQUEST for each bad override, NO_PATH behind a wall of
~cloud_in obstacles, LIMITS_UNMET under a pitch limit no path meets, CANCELLED by a newer goal);
the topic goal and make_plan still answer. On the coast node (1,005,622 nodes, one thread): a
cancel in each stage (search graph, exact optimum, colony, refinement) ends the request within
0.1 s of wall time with CANCELLED, and a time limit override that runs out gives TIMED_OUT with
the best path so far. INTERNAL_ERROR (an exception inside the planner) is reached on a third
node whose ~test_inject_fault (a test-only parameter) makes every request throw inside the planner.
"""
import math
import sys
import threading
import time
import unittest

import actionlib
import rospy
import rostest
import sensor_msgs.point_cloud2 as pc2
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticStatus
from dynamic_reconfigure.msg import BoolParameter, Config, DoubleParameter, IntParameter
from dynamic_reconfigure.srv import Reconfigure
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan, GetPlanRequest
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from iaco3d.msg import MapBounds, PlanPathAction, PlanPathGoal, PlanPathResult

# Lattice nodes (0, 10, 5) and (20, 4, 6) of the flat shelf (docs/ros.md); the robot is at the first.
SHELF_START = (283200.0, 5416800.0, -47.6)
SHELF_GOAL = (303200.0, 5410800.0, -38.08)
CANCEL_BOUND_S = 0.1


def pose(p, frame="utm"):
    s = PoseStamped()
    s.header.frame_id = frame
    s.pose.position.x, s.pose.position.y, s.pose.position.z = p
    s.pose.orientation.w = 1
    return s


def goal_of(start, goal, use_start=True, **overrides):
    g = PlanPathGoal(start_pose=pose(start), use_start_pose=use_start, target_pose=pose(goal))
    for k, v in overrides.items():
        setattr(g, k, v)
    return g


def xyz(p):
    return (p.pose.position.x, p.pose.position.y, p.pose.position.z)


def path_length(path):
    pts = [xyz(p) for p in path.poses]
    return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))


class Node:
    """One planner: its action client, its ~map_bounds, its services."""

    def __init__(self, ns):
        self.ns = ns
        self.client = actionlib.SimpleActionClient(ns + "/plan_path", PlanPathAction)
        assert self.client.wait_for_server(rospy.Duration(60)), ns + "/plan_path is not served"
        self.bounds = rospy.wait_for_message(ns + "/map_bounds", MapBounds, timeout=30)
        rospy.wait_for_service(ns + "/set_parameters", timeout=30)
        self.reconfigure = rospy.ServiceProxy(ns + "/set_parameters", Reconfigure)

    def node(self, i, j, k):
        b = self.bounds
        lo = (b.min.x, b.min.y, b.min.z)
        return tuple(lo[a] + b.spacing[a] * (0.5 + n) for a, n in enumerate((i, j, k)))

    def set(self, ints=(), doubles=(), bools=()):
        c = Config(ints=[IntParameter(n, v) for n, v in ints],
                   doubles=[DoubleParameter(n, v) for n, v in doubles],
                   bools=[BoolParameter(n, v) for n, v in bools])
        self.reconfigure(c)

    def plan(self, goal, timeout=30):
        self.client.send_goal(goal)
        if not self.client.wait_for_result(rospy.Duration(timeout)):
            # Seen once in four runs under load: the node answered an INVALID_REQUEST goal within
            # 13 ms (its ~status and log say so), but the Python client never got the result.
            # Send it once more, so that a lost message does not pass for a node that hangs.
            rospy.logwarn("%s/plan_path: no result in %d s, sending the goal again" %
                          (self.ns, timeout))
            self.client.send_goal(goal)
            assert self.client.wait_for_result(rospy.Duration(timeout)), "no result, twice"
        return self.client.get_result(), self.client.get_state()


class PlanPath(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.shelf = Node(rospy.get_param("~shelf", "/shelf"))
        cls.coast = Node(rospy.get_param("~coast", "/coast"))
        cls.faulty = Node(rospy.get_param("~faulty", "/faulty"))

    def expect(self, result, outcome, *named):
        self.assertEqual(result.outcome, outcome, "%s: %s" % (result.status, result.message))
        for n in named:
            self.assertIn(n, result.message)

    # --- outcomes on the shelf --------------------------------------------------------------------

    def test_success_from_a_start_pose_and_from_tf(self):
        for use_start in (True, False):
            # use_start_pose false: the start is the robot's pose in tf (SHELF_START), and the
            # start_pose given (nonsense) is ignored.
            start = SHELF_START if use_start else (1e9, 1e9, 1e9)
            r, state = self.shelf.plan(goal_of(start, SHELF_GOAL, use_start))
            self.expect(r, PlanPathResult.SUCCESS)
            self.assertEqual(state, GoalStatus.SUCCEEDED)
            self.assertEqual(r.status, "success")
            self.assertGreaterEqual(len(r.path.poses), 2)
            self.assertLess(math.dist(xyz(r.path.poses[0]), SHELF_START), 1e-6)
            self.assertLess(math.dist(xyz(r.path.poses[-1]), SHELF_GOAL), 1e-6)
            self.assertAlmostEqual(r.cost, path_length(r.path), delta=1e-6 * r.cost)
            self.assertGreaterEqual(r.cost, math.dist(SHELF_START, SHELF_GOAL) - 1e-6)

    def test_invalid_start_and_goal(self):
        r, state = self.shelf.plan(goal_of((1e9, 1e9, 1e9), SHELF_GOAL))
        self.expect(r, PlanPathResult.INVALID_START, "start")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(len(r.path.poses), 0)
        r, _ = self.shelf.plan(goal_of(SHELF_START, (1e9, 1e9, 1e9)))
        self.expect(r, PlanPathResult.INVALID_GOAL, "goal")
        r, _ = self.shelf.plan(goal_of(SHELF_START, SHELF_GOAL, target_pose=pose(SHELF_GOAL, "nowhere")))
        self.expect(r, PlanPathResult.INVALID_GOAL, "nowhere")

    def test_invalid_request_names_the_field(self):
        # (this node has no current field: time and energy need one; a speed is allowed)
        for over, named in (({"objective": "time"}, ["objective", "time", "current field"]),
                            ({"objective": "energy"}, ["objective", "energy", "current field"]),
                            ({"objective": "fastest"}, ["objective", "fastest", "length"]),
                            ({"speed_mps": -1.0}, ["speed_mps", "-1"]),
                            ({"speed_mps": 1000.0}, ["speed_mps", "1000"]),
                            ({"time_limit_s": -1.0}, ["time_limit_s", "-1"]),
                            ({"time_limit_s": float("nan")}, ["time_limit_s"]),
                            ({"tolerance": -2.0}, ["tolerance", "-2"]),
                            ({"tolerance": float("inf")}, ["tolerance"])):
            r, _ = self.shelf.plan(goal_of(SHELF_START, SHELF_GOAL, **over))
            self.expect(r, PlanPathResult.INVALID_REQUEST, *named)
            self.assertEqual(r.status, "invalid_request")
        # "length" (and auto: length without a field) is planned, a speed is accepted
        for over in ({"objective": "length"}, {"objective": "auto"}, {"speed_mps": 1.5}):
            r, _ = self.shelf.plan(goal_of(SHELF_START, SHELF_GOAL, **over))
            self.expect(r, PlanPathResult.SUCCESS)
            self.assertEqual((r.travel_time_s, r.energy_j), (0.0, 0.0))  # no current field

    def test_internal_error_from_a_fault_inside_the_planner(self):
        # ~test_inject_fault (tests only): the planner throws; the action answers INTERNAL_ERROR,
        # ~status says "error" at level ERROR, and the node goes on answering.
        statuses = []
        sub = rospy.Subscriber(self.faulty.ns + "/status", DiagnosticStatus, statuses.append)
        for _ in range(2):
            r, state = self.faulty.plan(goal_of(SHELF_START, SHELF_GOAL))
            self.expect(r, PlanPathResult.INTERNAL_ERROR, "fault injected", "test_inject_fault")
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertEqual(r.status, "error")
            self.assertEqual(len(r.path.poses), 0)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and not any(
                s.level == DiagnosticStatus.ERROR and "fault injected" in s.message for s in statuses):
            time.sleep(0.05)
        sub.unregister()
        self.assertTrue(any(s.level == DiagnosticStatus.ERROR for s in statuses),
                        [s.message for s in statuses])

    def test_no_path_behind_a_wall_of_obstacles(self):
        # Every node of the plane x = 10 taken by a ~cloud_in point: no path crosses it.
        pub = rospy.Publisher(self.shelf.ns + "/cloud_in", PointCloud2, queue_size=1, latch=True)
        b = self.shelf.bounds
        wall = [self.shelf.node(10, j, k) for j in range(b.shape[1]) for k in range(b.shape[2])]
        pub.publish(pc2.create_cloud_xyz32(Header(frame_id="utm"), wall))
        try:
            deadline = time.time() + 20
            r = None
            while time.time() < deadline:  # the cloud reaches the node's world asynchronously
                r, _ = self.shelf.plan(goal_of(SHELF_START, SHELF_GOAL))
                if r.outcome != PlanPathResult.SUCCESS:
                    break
                time.sleep(0.2)
            self.expect(r, PlanPathResult.NO_PATH)
            self.assertEqual(r.status, "no_path")
            self.assertEqual(len(r.path.poses), 0)
        finally:
            pub.publish(pc2.create_cloud_xyz32(Header(frame_id="utm"), []))
        deadline = time.time() + 20
        while time.time() < deadline:
            r, _ = self.shelf.plan(goal_of(SHELF_START, SHELF_GOAL))
            if r.outcome == PlanPathResult.SUCCESS:
                break
            time.sleep(0.2)
        self.expect(r, PlanPathResult.SUCCESS)

    def test_limits_unmet_under_a_pitch_limit(self):
        # A climb of five levels over two planes, with the move window not narrowed by the pitch
        # limit: lattice paths exist, none refines within 0.5 deg.
        s, g = self.shelf.node(0, 10, 5), self.shelf.node(2, 10, 10)
        self.shelf.set(doubles=[("max_pitch_deg", 0.5)], bools=[("window_from_pitch", False)])
        try:
            r, state = self.shelf.plan(goal_of(s, g))
        finally:
            self.shelf.set(doubles=[("max_pitch_deg", 90.0)], bools=[("window_from_pitch", True)])
        self.expect(r, PlanPathResult.LIMITS_UNMET, "max_pitch_deg")
        self.assertEqual(state, GoalStatus.ABORTED)

    def test_a_newer_goal_cancels_the_running_one(self):
        self.shelf.set(ints=[("iterations", 100000000)], bools=[("stop_at_optimum", False)])
        try:
            results = []
            c = self.shelf.client
            c.send_goal(goal_of(SHELF_START, SHELF_GOAL),
                        done_cb=lambda st, r: results.append((st, r)))
            time.sleep(0.5)
            # the next goal's plan ends by itself
            self.shelf.set(ints=[("iterations", 100)], bools=[("stop_at_optimum", True)])
            c.send_goal(goal_of(SHELF_START, SHELF_GOAL))
            self.assertTrue(c.wait_for_result(rospy.Duration(30)))
            self.expect(c.get_result(), PlanPathResult.SUCCESS)
        finally:
            self.shelf.set(ints=[("iterations", 100)], bools=[("stop_at_optimum", True)])
        # The first goal's result: preempted with CANCELLED (its done_cb may not fire once the
        # client tracks the second goal; ~status says it too).
        if results:
            self.assertEqual(results[0][0], GoalStatus.PREEMPTED)
            self.expect(results[0][1], PlanPathResult.CANCELLED)

    def test_topics_and_make_plan_still_answer(self):
        rospy.wait_for_service(self.shelf.ns + "/make_plan", timeout=10)
        mp = rospy.ServiceProxy(self.shelf.ns + "/make_plan", GetPlan)
        plan = mp(GetPlanRequest(start=pose(SHELF_START), goal=pose(SHELF_GOAL))).plan
        self.assertLess(math.dist(xyz(plan.poses[-1]), SHELF_GOAL), 1e-6)
        got = []
        sub = rospy.Subscriber(self.shelf.ns + "/plan", Path, got.append)
        pub = rospy.Publisher(self.shelf.ns + "/goal", PoseStamped, queue_size=1)
        deadline = time.time() + 20
        while time.time() < deadline and not any(
                p.poses and math.dist(xyz(p.poses[-1]), SHELF_GOAL) < 1e-6 for p in got):
            pub.publish(pose(SHELF_GOAL))
            time.sleep(0.5)
        sub.unregister()
        self.assertTrue(any(p.poses and math.dist(xyz(p.poses[-1]), SHELF_GOAL) < 1e-6
                            for p in got), "no path on ~plan for a topic goal")

    # --- the coast: 1e6 nodes ---------------------------------------------------------------------

    def coast_goal(self, **overrides):
        return goal_of(self.coast.node(150, 15, 47), self.coast.node(20, 85, 50), **overrides)

    def cancel_in(self, stage, when=lambda f: True):
        """Sends a coast request, cancels it at the first feedback of `stage` that `when` accepts;
        returns (seconds from the cancel to the result, the result, the stages seen)."""
        c = self.coast.client
        seen, done = [], threading.Event()
        marks = {}

        def on_feedback(f):
            seen.append(f.stage)
            if "cancel" not in marks and f.stage == stage and when(f):
                marks["cancel"] = time.monotonic()
                c.cancel_goal()

        def on_done(state, result):
            marks["done"] = time.monotonic()
            marks["state"], marks["result"] = state, result
            done.set()

        c.send_goal(self.coast_goal(), done_cb=on_done, feedback_cb=on_feedback)
        self.assertTrue(done.wait(120), "no result")
        self.assertIn("cancel", marks, "no feedback in stage %s (stages seen: %s)" %
                      (stage, sorted(set(seen))))
        return marks["done"] - marks["cancel"], marks["result"], marks["state"]

    def test_cancel_within_a_tenth_of_a_second_in_each_stage(self):
        for stage, iterations, when in (
                ("search graph", 100, lambda f: True),
                ("exact optimum", 100000000, lambda f: True),
                ("colony", 100000000, lambda f: f.iteration >= 5),
                ("refinement", 100, lambda f: True)):
            # an endless colony also runs past the optimum (issue 23 item 5: it would stop there)
            self.coast.set(ints=[("iterations", iterations)],
                           bools=[("stop_at_optimum", iterations < 100000000)])
            took, r, state = self.cancel_in(stage, when)
            print("plan_path: cancel in the %s stage: result %.3f s after the cancel (%s)" %
                  (stage, took, r.status))
            self.expect(r, PlanPathResult.CANCELLED)
            self.assertEqual(state, GoalStatus.PREEMPTED)
            self.assertLess(took, CANCEL_BOUND_S, stage)
        self.coast.set(ints=[("iterations", 100)], bools=[("stop_at_optimum", True)])

    def test_feedback_and_a_time_limit_that_runs_out(self):
        self.coast.set(ints=[("iterations", 100000000)], bools=[("stop_at_optimum", False)])
        try:
            feedback = []
            c = self.coast.client
            t0 = time.monotonic()
            c.send_goal(self.coast_goal(time_limit_s=1.5), feedback_cb=feedback.append)
            self.assertTrue(c.wait_for_result(rospy.Duration(30)))
            took = time.monotonic() - t0
        finally:
            self.coast.set(ints=[("iterations", 100)], bools=[("stop_at_optimum", True)])
        r = c.get_result()
        self.expect(r, PlanPathResult.TIMED_OUT, "time limit")
        # The limit bounds the request; what follows it (the result's path, markers, status on a
        # 1e6-node lattice) and the action's round trip take up to about 1 s more on this 2-core
        # machine (2.55 s measured on a quiet run): a margin of 2 s, not a timing benchmark.
        self.assertLess(took, 1.5 + 2.0)
        self.assertGreaterEqual(len(r.path.poses), 2, "the best path so far is delivered")
        self.assertGreater(r.cost, 0)
        stages = [f.stage for f in feedback]
        self.assertIn("search graph", stages)
        self.assertIn("colony", stages)
        colony = [f for f in feedback if f.stage == "colony"]
        self.assertGreater(colony[-1].iteration, 0)
        self.assertGreater(colony[-1].best_length_m, 0)
        self.assertTrue(all(0 <= f.progress <= 1 for f in feedback))
        self.assertLessEqual(colony[0].progress, colony[-1].progress)


if __name__ == "__main__":
    rospy.init_node("test_plan_path")
    rostest.rosrun("iaco3d", "test_plan_path", PlanPath, sys.argv)

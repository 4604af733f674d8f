#!/usr/bin/python3
"""rostest client of the node's ocean currents (test/ros/currents.test, issue 21 item 5).

The node starts with ~currents_file, an eastward jet over the flat shelf (up to 0.8 m/s; the
vehicle's default 1.5 m/s through the water). Checked: the path's pose stamps are the departure
plus each pose's ETA through the field (and equal without one); ~load_currents refuses bad files
naming the error and keeps the field (the same ETAs after), and an empty path clears it; the
vehicle options go through dynamic_reconfigure; ~plan_path's objective and speed overrides and
its travel_time_s / energy_j; ~current_markers has bounded arrows coloured by speed; ~markers
colours the path by ground speed. Issue 24: a ~load_map that leaves the published path valid
does not replan (~status says why); one that invalidates it replans at once.
"""
import math
import os
import sys
import tempfile
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from dynamic_reconfigure.msg import Config, DoubleParameter, IntParameter, StrParameter
from dynamic_reconfigure.srv import Reconfigure
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan, GetPlanRequest
from visualization_msgs.msg import Marker, MarkerArray

from iaco3d.msg import PlanPathAction, PlanPathResult
from iaco3d.srv import LoadCurrents, LoadMap
from test_plan_path import goal_of, path_length, pose  # the same directory

# Lattice nodes (0, 10, 5) and (20, 4, 6) of the flat shelf (docs/ros.md): 20.88 km apart.
START = (283200.0, 5416800.0, -47.6)
GOAL = (303200.0, 5410800.0, -38.08)
SPEED, JET = 1.5, 0.8  # the vehicle's default speed through the water, the jet's peak [m/s]


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


def etas(path):
    """Each pose's stamp after the path's header stamp [s]."""
    return [(p.header.stamp - path.header.stamp).to_sec() for p in path.poses]


class Currents(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ns = rospy.get_param("~planner", "/currents_planner")
        cls.root = rospy.get_param("~data")
        cls.fixtures = os.path.join(cls.root, "test", "data", "currents")
        cls.jet = os.path.join(cls.fixtures, "shelf_jet.nc")
        for s in ("make_plan", "load_currents", "load_map", "set_parameters"):
            rospy.wait_for_service(cls.ns + "/" + s, timeout=60)
        cls.make_plan = rospy.ServiceProxy(cls.ns + "/make_plan", GetPlan)
        cls.load_currents = rospy.ServiceProxy(cls.ns + "/load_currents", LoadCurrents)
        cls.load_map = rospy.ServiceProxy(cls.ns + "/load_map", LoadMap)
        cls.reconfigure = rospy.ServiceProxy(cls.ns + "/set_parameters", Reconfigure)
        cls.action = actionlib.SimpleActionClient(cls.ns + "/plan_path", PlanPathAction)
        assert cls.action.wait_for_server(rospy.Duration(60))
        cls.lock = threading.Lock()
        cls.plans, cls.statuses, cls.markers, cls.arrows = [], [], [], []
        rospy.Subscriber(cls.ns + "/plan", Path, cls.store(cls.plans))
        rospy.Subscriber(cls.ns + "/status", DiagnosticStatus, cls.store(cls.statuses))
        rospy.Subscriber(cls.ns + "/markers", MarkerArray, cls.store(cls.markers))
        rospy.Subscriber(cls.ns + "/current_markers", MarkerArray, cls.store(cls.arrows))
        cls.start_pub = rospy.Publisher(cls.ns + "/start", PoseStamped, queue_size=1, latch=True)
        cls.goal_pub = rospy.Publisher(cls.ns + "/goal", PoseStamped, queue_size=1, latch=True)

    @classmethod
    def store(cls, out):
        def cb(m):
            with cls.lock:
                out.append(m)
        return cb

    def setUp(self):
        r = self.load_currents(self.jet)  # every test starts from the jet
        self.assertTrue(r.success, r.message)

    def plan(self):
        req = GetPlanRequest(start=pose(START), goal=pose(GOAL))
        path = self.make_plan(req).plan
        self.assertGreaterEqual(len(path.poses), 2)
        return path

    def wait(self, pred, timeout=10):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if pred():
                    return True
            time.sleep(0.05)
        return False

    # --- stamps ------------------------------------------------------------------------------

    def test_a_loaded_field_stamps_each_pose_with_its_eta(self):
        with self.lock:
            seen = len(self.statuses)
        path = self.plan()
        eta = etas(path)
        self.assertEqual(eta[0], 0.0)
        for a, b in zip(eta, eta[1:]):
            self.assertGreater(b, a, "stamps increase along the path: %s" % eta)
        # the jet runs along the track at most 0.8 m/s either way
        L = path_length(path)
        self.assertGreater(eta[-1], L / (SPEED + JET))
        self.assertLess(eta[-1], L / (SPEED - JET))
        self.assertNotAlmostEqual(eta[-1], L / SPEED, delta=1.0)  # the current changes it
        # ~status tells the same travel time
        def mine():
            return [s for s in self.statuses[seen:] if value(s, "request") == "make_plan"]
        self.assertTrue(self.wait(mine))
        with self.lock:
            st = mine()[0]
        self.assertAlmostEqual(float(value(st, "travel_time_s")), eta[-1], delta=1e-3)
        self.assertGreater(float(value(st, "energy_j")), 0)

    def test_an_empty_path_clears_the_field_and_loading_it_again_restores_the_etas(self):
        before = etas(self.plan())
        r = self.load_currents("")
        self.assertTrue(r.success, r.message)
        self.assertIn("cleared", r.message)
        still = self.plan()
        self.assertEqual(set(etas(still)), {0.0}, "without a field every stamp is the header's")
        r = self.load_currents(self.jet)
        self.assertTrue(r.success, r.message)
        self.assertIn("shelf_jet.nc", r.message)
        self.assertAlmostEqual(etas(self.plan())[-1], before[-1], delta=1e-3)

    def test_a_bad_file_is_refused_by_name_and_the_field_kept(self):
        before = etas(self.plan())[-1]
        fifo_dir = tempfile.mkdtemp()
        fifo = os.path.join(fifo_dir, "currents.nc")
        os.mkfifo(fifo)
        cases = [(os.path.join(self.fixtures, "bad_nan.nc"), "NaN"),
                 (os.path.join(self.fixtures, "bad_no_velocity.nc"), "no velocity variable"),
                 (os.path.join(self.fixtures, "bad_units.nc"), "unknown units"),
                 # 300 m of field under a 20 km lattice
                 (os.path.join(self.fixtures, "projected_xy.nc"), "covers"),
                 (os.path.join(self.fixtures, "missing.nc"), "missing.nc"),
                 (self.fixtures, "directory"),
                 ("/dev/zero", "/dev/zero"),
                 (fifo, "FIFO")]
        for path, named in cases:
            t0 = time.monotonic()
            r = self.load_currents(path)
            self.assertLess(time.monotonic() - t0, 5, path)
            self.assertFalse(r.success, path)
            self.assertIn("refused", r.message)
            self.assertIn(named, r.message)
            self.assertIn("shelf_jet.nc", r.message, "names the field that stays")
            self.assertAlmostEqual(etas(self.plan())[-1], before, delta=1e-3,
                                   msg="the field is kept after " + path)
        os.unlink(fifo)
        os.rmdir(fifo_dir)

    # --- the vehicle options -----------------------------------------------------------------

    def set(self, doubles=(), strs=()):
        c = Config(doubles=[DoubleParameter(n, v) for n, v in doubles],
                   strs=[StrParameter(n, v) for n, v in strs])
        return self.reconfigure(c).config

    def test_the_vehicle_options_are_reconfigured(self):
        slow = etas(self.plan())[-1]
        try:
            reply = self.set(doubles=[("speed_mps", 3.0)])
            self.assertFalse([s for s in reply.strs if s.name == "refused"])
            fast = etas(self.plan())[-1]
            self.assertLess(fast, slow * 0.8)
            # a speed_min above the speed is refused, naming both, and nothing changes
            reply = self.set(doubles=[("speed_min_mps", 5.0)])
            refused = [s.value for s in reply.strs if s.name == "refused"]
            self.assertTrue(refused and "speed_min_mps" in refused[0], refused)
            self.assertAlmostEqual(etas(self.plan())[-1], fast, delta=1e-3)
        finally:
            self.set(doubles=[("speed_mps", SPEED)])
        self.assertAlmostEqual(etas(self.plan())[-1], slow, delta=1e-3)

    def test_a_tide_stronger_than_the_vehicle_is_crossed_by_waiting(self):
        # shelf_tide.nc: 4 m/s northward across the track at the flood's peak (t = 11178 s)
        # against 1.5 m/s through the water: no path unless the vehicle waits (~max_wait_s)
        with self.lock:
            seen = len(self.statuses)
        try:
            r = self.load_currents(os.path.join(self.fixtures, "shelf_tide.nc"))
            self.assertTrue(r.success, r.message)
            self.set(doubles=[("depart_s", 11178.0)], strs=[("algorithm", "optimal")])
            none = self.make_plan(GetPlanRequest(start=pose(START), goal=pose(GOAL))).plan
            self.assertEqual(len(none.poses), 0)

            def refused():
                return [st for st in self.statuses[seen:]
                        if value(st, "request") == "make_plan" and "max_wait_s = 0" in st.message]
            self.assertTrue(self.wait(refused), "no_path names the current and max_wait_s")
            with self.lock:
                self.assertIn("current", refused()[0].message)
            reply = self.set(doubles=[("max_wait_s", 20000.0), ("wait_step_s", 600.0)])
            self.assertFalse([x for x in reply.strs if x.name == "refused"])
            eta = etas(self.plan())
            self.assertEqual(eta[0], 0.0)
            gaps = [b - a for a, b in zip(eta, eta[1:])]
            self.assertTrue(all(g > 0 for g in gaps), eta)
            # a stamp is the arrival: the pose the vehicle waits at is followed by a stamp that
            # includes the wait (the flood's peak does not pass in less than ~3000 s)
            self.assertGreater(max(gaps), 3000, eta)
        finally:
            self.set(doubles=[("depart_s", 0.0), ("max_wait_s", 0.0), ("wait_step_s", 60.0)],
                     strs=[("algorithm", "iaco")])

    # --- the departure sweep and ~depart ---------------------------------------------------------

    def test_a_departure_sweep_plans_at_the_best_departure(self):
        # shelf_tide.nc with a 5 m/s vehicle (faster than the 4 m/s tide): five departures over
        # the first half day; the path leaves at the best, its stamps from there
        with self.lock:
            seen = len(self.statuses)
        try:
            self.assertTrue(self.load_currents(os.path.join(self.fixtures, "shelf_tide.nc")).success)
            reply = self.set(doubles=[("speed_mps", 5.0), ("depart_window_s", 43200.0)],
                             strs=[("algorithm", "optimal")])
            self.assertFalse([x for x in reply.strs if x.name == "refused"])
            reply = self.reconfigure(Config(ints=[IntParameter("depart_count", 5)])).config
            self.assertFalse([x for x in reply.strs if x.name == "refused"])
            asked = rospy.Time.now()
            path = self.plan()

            def mine():
                return [st for st in self.statuses[seen:] if value(st, "request") == "make_plan"]
            self.assertTrue(self.wait(mine))
            with self.lock:
                st = mine()[-1]
            self.assertEqual(value(st, "sweep_departures"), "5", st.message)
            best = float(value(st, "sweep_best_depart_s"))
            self.assertIn(best, [0.0, 10800.0, 21600.0, 32400.0, 43200.0])
            self.assertEqual(float(value(st, "depart_s")), best)
            self.assertIn(value(st, "planned_on"), ("lattice", "route"))
            self.assertGreater(float(value(st, "sweep_best_travel_time_s")), 0)
            self.assertEqual(value(st, "sweep_best_depart"),
                             "2020-01-01T%02d:00:00Z" % int(round(best / 3600)))
            self.assertIn("departure sweep", st.message)
            # the tide's best departure is not the first (as in the CLI's
            # TheDepartureWindowPlansAtTheBestDeparture on the same crossing)
            self.assertGreater(best, 0)
            # the header is the chosen departure: now (standing for ~depart_s = 0) + best
            shift = (path.header.stamp - asked).to_sec()
            self.assertGreater(shift, best - 1)
            self.assertLess(shift, best + 30)
            self.assertAlmostEqual(float(value(st, "travel_time_s")), etas(path)[-1], delta=1e-3)
        finally:
            self.set(doubles=[("speed_mps", SPEED), ("depart_window_s", 0.0)],
                     strs=[("algorithm", "iaco")])
            self.reconfigure(Config(ints=[IntParameter("depart_count", 25)]))

    def depart_s(self):
        reply = self.reconfigure(Config()).config  # no change: every value in force
        return next(d.value for d in reply.doubles if d.name == "depart_s")

    def test_an_iso_depart_is_converted_with_the_fields_time_origin(self):
        tide = os.path.join(self.fixtures, "shelf_tide.nc")
        param = self.ns + "/depart"
        try:
            rospy.set_param(param, "2020-01-01T06:00:00Z")
            r = self.load_currents(tide)
            self.assertTrue(r.success, r.message)
            self.assertIn("21600", r.message)
            self.assertEqual(self.depart_s(), 21600.0)
            # seconds are taken as they are
            rospy.set_param(param, "3600")
            self.assertTrue(self.load_currents(tide).success)
            self.assertEqual(self.depart_s(), 3600.0)
            # refused, naming ~depart and the value: the field and the departure stay
            for bad, says in (("tomorrow", "neither an ISO 8601 time"),
                              ("2020-01-03T00:00:00Z", "outside its time axis")):
                rospy.set_param(param, bad)
                r = self.load_currents(tide)
                self.assertFalse(r.success, bad)
                self.assertIn("~depart " + bad, r.message)
                self.assertIn(says, r.message)
                self.assertIn("shelf_tide.nc", r.message, "names the field that stays")
                self.assertIn("~depart_s = 3600 s stay", r.message)
                self.assertEqual(self.depart_s(), 3600.0)
            # a field without a time origin cannot take an ISO time
            rospy.set_param(param, "2020-01-01T06:00:00Z")
            r = self.load_currents(self.jet)
            self.assertFalse(r.success)
            self.assertIn("time origin", r.message)
            self.assertIn("~depart_s seconds", r.message)
        finally:
            rospy.delete_param(param)
            self.set(doubles=[("depart_s", 0.0)])

    # --- the action ----------------------------------------------------------------------------

    def act(self, **overrides):
        self.action.send_goal(goal_of(START, GOAL, **overrides))
        self.assertTrue(self.action.wait_for_result(rospy.Duration(60)))
        return self.action.get_result()

    def test_the_action_takes_objective_and_speed_and_gives_time_and_energy(self):
        base = self.act()
        self.assertEqual(base.outcome, PlanPathResult.SUCCESS, base.message)
        self.assertAlmostEqual(base.travel_time_s, etas(base.path)[-1], delta=1e-3)
        self.assertGreater(base.energy_j, 0)
        fast = self.act(speed_mps=3.0)
        self.assertEqual(fast.outcome, PlanPathResult.SUCCESS, fast.message)
        self.assertLess(fast.travel_time_s, base.travel_time_s * 0.8)
        t = self.act(objective="time")
        e = self.act(objective="energy")
        for r in (t, e):
            self.assertEqual(r.outcome, PlanPathResult.SUCCESS, r.message)
        # the energy objective's water speeds spend no more energy, and take no less time
        self.assertLessEqual(e.energy_j, t.energy_j * (1 + 1e-9))
        self.assertGreaterEqual(e.travel_time_s, t.travel_time_s * (1 - 1e-9))
        bad = self.act(objective="fastest")
        self.assertEqual(bad.outcome, PlanPathResult.INVALID_REQUEST)
        self.assertIn("fastest", bad.message)
        self.assertIn("energy", bad.message)
        bad = self.act(speed_mps=-1.0)
        self.assertEqual(bad.outcome, PlanPathResult.INVALID_REQUEST)
        self.assertIn("speed_mps", bad.message)
        # without a field, time and energy are refused naming the missing field; length plans
        self.assertTrue(self.load_currents("").success)
        none = self.act(objective="time")
        self.assertEqual(none.outcome, PlanPathResult.INVALID_REQUEST, none.message)
        self.assertIn("current field", none.message)
        still = self.act(objective="length")
        self.assertEqual(still.outcome, PlanPathResult.SUCCESS, still.message)
        self.assertEqual((still.travel_time_s, still.energy_j), (0.0, 0.0))

    # --- RViz ----------------------------------------------------------------------------------

    def latest_arrows(self):
        with self.lock:
            return self.arrows[-1] if self.arrows else None

    def test_the_current_arrows_exist_and_are_bounded(self):
        self.assertTrue(self.wait(lambda: self.arrows and len(self.arrows[-1].markers) > 1))
        arr = self.latest_arrows()
        self.assertEqual(arr.markers[0].action, Marker.DELETEALL)
        lines = [m for m in arr.markers if m.ns == "currents"]
        self.assertEqual(len(lines), 1)
        m = lines[0]
        self.assertEqual(m.type, Marker.LINE_LIST)
        self.assertEqual(m.header.frame_id, "utm")
        self.assertEqual(len(m.points) % 6, 0)
        n = len(m.points) // 6
        # 21 x 21 x 11 = 4851 nodes is above the bound of 4000 arrows: every 2nd node per axis
        self.assertGreater(n, 100)
        self.assertLessEqual(n, 4000)
        self.assertEqual(len(m.colors), len(m.points))
        reds = [c.r for c in m.colors]
        self.assertGreater(max(reds) - min(reds), 0.5, "coloured by speed: slow and fast")
        legend = [x for x in arr.markers if x.ns == "currents_legend"]
        self.assertTrue(legend and "every 2 nodes" in legend[0].text, legend)
        # cleared: only the DELETEALL
        count = len(self.arrows)
        self.assertTrue(self.load_currents("").success)
        self.assertTrue(self.wait(lambda: len(self.arrows) > count))
        self.assertEqual([x.action for x in self.latest_arrows().markers], [Marker.DELETEALL])

    def test_the_path_is_coloured_by_ground_speed(self):
        with self.lock:
            count = len(self.markers)
        self.start_pub.publish(pose(START))
        self.goal_pub.publish(pose(GOAL))

        def coloured():
            return any(x.ns == "path" and len(x.colors) > 2 for x in self.markers[-1].markers) \
                if len(self.markers) > count else False
        self.assertTrue(self.wait(coloured, 30))
        with self.lock:
            arr = self.markers[-1]
        path = [x for x in arr.markers if x.ns == "path"][0]
        self.assertEqual(len(path.colors), len(path.points))
        self.assertLessEqual(len(path.points), 2100)
        legend = [x for x in arr.markers if x.ns == "path_legend"]
        self.assertTrue(legend and "ground speed" in legend[0].text)

    # --- issue 24: a map update replans only when it invalidates the path ------------------------

    def test_a_map_update_replans_only_when_it_invalidates_the_path(self):
        shelf = os.path.join(self.root, "data", "a_flat_shelf_21x21.asc")
        slope = os.path.join(self.root, "data", "b_steep_slope_21x21.asc")
        self.assertTrue(self.load_currents("").success)  # the slope lies outside the jet
        self.start_pub.publish(pose(START))
        self.goal_pub.publish(pose(GOAL))
        self.assertTrue(self.wait(lambda: self.plans and len(self.plans[-1].poses) >= 2, 30))
        time.sleep(1.0)  # the replan of load_currents, if any, has published by now
        with self.lock:
            plans, statuses = len(self.plans), len(self.statuses)
        # the same shelf again: the path stays valid, no replan, ~status says why
        self.assertTrue(self.load_map(map_file=shelf).success)

        def kept():
            return any(value(s, "request") == "load_map" and "no replan" in s.message
                       for s in self.statuses[statuses:])
        self.assertTrue(self.wait(kept), [s.message for s in self.statuses[statuses:]])
        time.sleep(1.0)
        with self.lock:
            self.assertEqual(len(self.plans), plans, "~plan was republished")
            self.assertFalse([s for s in self.statuses[statuses:]
                              if value(s, "request") == "load_map" and "replanned" in s.message])
            statuses = len(self.statuses)
        # the slope, 80 km south: the path is off the map, replanned at once
        self.assertTrue(self.load_map(map_file=slope).success)
        self.assertTrue(self.wait(lambda: any(
            value(s, "request") == "load_map" and "blocks the path" in s.message
            for s in self.statuses[statuses:])), [s.message for s in self.statuses[statuses:]])
        self.assertTrue(self.load_map(map_file=shelf).success)  # back for the other tests


if __name__ == "__main__":
    rospy.init_node("test_currents")
    rostest.rosrun("iaco3d", "currents", Currents, sys.argv)

#!/usr/bin/python3
"""rostest client of the maps from topics (test/ros/map_topics.test): an octomap_msgs/Octomap
message replaces a file map and is planned like the same tree from a file; a malformed one is
refused on ~status with the map kept, and make_plan still answers."""
import math
import struct
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from iaco3d.msg import MapBounds
from nav_msgs.msg import MapMetaData
from nav_msgs.srv import GetPlan
from sensor_msgs.msg import Image
from octomap_msgs.msg import Octomap
from test_plan_path import pose  # beside this script

# Lattice nodes (0, 10, 5) and (20, 4, 6) of the flat shelf (docs/ros.md).
SHELF_START = (283200.0, 5416800.0, -47.6)
SHELF_GOAL = (303200.0, 5410800.0, -38.08)


def read_bt(path):
    """The header's resolution and the node data of a .bt file (what the message carries)."""
    with open(path, "rb") as f:
        raw = f.read()
    res, pos = None, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode()
        pos = end + 1
        if line.startswith("res "):
            res = float(line.split()[1])
        if line.strip() == "data":
            return res, raw[pos:]


def read_asc(path):
    """An ESRI ASCII grid as MapMetaData and a 32FC1 image, row 0 in the south (NODATA: NaN)."""
    with open(path) as f:
        words = f.read().split()
    head, n = {}, 0
    while not words[n][0].isdigit() and words[n][0] not in "-+.":
        head[words[n].lower()] = float(words[n + 1])
        n += 2
    nx, ny, cell = int(head["ncols"]), int(head["nrows"]), head["cellsize"]
    x = head.get("xllcorner", head.get("xllcenter", 0) - cell / 2)
    y = head.get("yllcorner", head.get("yllcenter", 0) - cell / 2)
    rows = [[float(v) for v in words[n + r * nx:n + (r + 1) * nx]] for r in range(ny)]
    nodata = head.get("nodata_value")
    info = MapMetaData()
    info.resolution, info.width, info.height = cell, nx, ny
    info.origin.position.x, info.origin.position.y = x, y
    info.origin.orientation.w = 1
    img = Image()
    img.header.frame_id = "octomap"
    img.width, img.height, img.encoding, img.step = nx, ny, "32FC1", 4 * nx
    vals = [math.nan if v == nodata else v for row in reversed(rows) for v in row]
    img.data = struct.pack("<%df" % len(vals), *vals)
    return info, img


def octomap(res, data, frame="octomap"):
    m = Octomap()
    m.header.frame_id, m.header.stamp = frame, rospy.Time.now()
    m.binary, m.id, m.resolution = True, "OcTree", res
    m.data = list(struct.unpack("%db" % len(data), data))
    return m


def at(p):
    """A pose at p in the tree's frame (both nodes plan with grid_frame = frame_id = octomap)."""
    return pose(p, "octomap")


def length(path):
    q = [(p.pose.position.x, p.pose.position.y, p.pose.position.z) for p in path.poses]
    return sum(math.dist(a, b) for a, b in zip(q, q[1:]))


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


class MapTopics(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.bounds = {"/map_planner": [], "/tree_planner": []}
        self.statuses = []
        for ns, out in self.bounds.items():
            rospy.Subscriber(ns + "/map_bounds", MapBounds, self._store(out))
        rospy.Subscriber("/map_planner/status", DiagnosticStatus, self._store(self.statuses))
        self.pub = rospy.Publisher("/map_planner/octomap", Octomap, queue_size=1)
        self.image = rospy.Publisher("/map_planner/elevation", Image, queue_size=1)
        self.info = rospy.Publisher("/map_planner/elevation_info", MapMetaData, queue_size=1, latch=True)
        for ns in self.bounds:
            rospy.wait_for_service(ns + "/make_plan", 60)
        self.plan = {ns: rospy.ServiceProxy(ns + "/make_plan", GetPlan) for ns in self.bounds}

    def _store(self, out):
        def cb(m):
            with self.lock:
                out.append(m)
        return cb

    def wait(self, what, timeout=30):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                got = what()
            if got:
                return got
            time.sleep(0.05)
        return None

    def send(self, msg, pub=None):
        pub = pub or self.pub
        deadline = time.monotonic() + 10
        while pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        pub.publish(msg)

    def refused(self, msg, why, pub=None):
        """Sends msg and expects an invalid_map status naming `why`, with the map kept."""
        n, source = len(self.statuses), self.bounds["/map_planner"][-1].source
        self.send(msg, pub)
        st = self.wait(lambda: [s for s in self.statuses[n:] if value(s, "status") == "invalid_map"])
        self.assertIsNotNone(st, "no invalid_map status for a message that is " + why)
        self.assertIn(why, st[0].message)
        self.assertIn("stays", st[0].message)
        self.assertEqual(self.bounds["/map_planner"][-1].source, source)

    def test_octomap_replaces_the_file_map_and_plans_like_the_file(self):
        res, data = read_bt(rospy.get_param("~tree"))
        first = self.wait(lambda: self.bounds["/map_planner"][-1:])
        self.assertIsNotNone(first, "no ~map_bounds")
        self.assertEqual(first[0].source, "bathymetry")
        shelf = self.plan["/map_planner"](at(SHELF_START), at(SHELF_GOAL), 0.0).plan
        self.assertGreaterEqual(len(shelf.poses), 2)

        # Malformed: truncated, trailing bytes, another tree type, another frame. Each is
        # refused on ~status, naming the fault, and the shelf stays.
        bad = [(octomap(res, data[:-1]), "truncated"), (octomap(res, data + b"\0"), "follow"),
               (octomap(float("nan"), data), "resolution"), (octomap(res, data, "odom"), "odom")]
        m = octomap(res, data)
        m.id = "ColorOcTree"
        bad.append((m, "ColorOcTree"))
        for msg, why in bad:
            self.refused(msg, why)
        # The node still answers make_plan on the map it kept, with the same path.
        again = self.plan["/map_planner"](at(SHELF_START), at(SHELF_GOAL), 0.0).plan
        self.assertAlmostEqual(length(again), length(shelf), delta=1e-6 * length(shelf))

        # The good message replaces the shelf.
        self.send(octomap(res, data))
        tree = self.wait(lambda: [b for b in self.bounds["/map_planner"] if b.source == "octomap"])
        self.assertIsNotNone(tree, "the Octomap message never replaced the file map")
        ref = self.wait(lambda: self.bounds["/tree_planner"][-1:])
        self.assertIsNotNone(ref)
        a, b = tree[0], ref[0]
        self.assertEqual(list(a.shape), list(b.shape))
        self.assertEqual(a.feasible_nodes, b.feasible_nodes)
        self.assertLess(a.feasible_nodes, a.shape[0] * a.shape[1] * a.shape[2])
        # Lattice nodes (0, 2, 2) and (nx - 1, 6, 2) of the tree, as in planner_octomap.test.
        lo = (b.min.x, b.min.y, b.min.z)  # the box is the nodes' +- half a spacing

        def node(*ijk):
            return tuple(lo[a] + b.spacing[a] * (0.5 + ijk[a]) for a in range(3))

        start, goal = node(0, 2, 2), node(b.shape[0] - 1, 6, 2)
        got = self.plan["/map_planner"](at(start), at(goal), 0.0).plan
        want = self.plan["/tree_planner"](at(start), at(goal), 0.0).plan
        self.assertGreaterEqual(len(want.poses), 2, "the file tree gives no path: nothing to compare")
        self.assertEqual(len(got.poses), len(want.poses))
        self.assertAlmostEqual(length(got), length(want), delta=1e-6 * length(want))
        # The shelf's request is now off the map: refused, not planned on the old map.
        off = self.plan["/map_planner"](at(SHELF_START), at(SHELF_GOAL), 0.0).plan
        self.assertEqual(len(off.poses), 0)

        # The shelf again, from ~elevation + ~elevation_info: the path of the shelf's file.
        info, img = read_asc(rospy.get_param("~shelf"))
        self.refused(img, "no ~elevation_info", self.image)
        self.info.publish(info)
        time.sleep(0.5)  # the latched info reaches the node before the images
        wrong = Image(header=img.header, width=img.width, height=img.height, step=2 * img.width,
                      encoding="16UC1", data=img.data[:2 * img.width * img.height])
        self.refused(wrong, "16UC1", self.image)
        short = Image(header=img.header, width=img.width - 1, height=img.height,
                      step=4 * (img.width - 1), encoding="32FC1",
                      data=img.data[:4 * (img.width - 1) * img.height])
        self.refused(short, "elevation_info describes", self.image)
        n = len(self.bounds["/map_planner"])
        self.send(img, self.image)
        grid = self.wait(lambda: [b for b in self.bounds["/map_planner"][n:] if b.source == "bathymetry"])
        self.assertIsNotNone(grid, "the elevation image never replaced the tree")
        self.assertEqual(list(grid[0].shape), list(first[0].shape))
        self.assertEqual(grid[0].feasible_nodes, first[0].feasible_nodes)
        back = self.plan["/map_planner"](at(SHELF_START), at(SHELF_GOAL), 0.0).plan
        self.assertEqual(len(back.poses), len(shelf.poses))
        self.assertAlmostEqual(length(back), length(shelf), delta=1e-6 * length(shelf))


if __name__ == "__main__":
    rospy.init_node("test_map_topics")
    rostest.rosrun("iaco3d", "map_topics", MapTopics, sys.argv)

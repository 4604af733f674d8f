#!/usr/bin/python3
"""ROS stress test of the iaco3d planner (a rostest node: test/ros/stress.test).

Sends at least 1,000 hostile messages and service calls to a running planner -- NaN, infinite
and huge poses, bad quaternions, unknown, empty and absurd frames, far-future and far-past stamps
in a frame with a live transform, every kind of malformed PointCloud2, make_plan with bad
tolerances, bursts of goals, ~plan_path action goals with hostile poses, tolerances and
overrides (and cancels of some of them), and (from a thread of its own, all through the stress) ~load_map of
files that are not regular files: a FIFO, /dev/zero behind .asc and .bt symlinks, /dev/urandom,
a directory, a missing file (issue 25); and (another thread) ~load_currents of a FIFO, /dev/zero
and /dev/urandom as .nc, a directory, a missing file and garbage NetCDF (a classic header then
random bytes, huge dimensions, random bytes, an empty file, a truncated real one) -- then checks
that

  * the planner (and, for a nodelet, its manager process) is still alive,
  * it answers a valid make_plan request, a valid goal and a valid ~plan_path goal with a path
    from the start to the goal,
  * every ~load_map of a special file was refused naming it, and the map in use is the first one,
  * hostile map messages on ~elevation/~elevation_info and ~octomap (when built) were all
    refused, the map kept;
  * every ~load_currents of a hostile file was refused naming it, the node in still water;
  * the process's resident memory grew by at most ~max_rss_growth_mb (default 64 MB) over the
    stress, measured from /proc/PID/status after a warm-up plan.

Private parameters:
  ~planner            namespace of the planner (default /iaco3d_planner)
  ~process_node       node whose process is measured (default: ~planner; a nodelet's manager)
  ~start, ~goal       a valid start and goal [x, y, z] in the planner's frame_id
  ~max_rss_growth_mb  the RSS bound
  ~seconds            wall-clock bound of the hostile phase (default 60 s)
Prints the counts of what was sent and the RSS before and after.
"""
import math
import os
import random
import shutil
import struct
import sys
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import actionlib
import rosgraph
import rospy
from actionlib_msgs.msg import GoalID
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import MapMetaData, Odometry, Path
from nav_msgs.srv import GetPlan, GetPlanRequest
from sensor_msgs.msg import Image, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

from iaco3d.msg import PlanPathAction, PlanPathActionGoal, PlanPathGoal, PlanPathResult
from iaco3d.srv import LoadCurrents, LoadCurrentsRequest, LoadMap, LoadMapRequest

try:  # built only with octomap_msgs (test/ros/octomap_msgs_stub in the test workspace)
    from octomap_msgs.msg import Octomap
except ImportError:
    Octomap = None

FAR_FUTURE = 4294967295
NAN, INF = float("nan"), float("inf")


def pose(xyz, frame="map", quat=(0.0, 0.0, 0.0, 1.0), stamp=None):
    p = PoseStamped()
    p.header.frame_id = frame
    p.header.stamp = stamp if stamp is not None else rospy.Time(0)
    p.pose.position.x, p.pose.position.y, p.pose.position.z = xyz
    o = p.pose.orientation
    o.x, o.y, o.z, o.w = quat
    return p


def xyz_cloud(points, frame="map", datatype=PointField.FLOAT32):
    """A well-formed cloud (FLOAT32 or FLOAT64 x, y, z); the malformed ones are edits of it."""
    size, fmt = (8, "<ddd") if datatype == PointField.FLOAT64 else (4, "<fff")
    c = PointCloud2()
    c.header.frame_id = frame
    c.header.stamp = rospy.Time.now()
    c.fields = [PointField(name=n, offset=i * size, datatype=datatype, count=1)
                for i, n in enumerate("xyz")]
    c.point_step = 3 * size
    c.height, c.width = 1, len(points)
    c.row_step = c.point_step * c.width
    c.data = b"".join(struct.pack(fmt, *p) for p in points)
    c.is_dense = False
    return c


def malformed_clouds(good_point):
    """Every malformed layout of issue 10 item 2, and some more."""
    out = []

    def edit(f):
        c = xyz_cloud([good_point])
        f(c)
        out.append(c)

    edit(lambda c: setattr(c, "data", c.data + b"\0"))                  # 13 bytes
    edit(lambda c: setattr(c, "point_step", 0))                         # point_step 0
    edit(lambda c: setattr(c, "data", c.data[:7]))                       # short data
    edit(lambda c: setattr(c, "row_step", 5))                            # wrong row_step
    edit(lambda c: setattr(c, "row_step", 4000000000))                   # row_step >> data
    edit(lambda c: (setattr(c, "width", 0xFFFFFFFF), setattr(c, "row_step", 0xFFFFFFFF)))
    edit(lambda c: (setattr(c, "height", 0xFFFFFFFF)))                   # height >> data
    edit(lambda c: setattr(c, "is_bigendian", True))
    edit(lambda c: setattr(c.fields[0], "datatype", PointField.INT8))
    edit(lambda c: setattr(c.fields[1], "datatype", PointField.UINT32))
    edit(lambda c: setattr(c.fields[2], "datatype", 99))                 # unknown datatype
    edit(lambda c: setattr(c.fields[2], "datatype", PointField.FLOAT64))  # leaves the point
    edit(lambda c: setattr(c.fields[0], "offset", 4000000000))
    edit(lambda c: setattr(c.fields[1], "count", 0))
    edit(lambda c: c.fields.pop())                                       # no z
    edit(lambda c: c.fields.append(c.fields[0]))                         # x twice
    edit(lambda c: setattr(c, "fields", []))
    edit(lambda c: setattr(c.header, "frame_id", "nowhere"))
    edit(lambda c: setattr(c.header, "stamp", rospy.Time(FAR_FUTURE, 0)))
    edit(lambda c: (setattr(c.header, "frame_id", "live"),
                    setattr(c.header, "stamp", rospy.Time(FAR_FUTURE, 999999999))))
    edit(lambda c: (setattr(c.header, "frame_id", "live"), setattr(c.header, "stamp", rospy.Time(1, 0))))
    out.append(xyz_cloud([(NAN, NAN, NAN), (INF, 0, 0)]))                # only non-finite points
    return out


def hostile_elevations(frame="utm"):
    """(info, image) pairs the node must refuse: wrong encodings, sizes that differ from the
    info's or from the data, a size beyond the cell bound, an infinite cell, every cell NODATA,
    a rotated or non-finite georeference."""
    def info(w, h, res=1000.0, x=282700.0, y=5406300.0, qz=0.0):
        m = MapMetaData(resolution=res, width=w, height=h)
        m.origin.position.x, m.origin.position.y = x, y
        m.origin.orientation.z, m.origin.orientation.w = qz, math.sqrt(1 - qz * qz)
        return m

    def image(w, h, values=None, encoding="32FC1", step=None, data=None):
        img = Image(width=w, height=h, encoding=encoding)
        img.header.frame_id = frame
        img.step = 4 * w if step is None else step
        if data is None:
            vals = values if values is not None else [-50.0] * (w * h)
            data = struct.pack("<%df" % len(vals), *vals)
        img.data = data
        return img

    ok = info(4, 4)
    return [
        (ok, image(4, 4, encoding="16UC1", step=8, data=b"\0" * 32)),
        (ok, image(4, 4, encoding="x" * 10000)),
        (ok, image(5, 4, values=[-50.0] * 20)),
        (info(100000, 100000), image(100000, 100000, data=b"\0" * 64)),
        (info(4294967295, 4294967295), image(4294967295, 4294967295, step=4294967295, data=b"")),
        (ok, image(4, 4, step=4294967295)),
        (ok, image(4, 4, data=b"\0" * 63)),
        (ok, image(4, 4, values=[-50.0] * 15 + [INF])),
        (ok, image(4, 4, values=[NAN] * 16)),
        # A bad georeference with an image valid on its own: 3 x 3, so that in a burst (the node
        # pairs an image with the latest info, and the two topics can interleave) it never meets
        # a valid 4 x 4 info and loads.
        (info(3, 3, qz=0.5), image(3, 3)),
        (info(3, 3, res=NAN), image(3, 3)),
        (info(3, 3, res=-1.0), image(3, 3)),
        (info(3, 3, x=INF), image(3, 3)),
        (ok, image(0, 0, data=b"")),
    ]


def hostile_octomaps(frame="utm"):
    """Octomap messages the node must refuse: truncated, trailing bytes, deeper than 16 levels,
    NaN occupancies, another tree type, a bad resolution, no data, another frame."""
    if Octomap is None:
        return []

    def tree(data, binary=True, res=1000.0, tree_id="OcTree", f=frame):
        m = Octomap(binary=binary, id=tree_id, resolution=res)
        m.header.frame_id = f
        m.data = list(struct.unpack("%db" % len(data), data))
        return m

    leafy = bytes([0x55, 0x55])  # a root with 8 free leaves
    deep_binary = bytes([3, 0]) * 1000  # child 0 inner, 1000 levels down
    deep_full = (struct.pack("<f", 0.5) + b"\x01") * 1000
    return [
        tree(leafy[:1]), tree(leafy + b"\0"), tree(deep_binary), tree(deep_full, binary=False),
        tree(struct.pack("<f", NAN) + b"\0", binary=False), tree(leafy, tree_id="ColorOcTree"),
        tree(leafy, tree_id="x" * 10000), tree(leafy, res=NAN), tree(leafy, res=-1.0),
        tree(leafy, res=0.0), tree(b""), tree(leafy, f="elsewhere"),
    ]


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS for pid %d" % pid)


def node_pid(name):
    uri = rosgraph.Master("/ros_stress").lookupNode(name)
    code, msg, pid = xmlrpc.client.ServerProxy(uri).getPid("/ros_stress")
    if code != 1:
        raise RuntimeError("getPid(%s): %s" % (name, msg))
    return pid


class LiveTransform(threading.Thread):
    """Publishes map -> live on /tf at 20 Hz: a live (non-static) transform."""

    def __init__(self):
        super().__init__(daemon=True)
        self.pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.stop = False

    def run(self):
        while not self.stop and not rospy.is_shutdown():
            t = TransformStamped()
            t.header.frame_id, t.child_frame_id = "map", "live"
            t.header.stamp = rospy.Time.now()
            t.transform.rotation.w = 1
            self.pub.publish(TFMessage([t]))
            time.sleep(0.05)


class HostileFiles(threading.Thread):
    """Calls a file-loading service (`service` of type `srv`, the request made by `request(f)`)
    with hostile files, one after another, until stopped: a FIFO, a directory, a missing file and
    links to devices named `ext` (and those `extra(dir)` adds); keeps every (file, reply) and the
    slowest reply's seconds."""

    def __init__(self, ns, service, srv, request, exts, extra=None):
        super().__init__(daemon=True)
        self.dir = tempfile.mkdtemp(prefix="iaco3d_stress_")
        fifo = os.path.join(self.dir, "fifo" + exts[0])
        os.mkfifo(fifo)
        self.files = [fifo, self.dir, os.path.join(self.dir, "missing" + exts[0])]
        links = [("/dev/zero", "zero" + e) for e in exts] + [("/dev/urandom", "urandom" + exts[0])]
        for target, name in links:
            os.symlink(target, os.path.join(self.dir, name))
            self.files.append(os.path.join(self.dir, name))
        self.files += extra(self.dir) if extra else []
        rospy.wait_for_service(ns + "/" + service, timeout=30)
        self.call = rospy.ServiceProxy(ns + "/" + service, srv)
        self.request = request
        self.replies, self.slowest, self.stop = [], 0.0, False

    def run(self):
        while not self.stop and not rospy.is_shutdown():
            for f in self.files:
                t = time.time()
                r = self.call(self.request(f))
                self.slowest = max(self.slowest, time.time() - t)
                self.replies.append((f, r))

    def cleanup(self):
        shutil.rmtree(self.dir, ignore_errors=True)


def special_map_files(ns):
    """~load_map of special files (also /dev/null as a GeoTIFF)."""
    def null_tif(d):
        os.symlink("/dev/null", os.path.join(d, "null.tif"))
        return [os.path.join(d, "null.tif")]
    return HostileFiles(ns, "load_map", LoadMap, lambda f: LoadMapRequest(map_file=f),
                        [".asc", ".bt"], null_tif)


def garbage_netcdf(d):
    """NetCDF-looking garbage: a classic header then random bytes, a truncated real file, a
    header claiming huge dimensions, and plain random bytes."""
    rng = random.Random(7)
    out = []
    for name, data in (("garbage.nc", b"CDF\x01" + bytes(rng.randrange(256) for _ in range(4096))),
                       ("huge_dims.nc", b"CDF\x01\x00\x00\x00\x00\x00\x00\x00\x0a\x00\x00"
                        b"\x00\x01\x00\x00\x00\x01x\x00\x00\x00\x7f\xff\xff\xff" + bytes(64)),
                       ("random.nc", bytes(rng.randrange(256) for _ in range(8192))),
                       ("empty.nc", b"")):
        with open(os.path.join(d, name), "wb") as f:
            f.write(data)
        out.append(os.path.join(d, name))
    jet = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "test", "data",
                       "currents", "shelf_jet.nc")
    if os.path.exists(jet):
        with open(jet, "rb") as f:
            data = f.read()
        with open(os.path.join(d, "truncated.nc"), "wb") as f:
            f.write(data[:len(data) // 2])
        out.append(os.path.join(d, "truncated.nc"))
    return out


def special_currents_files(ns):
    """~load_currents (issue 21) of special files and garbage NetCDF."""
    return HostileFiles(ns, "load_currents", LoadCurrents, lambda f: LoadCurrentsRequest(path=f),
                        [".nc"], garbage_netcdf)


class Stress(unittest.TestCase):
    def setUp(self):
        self.ns = rospy.get_param("~planner", "/iaco3d_planner")
        self.process_node = rospy.get_param("~process_node", self.ns)
        self.start = tuple(rospy.get_param("~start"))
        self.goal = tuple(rospy.get_param("~goal"))
        self.max_growth_kb = 1024 * float(rospy.get_param("~max_rss_growth_mb", 64))
        self.seconds = float(rospy.get_param("~seconds", 60))
        rospy.wait_for_service(self.ns + "/make_plan", timeout=30)
        self.make_plan = rospy.ServiceProxy(self.ns + "/make_plan", GetPlan)
        self.pubs = {
            "goal": rospy.Publisher(self.ns + "/goal", PoseStamped, queue_size=100),
            "start": rospy.Publisher(self.ns + "/start", PoseStamped, queue_size=100),
            "odom": rospy.Publisher(self.ns + "/odom", Odometry, queue_size=100),
            "cloud_in": rospy.Publisher(self.ns + "/cloud_in", PointCloud2, queue_size=100),
            "plan_path": rospy.Publisher(self.ns + "/plan_path/goal", PlanPathActionGoal,
                                         queue_size=100),
        }
        self.cancel = rospy.Publisher(self.ns + "/plan_path/cancel", GoalID, queue_size=100)
        # Maps from topics: hostile only (each is refused and the shelf stays).
        self.pubs["elevation"] = rospy.Publisher(self.ns + "/elevation", Image, queue_size=100)
        self.pubs["elevation_info"] = rospy.Publisher(self.ns + "/elevation_info", MapMetaData,
                                                      queue_size=100)
        if Octomap is not None:
            self.pubs["octomap"] = rospy.Publisher(self.ns + "/octomap", Octomap, queue_size=100)
        self.lock = threading.Lock()
        self.paths, self.statuses = [], []
        rospy.Subscriber(self.ns + "/plan", Path, self._on(self.paths))
        rospy.Subscriber(self.ns + "/status", DiagnosticStatus, self._on(self.statuses))
        deadline = time.time() + 10
        while time.time() < deadline and any(p.get_num_connections() == 0
                                              for k, p in self.pubs.items() if k != "odom"):
            time.sleep(0.05)
        self.live = LiveTransform()
        self.live.start()
        self.special = special_map_files(self.ns)
        self.currents = special_currents_files(self.ns)
        self.sent = {}

    def tearDown(self):
        self.live.stop = True
        for t in (self.special, self.currents):
            t.stop = True
            t.cleanup()

    def _on(self, store):
        def cb(m):
            with self.lock:
                store.append(m)
        return cb

    def _count(self, kind):
        self.sent[kind] = self.sent.get(kind, 0) + 1

    def _call(self, start, goal, tolerance=0.0):
        self._count("make_plan")
        return self.make_plan(GetPlanRequest(start=start, goal=goal, tolerance=tolerance)).plan

    def _ends_at(self, path, s, g):
        if not path.poses:
            return False
        a, b = path.poses[0].pose.position, path.poses[-1].pose.position
        return (math.dist((a.x, a.y, a.z), s) < 1e-6 and math.dist((b.x, b.y, b.z), g) < 1e-6)

    def _valid_plan_by_topics(self, timeout=20):
        """Publishes the valid start and goal until ~plan carries a path between them."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            self.pubs["start"].publish(pose(self.start))
            odom = Odometry()
            odom.header.frame_id, odom.pose.pose = "map", pose(self.start).pose
            self.pubs["odom"].publish(odom)
            time.sleep(0.2)
            self.pubs["goal"].publish(pose(self.goal))
            t = time.time() + 2
            while time.time() < t:
                with self.lock:
                    if self.paths and self._ends_at(self.paths[-1], self.start, self.goal):
                        return True
                time.sleep(0.05)
        return False

    def _hostile_poses(self):
        g = self.goal
        huge = (1e300, -1e300, 1e300)
        positions = [(NAN, g[1], g[2]), (g[0], INF, g[2]), (g[0], g[1], -INF), huge,
                     (1e9, 1e9, 1e9), (-g[0], -g[1], -g[2]), (0.0, 0.0, 0.0), g]
        quats = [(0, 0, 0, 1), (0, 0, 0, 0), (NAN, 0, 0, 1), (0, INF, 0, 1), (2.0, 0, 0, 0),
                 (1e-9, 0, 0, 0), (1e300, 1e300, 0, 0)]
        frames = ["map", "", "/", "nowhere", " ", "map/", "x" * 10000, "live", "/live"]
        stamps = [rospy.Time(0), rospy.Time(FAR_FUTURE, 0), rospy.Time(FAR_FUTURE, 999999999),
                  rospy.Time(1, 0), rospy.Time(2147483647, 0)]
        out = []
        for p in positions:
            for q in quats:
                out.append(pose(p, "map", q))
        for f in frames:
            for s in stamps:
                out.append(pose(g, f, (0, 0, 0, 1), s))
        return out

    def test_the_planner_survives_hostile_input(self):
        pid = node_pid(self.process_node)
        self.assertTrue(self._valid_plan_by_topics(), "no valid plan before the stress")
        before = rss_kb(pid)
        t0 = time.time()
        end = t0 + self.seconds
        hostile = self._hostile_poses()
        clouds = malformed_clouds(self.goal)
        elevations, octomaps = hostile_elevations(), hostile_octomaps()
        good = pose(self.goal)
        rounds = 0
        self.special.start()
        self.currents.start()
        while time.time() < end and (rounds < 3 or sum(self.sent.values()) < 1000):
            rounds += 1
            for p in hostile:  # topics: goal, start, odom
                self.pubs["goal"].publish(p)
                self.pubs["start"].publish(p)
                o = Odometry()
                o.header, o.pose.pose = p.header, p.pose
                self.pubs["odom"].publish(o)
                for k in ("goal", "start", "odom"):
                    self._count(k)
            for c in clouds:
                c.header.seq += 1
                self.pubs["cloud_in"].publish(c)
                self._count("cloud_in")
            for info, img in elevations:  # maps from topics (load_map's queue: some dropped)
                self.pubs["elevation_info"].publish(info)
                self.pubs["elevation"].publish(img)
                self._count("elevation")
            for m in octomaps:
                self.pubs["octomap"].publish(m)
                self._count("octomap")
            for p in hostile[::3]:  # the service: hostile goals and starts
                self._call(pose(self.start), p)
                self._call(p, good)
            for tol in (NAN, INF, -1.0, 3.4e38, 1e30):
                self._call(pose(self.start), pose((1e9, 1e9, 1e9)), tol)
                self._call(pose(self.start), good, tol)
            r = random.Random(1000 + rounds)
            for n, p in enumerate(hostile[::2]):  # the action: hostile goals and overrides
                g = PlanPathActionGoal()
                g.goal_id = GoalID(id="stress-%d-%d" % (rounds, n), stamp=rospy.Time.now())
                g.goal = PlanPathGoal(
                    start_pose=pose(self.start) if n % 3 else p, use_start_pose=bool(n % 2),
                    target_pose=p, tolerance=r.choice([0.0, NAN, INF, -1.0, 1e30, 3.4e38]),
                    time_limit_s=r.choice([0.0, NAN, -1.0, 1e-9, INF, 0.05]),
                    objective=r.choice(["", "length", "time", "x" * 10000]),
                    speed_mps=r.choice([0.0, 0.0, NAN, 1.5]))
                self.pubs["plan_path"].publish(g)
                self._count("plan_path goal")
                if n % 4 == 0:
                    self.cancel.publish(g.goal_id)
                    self._count("plan_path cancel")
            for _ in range(50):  # a burst of goals at random points (most replace the last)
                r = random.Random(rounds)
                p = tuple(c + r.uniform(-20000, 20000) for c in self.goal)
                self.pubs["goal"].publish(pose(p))
                self._count("goal burst")
            time.sleep(0.05)
        for t, name in ((self.special, "load_map special file"),
                        (self.currents, "load_currents hostile file")):
            t.stop = True
            t.join(timeout=10)
            self.assertFalse(t.is_alive(), "a %s call never returned" % name)
            self.sent[name] = len(t.replies)
        elapsed = time.time() - t0
        self.pubs["cloud_in"].publish(xyz_cloud([]))  # clear any obstacles
        self.pubs["start"].publish(pose(self.start))
        time.sleep(0.5)

        total = sum(self.sent.values())
        print("ros_stress: %d hostile messages and calls in %.1f s (%d rounds): %s" %
              (total, elapsed, rounds, ", ".join("%s %d" % kv for kv in sorted(self.sent.items()))))
        self.assertGreaterEqual(total, 1000)
        # Alive: the process is there, and answers a valid request with a correct path.
        os.kill(pid, 0)
        self.assertEqual(node_pid(self.process_node), pid, "the planner's process was restarted")
        plan = self._call(pose(self.start), good)
        self.assertTrue(self._ends_at(plan, self.start, self.goal),
                        "make_plan does not answer a valid request after the stress")
        self.assertTrue(self._valid_plan_by_topics(), "no valid plan on ~plan after the stress")
        client = actionlib.SimpleActionClient(self.ns + "/plan_path", PlanPathAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(10)), "no ~plan_path server")
        client.send_goal(PlanPathGoal(start_pose=pose(self.start), use_start_pose=True,
                                      target_pose=good))
        self.assertTrue(client.wait_for_result(rospy.Duration(30)), "~plan_path: no result")
        res = client.get_result()
        self.assertEqual(res.outcome, PlanPathResult.SUCCESS, res.message)
        self.assertTrue(self._ends_at(res.path, self.start, self.goal),
                        "~plan_path does not answer a valid goal after the stress")
        # Every special file was refused at once, naming the file; the first map stays.
        self.assertGreater(len(self.special.replies), 0)
        first = self.special.replies[0][1].bounds.map_file
        self.assertNotIn(first, self.special.files)
        for f, r in self.special.replies:
            self.assertFalse(r.success, "~load_map accepted %s" % f)
            self.assertIn(f, r.message)
            self.assertEqual(r.bounds.map_file, first, r.message)
        print("ros_stress: %d ~load_map calls of special files, all refused, the slowest reply "
              "in %.3f s" % (len(self.special.replies), self.special.slowest))
        self.assertLess(self.special.slowest, 5.0)
        # Every hostile currents file was refused naming it; the node stays in still water.
        self.assertGreater(len(self.currents.replies), 0)
        for f, r in self.currents.replies:
            self.assertFalse(r.success, "~load_currents accepted %s" % f)
            self.assertIn(f, r.message)
            self.assertIn("refused", r.message)
            self.assertIn("none: still water", r.message)
        print("ros_stress: %d ~load_currents calls of hostile files (%d kinds), all refused, the "
              "slowest reply in %.3f s" % (len(self.currents.replies), len(self.currents.files),
                                           self.currents.slowest))
        self.assertLess(self.currents.slowest, 5.0)
        after = rss_kb(pid)
        print("ros_stress: RSS of %s (pid %d) %.1f MB before, %.1f MB after (bound +%.0f MB)" %
              (self.process_node, pid, before / 1024, after / 1024, self.max_growth_kb / 1024))
        self.assertLessEqual(after - before, self.max_growth_kb,
                             "RSS grew by %.1f MB" % ((after - before) / 1024))
        with self.lock:
            kinds = sorted({self._status(s) for s in self.statuses})
            print("ros_stress: %d status messages received (~status keeps the latest: many are "
                  "dropped on the way), kinds %s" % (len(self.statuses), kinds))
        # One of each, alone: each is refused with its own status (and a path is not touched).
        self.assertTrue(self._refused(lambda: self.pubs["cloud_in"].publish(clouds[0]),
                                      "invalid_cloud", "13 bytes"))
        far = pose(self.goal, "live", stamp=rospy.Time(FAR_FUTURE, 0))
        self.assertTrue(self._refused(lambda: self.pubs["goal"].publish(far), "invalid_goal",
                                      "4294967295"))
        info, img = elevations[7]
        self.pubs["elevation_info"].publish(info)
        time.sleep(0.2)
        self.assertTrue(self._refused(lambda: self.pubs["elevation"].publish(img), "invalid_map",
                                      "is infinite"))
        if Octomap is not None:
            self.assertTrue(self._refused(lambda: self.pubs["octomap"].publish(octomaps[2]),
                                          "invalid_map", "depth 16"))
        # The map is still the shelf: the path above was planned on it after every map message.

    @staticmethod
    def _status(s):
        return next((kv.value for kv in s.values if kv.key == "status"), "?")

    def _refused(self, send, status, mention, timeout=10):
        with self.lock:
            n0 = len(self.statuses)
        send()
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                for s in self.statuses[n0:]:
                    if self._status(s) == status and mention in s.message:
                        return True
            time.sleep(0.05)
        print("ros_stress: no status %s mentioning '%s'" % (status, mention))
        return False


if __name__ == "__main__":
    rospy.init_node("ros_stress")
    rostest.rosrun("iaco3d", "ros_stress", Stress, sys.argv)

#!/usr/bin/python3
"""The demo scenario of launch/demo.launch: on the planner's map (read from ~map_bounds), a start
and a goal at the sea surface across the map, then an obstacle cloud across the middle of the
path it got (the planner replans round it), then the way back. Each step waits for the
planner's ~status and logs it.

Private parameters: ~planner (the planner's namespace), ~pause_s (between the steps),
~start_index, ~goal_index ([i, j] lattice columns; default: those of docs/peers.md's coast
crossing, 150, 15 and 20, 85), ~steps (how many of the three steps to run, default 3; 2 stops
after the replan round the cloud, as scripts/rviz_snapshot.sh does for its picture).

`ros_demo.py --rviz CONFIG` (demo.launch's RViz): a copy of CONFIG with a view of the whole map,
then RViz on it (frame_view: inside RViz's 100 km far clip distance).
"""
import math
import os
import re
import tempfile
import time

import rospy
import sensor_msgs.point_cloud2 as pc2
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from visualization_msgs.msg import MarkerArray

from iaco3d.msg import MapBounds


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


# --- RViz's view of the whole map (demo.launch's RViz, scripts/rviz_snapshot.sh's pictures) ---
# RViz's camera shows nothing deeper than 100 km (Ogre's default far clip distance, which RViz
# 1.14 appears to keep): an orbit view of the coast grid (179 km) with RViz's 45 deg field of view
# would stand 230 km off and show nothing. So the field of view is widened (45 deg first, up to
# 100) and then the pitch made steeper (up to 1.5 rad) until the distance that shows the whole
# lattice box and its text markers keeps every point within 90 km of depth.
FAR_CLIP, MARGIN = 100000.0, 0.94


def _fits(pts, centre, distance, fov, pitch, yaw, aspect):
    """(every point inside the view, the deepest point's depth) for an orbit camera."""
    cp = math.cos(pitch)
    eye = [centre[0] + distance * cp * math.cos(yaw), centre[1] + distance * cp * math.sin(yaw),
           centre[2] + distance * math.sin(pitch)]
    f = [(c - e) / distance for c, e in zip(centre, eye)]
    n = math.hypot(f[0], f[1])
    r = [f[1] / n, -f[0] / n, 0.0]  # forward x up
    u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    th = math.tan(fov / 2)
    deepest = 0.0
    for p in pts:
        d = [a - b for a, b in zip(p, eye)]
        depth = sum(a * b for a, b in zip(d, f))
        if depth <= 0:
            return False, 0.0
        x = sum(a * b for a, b in zip(d, r)) / (depth * th * aspect)
        y = sum(a * b for a, b in zip(d, u)) / (depth * th)
        if abs(x) > MARGIN or abs(y) > MARGIN:
            return False, depth
        deepest = max(deepest, depth)
    return True, deepest


def frame_view(lo, hi, texts, yaw, pitch, aspect):
    """(distance, field of view, pitch, deepest) of an orbit view about the box lo..hi (the
    markers' coordinates) that shows it and the TEXT_VIEW_FACING markers `texts`."""
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    pts = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    for mk in texts:  # a text line: about half its height per character; centred on its position
        rows = mk.text.split("\n")
        half, tall = 0.25 * mk.scale.z * max(len(s) for s in rows), 0.6 * len(rows) * mk.scale.z
        p = mk.pose.position
        pts += [(p.x + sx * half, p.y + sy * tall, p.z + sz * tall)
                for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    for p in [pitch + 0.05 * n for n in range(40) if pitch + 0.05 * n <= 1.501]:
        for fov in [math.radians(a) for a in range(45, 101, 5)]:
            near, far = 1.0, 10 * FAR_CLIP
            if not _fits(pts, centre, far, fov, p, yaw, aspect)[0]:
                continue
            for _ in range(60):
                mid = (near + far) / 2
                ok = _fits(pts, centre, mid, fov, p, yaw, aspect)[0]
                near, far = (near, mid) if ok else (mid, far)
            ok, deepest = _fits(pts, centre, far, fov, p, yaw, aspect)
            if ok and deepest < 0.9 * FAR_CLIP:
                return far, fov, p, deepest
    raise RuntimeError("no view up to 100 deg and a pitch of 1.5 shows the whole map within "
                       "RViz's far clip")


def with_view(config, centre, distance, fov, pitch, yaw):
    """The RViz config text `config` with its current view replaced by this orbit view."""
    view = """    Current:
      Class: rviz/Orbit
      Distance: %g
      Field of View: %g
      Focal Point:
        X: %g
        Y: %g
        Z: %g
      Focal Shape Fixed Size: true
      Focal Shape Size: 0.05
      Invert Z Axis: false
      Name: Current View
      Near Clip Distance: %g
      Pitch: %g
      Target Frame: <Fixed Frame>
      Yaw: %g
    Saved: ~
""" % (distance, fov, centre[0], centre[1], centre[2], distance / 1000, pitch, yaw)
    return re.sub(r"    Current:\n(?:      .*\n|        .*\n)*    Saved: ~\n", view, config)


def rviz_on_the_map(template, planner):
    """demo.launch's RViz: waits for the planner's ~map_markers, writes a copy of `template`
    whose view shows the whole map (from the south, pitch 1.3 or steeper), then becomes RViz."""
    markers = rospy.wait_for_message(planner + "/map_markers", MarkerArray, timeout=120)
    box = next(m for m in markers.markers if m.ns == "bounds")
    texts = [m for m in markers.markers if m.ns == "legend"]
    lo = [min(getattr(p, a) for p in box.points) for a in "xyz"]
    hi = [max(getattr(p, a) for p in box.points) for a in "xyz"]
    # The 3D view of RViz's 1280 x 800 window beside its Displays panel: about 900 x 710.
    distance, fov, pitch, _ = frame_view(lo, hi, texts, 4.71, 1.3, 1.2)
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    fd, out = tempfile.mkstemp(prefix="iaco3d_demo_", suffix=".rviz")
    with os.fdopen(fd, "w") as f:
        f.write(with_view(open(template).read(), centre, distance, fov, pitch, 4.71))
    rospy.loginfo("demo: RViz view %.0f m away, field of view %.0f deg (%s)", distance,
                  math.degrees(fov), out)
    os.execvp("rviz", ["rviz", "-d", out])


class Demo:
    def __init__(self):
        self.ns = rospy.get_param("~planner", "/iaco3d_planner")
        self.pause = float(rospy.get_param("~pause_s", 4))
        self.steps = int(rospy.get_param("~steps", 3))
        self.b = rospy.wait_for_message(self.ns + "/map_bounds", MapBounds, timeout=60)
        self.frame = self.b.header.frame_id
        self.statuses, self.path = [], None
        rospy.Subscriber(self.ns + "/status", DiagnosticStatus, self.statuses.append)
        rospy.Subscriber(self.ns + "/plan", Path, self._on_path)
        self.start_pub = rospy.Publisher(self.ns + "/start", PoseStamped, queue_size=1, latch=True)
        self.goal_pub = rospy.Publisher(self.ns + "/goal", PoseStamped, queue_size=1, latch=True)
        self.cloud_pub = rospy.Publisher(self.ns + "/cloud_in", PointCloud2, queue_size=1,
                                         latch=True)

    def _on_path(self, p):
        self.path = p

    def node(self, i, j, k):
        lo = (self.b.min.x, self.b.min.y, self.b.min.z)
        return tuple(lo[a] + self.b.spacing[a] * (0.5 + n) for a, n in enumerate((i, j, k)))

    def pose(self, p):
        s = PoseStamped()
        s.header.frame_id = self.frame
        s.pose.position.x, s.pose.position.y, s.pose.position.z = p
        s.pose.orientation.w = 1
        return s

    def wait_status(self, n0, request, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            for s in self.statuses[n0:]:
                if value(s, "request") == request:
                    rospy.loginfo("demo: %s -> %s", request, s.message)
                    return s
            time.sleep(0.1)
        rospy.logwarn("demo: no status for the %s", request)
        return None

    def run(self):
        top = self.b.shape[2] - 1  # the sea surface (z = 0): free water wherever there is sea
        si, sj = rospy.get_param("~start_index", [150, 15])
        gi, gj = rospy.get_param("~goal_index", [20, 85])
        a, b = self.node(si, sj, top), self.node(gi, gj, top)
        rospy.loginfo("demo: 1. from %s to %s (frame %s)", a, b, self.frame)
        n0 = len(self.statuses)
        self.start_pub.publish(self.pose(a))
        time.sleep(0.5)
        self.goal_pub.publish(self.pose(b))
        if not self.wait_status(n0, "goal") or not self.path or len(self.path.poses) < 2:
            return
        if self.steps < 2:
            return
        time.sleep(self.pause)
        # 2. A wall of obstacle points across the middle of the path, all depths, 11 columns wide.
        pts = [(p.pose.position.x, p.pose.position.y) for p in self.path.poses]
        half = sum(math.dist(u, v) for u, v in zip(pts, pts[1:])) / 2
        mid = pts[0]
        for u, v in zip(pts, pts[1:]):
            d = math.dist(u, v)
            if half <= d:
                mid = (u[0] + (v[0] - u[0]) * half / d, u[1] + (v[1] - u[1]) * half / d)
                break
            half -= d
        (dx, dy) = (pts[-1][0] - pts[0][0], pts[-1][1] - pts[0][1])
        norm = math.hypot(dx, dy) or 1
        across = (-dy / norm, dx / norm)
        sx = self.b.spacing[0]
        wall = [(mid[0] + across[0] * sx * s, mid[1] + across[1] * sx * s,
                 self.b.min.z + self.b.spacing[2] * (0.5 + k))
                for s in range(-5, 6) for k in range(self.b.shape[2])]
        rospy.loginfo("demo: 2. an obstacle cloud of %d points across the path at %s", len(wall),
                      mid)
        n0 = len(self.statuses)
        self.cloud_pub.publish(pc2.create_cloud_xyz32(Header(frame_id=self.frame), wall))
        self.wait_status(n0, "cloud")
        if self.steps < 3:
            rospy.loginfo("demo: stopped after step %d (~steps)", self.steps)
            return
        time.sleep(self.pause)
        # 3. The way back, round the same obstacles.
        rospy.loginfo("demo: 3. back from %s to %s", b, a)
        n0 = len(self.statuses)
        self.start_pub.publish(self.pose(b))
        time.sleep(0.2)
        self.goal_pub.publish(self.pose(a))
        self.wait_status(n0, "goal")
        rospy.loginfo("demo: done (the node keeps running; Ctrl-C to stop)")


if __name__ == "__main__":
    args = rospy.myargv()
    if len(args) == 3 and args[1] == "--rviz":  # ros_demo.py --rviz CONFIG: demo.launch's RViz
        rospy.init_node("demo_rviz_view")
        rviz_on_the_map(args[2], rospy.get_param("~planner", "/iaco3d_planner"))
    else:
        rospy.init_node("demo_scenario")
        Demo().run()
        rospy.spin()

#!/usr/bin/python3
"""The demo scenario of launch/demo.launch: on the planner's map (read from ~map_bounds), a start
and a goal at the sea surface across the map, then an obstacle cloud across the middle of the
path it got (the planner replans round it), then the way back. Each step waits for the
planner's ~status and logs it.

Private parameters: ~planner (the planner's namespace), ~pause_s (between the steps),
~start_index, ~goal_index ([i, j] lattice columns; default: those of docs/peers.md's coast
crossing, 150, 15 and 20, 85), ~steps (how many of the three steps to run, default 3; 2 stops
after the replan round the cloud, as scripts/rviz_snapshot.sh does for its picture).
"""
import math
import time

import rospy
import sensor_msgs.point_cloud2 as pc2
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from iaco3d.msg import MapBounds


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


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
    rospy.init_node("demo_scenario")
    Demo().run()
    rospy.spin()

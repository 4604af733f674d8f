#!/usr/bin/env bash
# Screenshots of RViz showing the iaco3d planner on a bundled map. Starts a ROS master and
#  - coast: launch/demo.launch (rviz:=false, steps:=2): the planner on the Juan de Fuca coast
#    grid and scripts/ros_demo.py's crossing, then its obstacle cloud across the path; waits for
#    the replan round it;
#  - steep: planner_node on the steep slope, a start and a goal; waits for ~plan;
# then RViz with config/iaco3d.rviz under Xvfb, its view written into a copy of the config
# (orbit about the lattice box's centre; the distance and field of view that show the whole box
# and its legends inside RViz's far clip distance; the raw lattice path turned off), plus a
# legend of the path markers shown (and, for the demo, the path before the cloud, thin white)
# published by this script; grabs the screen into a PNG (python3-pil, ImageGrab over XCB).
# Every process it starts is stopped on exit, failure included; each wait is bounded.
#
#   scripts/rviz_snapshot.sh [steep|coast|all]    default: all
#   IACO3D_WS=/tmp/ws scripts/rviz_snapshot.sh    the catkin workspace (scripts/ros_test.sh makes
#                                                 one; built here when planner_node is missing)
# Writes docs/img/rviz_steep_slope.png and/or docs/img/rviz_coast.png.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${IACO3D_WS:-/tmp/iaco3d_ws}"
WHICH="${1:-all}"
TMP="$(mktemp -d /tmp/iaco3d_rviz.XXXXXX)"
PIDS=()
PY=/usr/bin/python3
export PATH="/usr/bin:$PATH"  # Debian's python3 (rospy, PIL), not a pyenv one

cleanup() {
  local rc=$?
  for pid in "${PIDS[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  sleep 1
  for pid in "${PIDS[@]}"; do kill -KILL -- "-$pid" 2>/dev/null || true; done
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT INT TERM

# Starts "$@" in its own process group (so cleanup stops it and all its children).
start_bg() {
  local log="$1"
  shift
  setsid "$@" >"$log" 2>&1 &
  PIDS+=("$!")
}

# --- the workspace --------------------------------------------------------------------------------
if [ ! -x "$WS/devel/lib/iaco3d/planner_node" ]; then
  echo "rviz_snapshot.sh: building planner_node in $WS"
  mkdir -p "$WS/src" && ln -sfn "$REPO" "$WS/src/iaco3d"
  (cd "$WS" && catkin_make -j2 -DPYTHON_EXECUTABLE=$PY -DPython3_EXECUTABLE=$PY planner_node iaco3d_nodelet)
fi
set +u  # setup.bash reads unset variables
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
export ROS_HOME="$TMP/ros_home" ROS_LOG_DIR="$TMP/ros_log" ROS_HOSTNAME=localhost
unset ROS_IP
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR" "$REPO/docs/img"

# --- the scene of one picture (Python, run by snapshot) -----------------------------------------
cat >"$TMP/scene.py" <<'EOF'
# The scene of one picture (written to $TMP/scene.py, run by snapshot()): waits for the map
# markers and the plan(s), writes RViz's view, publishes the path legend and keeps it latched.
import math, os, re, sys, time
import rospy, tf2_ros
from geometry_msgs.msg import PoseStamped, Point
from nav_msgs.msg import Path
from diagnostic_msgs.msg import DiagnosticStatus
from visualization_msgs.msg import Marker, MarkerArray

mode, start, goal, template, out = sys.argv[1:6]
exaggeration, yaw, pitch = (float(v) for v in sys.argv[6:9])
ready = sys.argv[9]
sys.path.insert(0, sys.argv[10])
import ros_demo  # noqa: E402 (scripts/)
rospy.init_node("rviz_snapshot")
status, plans = [], []
rospy.Subscriber("/iaco3d_planner/status", DiagnosticStatus, status.append)
rospy.Subscriber("/iaco3d_planner/plan", Path, plans.append)
markers = rospy.wait_for_message("/iaco3d_planner/map_markers", MarkerArray, timeout=120)
box = next(m for m in markers.markers if m.ns == "bounds")
legend = next(m for m in markers.markers if m.ns == "legend")
lo = [min(getattr(p, a) for p in box.points) for a in "xyz"]
hi = [max(getattr(p, a) for p in box.points) for a in "xyz"]
kinds = ", ".join("%s %d" % (m.ns, len(m.points)) for m in markers.markers if m.ns)
print("map markers:", kinds, "; box", lo, "..", hi, "; legend:", legend.text.replace("\n", " | "))
frame = box.header.frame_id


def value(st, key):
    return next((kv.value for kv in st.values if kv.key == key), "")


def wait_status(request, timeout=150):
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        for s in status:
            if value(s, "request") == request and value(s, "poses") not in ("", "0"):
                return s
            if value(s, "request") == request and s.level != DiagnosticStatus.OK:
                sys.exit("%s: %s" % (request, s.message))
        time.sleep(0.2)
    sys.exit("no successful ~status for the %s" % request)


if mode == "node":
    # The ends are given in grid coordinates, moved by the grid -> output transform when the
    # node publishes one (else the two coincide).
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    shift = [0.0, 0.0, 0.0]
    try:
        t = buf.lookup_transform(frame, "utm", rospy.Time(0), rospy.Duration(2.0)).transform
        shift = [t.translation.x, t.translation.y, t.translation.z]
    except Exception as e:
        print("no transform utm ->", frame, "(", type(e).__name__, "): grid coordinates as given")

    def pose(text):
        p = PoseStamped()
        p.header.frame_id = frame
        p.pose.position.x, p.pose.position.y, p.pose.position.z = (
            float(v) + s for v, s in zip(text.split(","), shift))
        p.pose.orientation.w = 1
        return p

    sp = rospy.Publisher("/iaco3d_planner/start", PoseStamped, queue_size=1, latch=True)
    gp = rospy.Publisher("/iaco3d_planner/goal", PoseStamped, queue_size=1, latch=True)
    rospy.sleep(1.0)
    sp.publish(pose(start))
    rospy.sleep(0.5)
    gp.publish(pose(goal))
    print("status:", wait_status("goal").message)
    before = None
else:  # the demo: its crossing, then its cloud across the path and the replan round it
    print("status:", wait_status("goal").message)
    rospy.sleep(0.5)
    before = plans[-1] if plans else None
    print("status:", wait_status("cloud").message)
rospy.sleep(1.0)
if not plans or len(plans[-1].poses) < 2 or (mode == "demo" and before is None):
    sys.exit("no path on ~plan")

# The legend of the path markers shown (the raw lattice path is turned off in the view), at the
# box's near bottom edge; for the demo, the path before the cloud too.
extent = max(hi[0] - lo[0], hi[1] - lo[1])
lines = ["path (magenta) from start (green) to goal (red)"]
arr = MarkerArray()
if before is not None:
    lines = ["replanned path (magenta) from start (green) to goal (red)",
             "obstacle cloud dropped across the first path (orange)",
             "first path, before the cloud (white)"]
    m = Marker()
    m.header.frame_id, m.ns, m.id, m.type = frame, "first_path", 0, Marker.LINE_STRIP
    m.pose.orientation.w = 1
    m.points = [Point(q.pose.position.x, q.pose.position.y, exaggeration * q.pose.position.z)
                for q in before.poses]
    m.scale.x = extent / 500
    m.color.r = m.color.g = m.color.b = 0.95
    m.color.a = 0.9
    arr.markers.append(m)
t = Marker()
t.header.frame_id, t.ns, t.id, t.type = frame, "path_legend", 0, Marker.TEXT_VIEW_FACING
t.pose.orientation.w = 1
# (lines centred on the position: clear of the box by a line, at its bottom, never behind the mesh)
t.pose.position = Point((lo[0] + hi[0]) / 2, lo[1] - (len(lines) / 2 + 1) * legend.scale.z, lo[2])
t.scale.z = legend.scale.z
t.color.r = t.color.g = t.color.b = t.color.a = 1.0
t.text = "\n".join(lines)
arr.markers.append(t)
pub = rospy.Publisher("/rviz_snapshot/markers", MarkerArray, queue_size=1, latch=True)
pub.publish(arr)

# The view (scripts/ros_demo.py's, as demo.launch's RViz gets it): the whole box and both legends
# inside RViz's far clip, in the 1248 x 708 view of a 1280 x 800 screen without panels.
distance, fov, pitch, deepest = ros_demo.frame_view(lo, hi, (legend, t), yaw, pitch, 1248 / 708)
print("view: distance %.0f m, field of view %.0f deg, pitch %.2f, deepest point %.0f m"
      % (distance, math.degrees(fov), pitch, deepest))
centre = [(a + b) / 2 for a, b in zip(lo, hi)]
text = ros_demo.with_view(open(template).read(), centre, distance, fov, pitch, yaw)
if os.environ.get("IACO3D_SNAPSHOT_PANELS") != "1":  # the 3D view alone (=1: keep the panels)
    text = re.sub(r"Panels:\n(?:  .*\n)*", "Panels: []\n", text, count=1)
if exaggeration != 1:  # ~plan is true to scale: it would lie below the exaggerated markers
    text = re.sub(r"(      Enabled: )true(\n(?:      .*\n)*?      Name: iaco3d plan\n)", r"\1false\2",
                  text)
# The raw lattice path off (the legend does not name it); this script's markers on.
text = re.sub(r"(      Marker Topic: /iaco3d_planner/markers\n      Name: iaco3d plan markers\n"
              r"      Namespaces:\n)        \{\}\n", r"\1        raw_path: false\n", text)
text = text.replace("  Displays:\n", """  Displays:
    - Class: rviz/MarkerArray
      Enabled: true
      Marker Topic: /rviz_snapshot/markers
      Name: snapshot legend
      Namespaces:
        {}
      Queue Size: 10
      Value: true
""", 1)
open(out, "w").write(text)
open(ready, "w").write("ready\n")
print("view written; publishing the path legend until stopped")
sys.stdout.flush()
rospy.spin()
EOF

# --- one picture ----------------------------------------------------------------------------------
# snapshot NAME YAW PITCH demo EXAGGERATION              the coast demo (launch/demo.launch)
# snapshot NAME YAW PITCH node EXAGGERATION MAP "START" "GOAL" [name:=value ...]
snapshot() {
  local name="$1" yaw="$2" pitch="$3" mode="$4" exaggeration="$5"
  shift 5
  local out="$REPO/docs/img/rviz_$name.png" port start="" goal=""
  port="$($PY -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')"
  export ROS_MASTER_URI="http://localhost:$port"
  local first=${#PIDS[@]}
  echo "== $name: $mode, exaggeration $exaggeration (master on port $port)"
  start_bg "$TMP/roscore_$name.log" roscore -p "$port"
  timeout 30 bash -c 'until rosparam list >/dev/null 2>&1; do sleep 0.5; done' ||
    { echo "rviz_snapshot.sh: roscore did not start" >&2; cat "$TMP/roscore_$name.log" >&2; return 1; }
  if [ "$mode" = demo ]; then
    start_bg "$TMP/planner_$name.log" roslaunch iaco3d demo.launch rviz:=false pause_s:=1 steps:=2 \
      marker_exaggeration:="$exaggeration"
  else
    local map="$1"
    start="$2" goal="$3"
    shift 3
    rosparam load "$REPO/config/iaco3d.yaml" /iaco3d_planner
    start_bg "$TMP/planner_$name.log" rosrun iaco3d planner_node __name:=iaco3d_planner \
      _map_file:="$map" _marker_exaggeration:="$exaggeration" "$@"
  fi

  # Wait for the map markers and the plan(s), write the view, publish the path legend (latched
  # by this process, which keeps running until the picture is taken).
  rm -f "$TMP/ready"
  start_bg "$TMP/scene_$name.log" timeout 400 $PY "$TMP/scene.py" "$mode" "$start" "$goal" \
    "$REPO/config/iaco3d.rviz" "$TMP/view.rviz" "$exaggeration" "$yaw" "$pitch" "$TMP/ready" \
    "$REPO/scripts"
  local spid="${PIDS[-1]}"
  if ! timeout 300 bash -c "until [ -e '$TMP/ready' ]; do kill -0 $spid 2>/dev/null || exit 1; sleep 1; done"; then
    echo "rviz_snapshot.sh: $name: no plan or no view; its log, then the planner's:" >&2
    tail -20 "$TMP/scene_$name.log" >&2
    tail -20 "$TMP/planner_$name.log" >&2
    return 1
  fi
  cat "$TMP/scene_$name.log"

  # RViz under Xvfb; grab the screen every 5 s until two grabs agree (the picture has settled).
  start_bg "$TMP/rviz_$name.log" xvfb-run -a -s "-screen 0 1280x800x24" bash -c '
    rviz -d "$1" &
    rviz=$!
    /usr/bin/python3 - "$2" <<"EOF"
import os, sys, time
from PIL import ImageChops, ImageGrab
time.sleep(15)
last = None
for attempt in range(24):
    # The 3D view alone: below the menu and tool bars, above the status bar (its fps counter
    # changes every frame), inside the two dock handles (RViz 1.14 at 1280 x 800, no panels).
    img = ImageGrab.grab(xdisplay=os.environ["DISPLAY"]).convert("RGB")
    if os.environ.get("IACO3D_SNAPSHOT_PANELS") != "1":
        img = img.crop((16, 62, 1264, 770))
    colours = len(img.getcolors(1 << 20) or [])
    if last is not None and colours > 500 and ImageChops.difference(img, last).getbbox() is None:
        img.save(sys.argv[1], optimize=True)
        print("saved", sys.argv[1], img.size, colours, "colours")
        sys.exit(0)
    if last is not None:
        print("attempt", attempt, colours, "colours, changed", ImageChops.difference(img, last).getbbox())
    last = img
    time.sleep(5)
if last is not None:  # the last grab, to see what went wrong
    last.save("/tmp/" + os.path.basename(sys.argv[1]) + ".unsettled.png")
sys.exit("the picture did not settle (last grab: /tmp/" + os.path.basename(sys.argv[1]) + ".unsettled.png)")
EOF
    rc=$?
    kill $rviz
    exit $rc' _ "$TMP/view.rviz" "$out"
  local xpid="${PIDS[-1]}"
  if ! timeout 200 bash -c "while kill -0 $xpid 2>/dev/null; do sleep 1; done"; then
    echo "rviz_snapshot.sh: $name: RViz did not finish in 200 s" >&2
    tail -20 "$TMP/rviz_$name.log" >&2
    return 1
  fi
  grep -q "^saved" "$TMP/rviz_$name.log" ||
    { echo "rviz_snapshot.sh: $name: no screenshot" >&2; tail -20 "$TMP/rviz_$name.log" >&2; return 1; }
  grep "^saved" "$TMP/rviz_$name.log"
  # Stop this picture's master and planner before the next one.
  for pid in "${PIDS[@]:$first}"; do kill -TERM -- "-$pid" 2>/dev/null || true; done
  sleep 2
}

case "$WHICH" in
  steep | all)
    # The continental slope off Vancouver Island, exaggerated 4 times: README's index request
    # (--start-index 0,17,4 --goal-index 20,4,8), from the deep north-west up to the south-east.
    snapshot steep_slope 4.71 1.0 node 4 "$REPO/data/b_steep_slope_21x21.asc" \
      280300,5343800,-729 300300,5330800,-243
    ;;&
  coast | all)
    # launch/demo.launch on the Juan de Fuca coast (land and NODATA): the crossing, the obstacle
    # cloud across it, the replan round the cloud; seen from the south, 6 times exaggerated.
    snapshot coast 4.71 1.3 demo 6
    ;;
  steep | coast | all) ;;
  *) echo "usage: $0 [steep|coast|all]" >&2; exit 2 ;;
esac

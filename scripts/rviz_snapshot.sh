#!/usr/bin/env bash
# A screenshot of RViz showing the iaco3d planner on a bundled map: starts a ROS master, the
# planner (planner_node) on the map, sends a start and a goal, waits for ~plan, then RViz with
# config/iaco3d.rviz under Xvfb, its view written into a copy of the config (focal point = the
# centre of the lattice box as ~map_markers gives it, distance = what shows all of it), and
# grabs the screen into a PNG (python3-pil, ImageGrab over XCB). Every process it starts is
# stopped on exit, failure included; each wait is bounded.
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

# --- one picture ----------------------------------------------------------------------------------
# snapshot NAME MAP "START" "GOAL" EXAGGERATION YAW PITCH [name:=value ...]
snapshot() {
  local name="$1" map="$2" start="$3" goal="$4" exaggeration="$5" yaw="$6" pitch="$7"
  shift 7
  local out="$REPO/docs/img/rviz_$name.png" port
  port="$($PY -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')"
  export ROS_MASTER_URI="http://localhost:$port"
  local first=${#PIDS[@]}
  echo "== $name: $map, start $start, goal $goal, exaggeration $exaggeration (master on port $port)"
  start_bg "$TMP/roscore_$name.log" roscore -p "$port"
  timeout 30 bash -c 'until rosparam list >/dev/null 2>&1; do sleep 0.5; done' ||
    { echo "rviz_snapshot.sh: roscore did not start" >&2; cat "$TMP/roscore_$name.log" >&2; return 1; }
  rosparam load "$REPO/config/iaco3d.yaml" /iaco3d_planner
  local params=(_map_file:="$map" _marker_exaggeration:="$exaggeration" "$@")
  start_bg "$TMP/planner_$name.log" rosrun iaco3d planner_node __name:=iaco3d_planner "${params[@]}"

  # Wait for the map markers, send the ends, wait for the plan, write the view.
  if ! timeout 120 $PY - "$start" "$goal" "$REPO/config/iaco3d.rviz" "$TMP/view.rviz" \
    "$exaggeration" "$yaw" "$pitch" <<'EOF'; then
import math, os, re, sys
import rospy, tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from diagnostic_msgs.msg import DiagnosticStatus
from visualization_msgs.msg import MarkerArray

start, goal, template, out = sys.argv[1:5]
exaggeration, yaw, pitch = (float(v) for v in sys.argv[5:8])
rospy.init_node("rviz_snapshot")
markers = rospy.wait_for_message("/iaco3d_planner/map_markers", MarkerArray, timeout=90)
box = next(m for m in markers.markers if m.ns == "bounds")
lo = [min(getattr(p, a) for p in box.points) for a in "xyz"]
hi = [max(getattr(p, a) for p in box.points) for a in "xyz"]
kinds = ", ".join("%s %d" % (m.ns, len(m.points)) for m in markers.markers if m.ns)
print("map markers:", kinds, "; box", lo, "..", hi)

# Inputs in the output frame (box.header.frame_id): the ends are given in grid coordinates,
# moved by the grid -> output transform when the node publishes one (else the two coincide).
frame = box.header.frame_id
buf = tf2_ros.Buffer()
tf2_ros.TransformListener(buf)
shift = [0.0, 0.0, 0.0]
try:
    t = buf.lookup_transform(frame, "utm", rospy.Time(0), rospy.Duration(2.0)).transform.translation
    shift = [t.x, t.y, t.z]
except Exception as e:  # no grid frame published: grid and output coordinates are the same
    print("no transform utm ->", frame, "(", type(e).__name__, "): grid coordinates as given")

def pose(text):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y, p.pose.position.z = (
        float(v) + s for v, s in zip(text.split(","), shift))
    p.pose.orientation.w = 1
    return p

status = []
rospy.Subscriber("/iaco3d_planner/status", DiagnosticStatus, lambda m: status.append(m))
sp = rospy.Publisher("/iaco3d_planner/start", PoseStamped, queue_size=1, latch=True)
gp = rospy.Publisher("/iaco3d_planner/goal", PoseStamped, queue_size=1, latch=True)
rospy.sleep(1.0)
sp.publish(pose(start))
rospy.sleep(0.5)
gp.publish(pose(goal))
deadline = rospy.Time.now() + rospy.Duration(90)
while not rospy.is_shutdown() and rospy.Time.now() < deadline:
    done = [s for s in status if any(v.key == "request" and v.value in ("goal", "start")
                                     for v in s.values) and s.level != DiagnosticStatus.OK
            or any(v.key == "poses" and v.value not in ("", "0") for v in s.values)]
    if done:
        break
    rospy.sleep(0.2)
if not status:
    sys.exit("no ~status after the goal")
print("status:", status[-1].message)
plan = rospy.wait_for_message("/iaco3d_planner/plan", Path, timeout=30)
if len(plan.poses) < 2:
    sys.exit("no path on ~plan: " + status[-1].message)

# The view: orbit about the box's centre, far enough to show the whole box (45 deg field of view).
# RViz's camera showed nothing beyond 100 km (Ogre's default far clip distance, which RViz 1.14
# appears to keep): a larger map is framed on the path instead (its box, half as large again).
FAR_CLIP = 100000.0
centre = [(a + b) / 2 for a, b in zip(lo, hi)]
diag = math.dist(lo, hi)
distance = 1.1 * diag
if distance + diag / 2 > 0.9 * FAR_CLIP:
    xs = [q.pose.position.x for q in plan.poses]
    ys = [q.pose.position.y for q in plan.poses]
    plo = [min(xs), min(ys), lo[2]]
    phi = [max(xs), max(ys), hi[2]]
    centre = [(a + b) / 2 for a, b in zip(plo, phi)]
    half = [max(0.75 * (b - a), 5000.0) for a, b in zip(plo[:2], phi[:2])]
    diag = math.dist((0, 0, lo[2]), (2 * half[0], 2 * half[1], hi[2]))
    distance = min(1.1 * diag, 0.6 * FAR_CLIP)
    print("map larger than RViz's 100 km far clip: view framed on the path, distance %.0f m" % distance)
view = """    Current:
      Class: rviz/Orbit
      Distance: %g
      Field of View: 0.785398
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
""" % (distance, centre[0], centre[1], centre[2], distance / 1000, pitch, yaw)
text = open(template).read()
text = re.sub(r"    Current:\n(?:      .*\n|        .*\n)*    Saved: ~\n", view, text)
if os.environ.get("IACO3D_SNAPSHOT_PANELS") != "1":  # the 3D view alone (=1: keep the panels)
    text = re.sub(r"Panels:\n(?:  .*\n)*", "Panels: []\n", text, count=1)
if exaggeration != 1:  # ~plan is true to scale: it would lie below the exaggerated markers
    text = re.sub(r"(      Enabled: )true(\n(?:      .*\n)*?      Name: iaco3d plan\n)", r"\1false\2", text)
open(out, "w").write(text)
EOF
    echo "rviz_snapshot.sh: $name: no plan; planner log:" >&2
    tail -20 "$TMP/planner_$name.log" >&2
    return 1
  fi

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
        img.save(sys.argv[1])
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
    snapshot steep_slope "$REPO/data/b_steep_slope_21x21.asc" 280300,5343800,-729 300300,5330800,-243 \
      4 4.0 0.55
    ;;&
  coast | all)
    # Round Cape Flattery on the real coast (land and NODATA), README's routed request.
    snapshot coast "$REPO/data/e_juan_de_fuca_coast_179x106.asc" 424200,5346300,-100 363200,5333300,-50 \
      5 4.71 1.05 _clearance:=20 _levels:=31
    ;;
  steep | coast | all) ;;
  *) echo "usage: $0 [steep|coast|all]" >&2; exit 2 ;;
esac

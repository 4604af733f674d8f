#!/usr/bin/env bash
# Regenerates the benchmarks of planning with ocean currents (issue 21) into docs/currents.md
# (between the currents-bench markers) and docs/img/currents_*.png:
#   bench/currents_reference.py  the independent continuous optimum (NumPy shooting on Zermelo's
#                                heading ODE), with its step-halving convergence;
#   build/bench/bench_currents   the exact lattice optimum (uniform vs Zermelo, resolutions on
#                                the vortex and the steady gyre, the Juan de Fuca departure sweep,
#                                fastest vs shortest on every fixture);
#   bench/currents_report.py     the tables and pictures.
# Reports travel times and gaps (they do not depend on the machine's load), and one timing ratio:
# the 1e6-node request through a current against by length (bench_currents' speed check).
# Usage: scripts/currents.sh [BUILD_DIR]   (default build; configured with -DIACO3D_BUILD_BENCH=ON)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
py=/usr/bin/python3  # Debian's python3-numpy and python3-matplotlib
[ -x "$py" ] || py=python3
cmake --build "$build" -j2 --target bench_currents >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load0=$(cut -d" " -f1-3 /proc/loadavg)
"$py" bench/currents_reference.py "$tmp/ref.json" 2>/dev/null
"$build/bench/bench_currents" "$tmp/bench.json"
load1=$(cut -d" " -f1-3 /proc/loadavg)
"$py" bench/currents_report.py "$tmp/ref.json" "$tmp/bench.json" docs/img >"$tmp/section.md"
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//' || echo unknown)
machine="$(. /etc/os-release && echo "$PRETTY_NAME"), $(uname -m), $cpu, $(nproc) cores"
{
  echo "<!-- currents-bench:begin (scripts/currents.sh; do not edit by hand) -->"
  echo
  echo "Command: \`scripts/currents.sh\` (runs \`bench/currents_reference.py\`,"
  echo "\`build/bench/bench_currents\` and \`bench/currents_report.py\`). Machine: $machine,"
  echo "$(c++ --version | head -1), Release, $(date -u +%Y-%m-%d). Load average when the run started:"
  echo "$load0; when it ended: $load1 (other processes share the cores: that does not change travel"
  echo "times or gaps; the one timing, the speed ratio, is marked as such)."
  echo
  cat "$tmp/section.md"
  echo "<!-- currents-bench:end -->"
} >"$tmp/block.md"
"$py" - "$tmp/block.md" docs/currents.md <<'PY'
import re, sys
block = open(sys.argv[1]).read().rstrip("\n")
doc = open(sys.argv[2]).read()
pat = re.compile(r"<!-- currents-bench:begin.*?<!-- currents-bench:end -->", re.S)
if not pat.search(doc):
    sys.exit("docs/currents.md has no currents-bench markers")
open(sys.argv[2], "w").write(pat.sub(lambda m: block, doc))
PY
echo "docs/currents.md and docs/img/currents_*.png regenerated"

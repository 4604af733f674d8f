#!/usr/bin/env bash
# Regenerates the bundled OctoMap example data/octomap_gap_and_overhang.bt (the fixture
# gapAndOverhang() of test/octomap_fixtures.hpp), plans on it with the CLI and draws
# docs/img/octomap_gap_and_overhang.png.
# Usage: scripts/make_octomap_examples.sh [BUILD_DIR]   (default: build-octomap)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$ROOT/build-octomap}"
cmake -S "$ROOT" -B "$BUILD" >/dev/null
cmake --build "$BUILD" -j2 --target iaco3d_make_octomap_examples iaco3d_plan
OUT="$BUILD/octomap_example"
mkdir -p "$OUT" "$ROOT/docs/img"
"$BUILD/iaco3d_make_octomap_examples" "$OUT"
cp "$OUT/octomap_gap_and_overhang.bt" "$ROOT/data/"
TREE="$ROOT/data/octomap_gap_and_overhang.bt"
# Start and goal in the tree's frame [m]: west of the wall near the seabed, east at mid-depth.
ENDS=(--start 0.5,6.5,3.5 --goal 40.5,6.5,6.5)
"$BUILD/iaco3d_plan" --map "$TREE" "${ENDS[@]}" --algorithm optimal --json "$OUT/optimal.json"
"$BUILD/iaco3d_plan" --map "$TREE" "${ENDS[@]}" --algorithm iaco --runs 5 --json "$OUT/iaco.json"
"$BUILD/iaco3d_plan" --map "$TREE" "${ENDS[@]}" --algorithm aco --runs 5 --json "$OUT/aco.json"
/usr/bin/python3 "$ROOT/scripts/plot_octomap.py" "$OUT/octomap_gap_and_overhang.leaves.json" \
  "$ROOT/docs/img/octomap_gap_and_overhang.png" \
  "$OUT/optimal.json" "$OUT/iaco.json" "$OUT/aco.json"

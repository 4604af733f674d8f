#!/usr/bin/env bash
# Regenerates docs/results.md and its pictures (docs/img/results_*, docs/img/sweep_*) from a clean
# build: the paper's three simulations (ACO, IACO, exact optimum), the ablation, the held-out
# tuning grid, the parameter sweep and the finer lattices. About 5 minutes on 2 cores.
#
# usage: scripts/results.sh [BUILD_DIR]    (default: build-results, deleted and rebuilt)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build-results}"
PY=/usr/bin/python3   # Debian's python3 with numpy and matplotlib
JOBS="${JOBS:-2}"

step() { printf '\n== %s (%s)\n' "$1" "$(date +%H:%M:%S)" >&2; }

step "clean build of iaco3d_plan in $BUILD"
rm -rf "$BUILD"
LAUNCHER=(); if command -v ccache >/dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DIACO3D_BUILD_TESTS=OFF "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target iaco3d_plan >/dev/null

step "benchmark (progress: [step/total elapsed] what)"
"$PY" "$ROOT/bench/paper_bench.py" --plan "$BUILD/iaco3d_plan" --out "$BUILD/paper" \
  --stages scenarios,ablation,validation,sweep,fine

step "pictures"
mkdir -p "$ROOT/docs/img"
"$PY" "$ROOT/scripts/plot_results.py" "$BUILD/paper/paper_results.json" "$ROOT/docs/img"

step "docs/results.md"
"$PY" "$ROOT/bench/paper_report.py" "$BUILD/paper/paper_results.json" "$ROOT/docs/results.md" img
echo "wrote $ROOT/docs/results.md" >&2

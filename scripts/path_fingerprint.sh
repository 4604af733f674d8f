#!/usr/bin/env bash
# Prints every path the CLI plans on the bundled maps (README's commands, the check_optimum.sh
# inputs, the route branch, 1 and 2 threads) with the timings stripped, one JSON document per case:
# two builds that print the same text plan the same paths, bit for bit (lengths printed with 17
# significant digits). A refactor shows it changes no path with
#   scripts/path_fingerprint.sh old/iaco3d_plan > old.txt; scripts/path_fingerprint.sh > new.txt
#   cmp old.txt new.txt
# usage: scripts/path_fingerprint.sh [path/to/iaco3d_plan]
set -euo pipefail
cd "$(dirname "$0")/.."
PLAN=${1:-build/iaco3d_plan}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
S=data/b_steep_slope_21x21.asc F=data/a_flat_shelf_21x21.asc
cases=(
  "--map $S --start 280300,5344800,-600 --goal 300300,5342800,-250 --runs 8"
  "--map $S --start-index 0,17,4 --goal-index 20,4,8 --runs 8 --preset paper"
  "--map $S --start-index 0,17,4 --goal-index 20,4,8 --runs 8 --preset paper --algorithm aco"
  "--map $S --min-depth 480 --start-index 18,0,6 --goal-index 18,20,6 --max-pitch-deg 10 --min-turn-radius-m 200 --densify-spacing-m 500"
  "--map data/octomap_gap_and_overhang.bt --start 0.5,6.5,3.5 --goal 40.5,6.5,6.5 --runs 5"
  "--map data/e_juan_de_fuca_coast_179x106.asc --clearance 20 --levels 31 --start 424200,5346300,-100 --goal 363200,5333300,-50 --runs 3"
  "--map $F --start-index 0,10,5 --goal-index 20,4,6 --no-edge-check --runs 8"
  "--map $F --start-index 10,10,5 --goal-index 10,10,9 --runs 3"
  "--map $F --start-index 10,10,5 --goal-index 10,10,9 --runs 3 --algorithm optimal"
  "--map $S --start-index 0,17,4 --goal-index 20,4,8 --runs 4 --threads 1"
  "--map $S --start-index 0,17,4 --goal-index 20,4,8 --runs 4 --threads 2 --fitness refined"
  "--map $F --start-index 0,10,5 --goal-index 20,4,6 --algorithm optimal --currents test/data/currents/shelf_jet.nc"
  "--map $F --start-index 0,10,5 --goal-index 20,4,6 --runs 4 --currents test/data/currents/shelf_jet.nc"
)
for spec in "$F 0,10,5 20,4,6" "$S 0,18,5 20,16,8" "$S 0,17,4 20,4,8" "$F 20,3,5 0,17,6"; do
  set -- $spec
  for alg in optimal iaco aco; do
    cases+=("--map $1 --start-index $2 --goal-index $3 --no-edge-check --algorithm $alg --runs 8")
  done
done
for c in "${cases[@]}"; do
  echo "== $c"
  rm -f "$tmp/r.json"
  # shellcheck disable=SC2086
  "$PLAN" $c --json "$tmp/r.json" >/dev/null 2>&1 || echo "exit $?"
  /usr/bin/python3 - "$tmp/r.json" <<'PY'
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if not (k.endswith("time_s") and k != "time_limit_s")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return repr(x) if isinstance(x, float) else x
print(json.dumps(strip(json.load(open(sys.argv[1]))), sort_keys=True))
PY
done

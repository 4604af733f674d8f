#!/usr/bin/env bash
# Compares the refinement of two revisions on the cases of bench/refine_compare.cpp: builds that
# file against REV's include/ and against the working tree's, runs both, and prints per case the
# refined lengths, their difference and the segment checks, then the totals.
# Usage: bash bench/refine_compare.sh [REV]   (default REV: main)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
rev="${1:-main}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
git -C "$here" archive "$rev" include | tar -x -C "$tmp"
flags=(-std=c++17 -O3 -DNDEBUG -DIACO3D_SOURCE_DIR="\"$here\"" -I/usr/include/eigen3)
g++ "${flags[@]}" -I"$tmp/include" "$here/bench/refine_compare.cpp" -o "$tmp/old"
g++ "${flags[@]}" -I"$here/include" "$here/bench/refine_compare.cpp" -o "$tmp/new"
"$tmp/old" > "$tmp/old.tsv"
"$tmp/new" > "$tmp/new.tsv"
echo "refinePath: $rev (old) against the working tree (new); lengths in m, times in ms"
echo
paste "$tmp/old.tsv" "$tmp/new.tsv" | awk -F'\t' '
  NR == 1 { printf "| case | lattice | old refined | new refined | new − old | old status | new status | old checks | new checks | old ms | new ms |\n|---|---:|---:|---:|---:|---|---|---:|---:|---:|---:|\n"; next }
  $1 != $7 { print "case lists differ: " $1 " vs " $7; exit 1 }
  {
    d = ($3 >= 0 && $9 >= 0) ? sprintf("%+.3f", $9 - $3) : "—"
    printf "| %s | %.1f | %.3f | %.3f | %s | %s | %s | %d | %d | %.2f | %.2f |\n", $1, $2, $3, $9, d, $4, $10, $5, $11, 1e3 * $6, 1e3 * $12
    if ($3 >= 0 && $9 >= 0) { n++; so += $3; sn += $9; if ($9 - $3 > worst) { worst = $9 - $3; wc = $1 }
      rel = ($9 - $3) / $3; if (rel > worstRel) worstRel = rel }
    co += $5; cn += $11; to += $6; tn += $12
  }
  END {
    printf "\ncases refined by both: %d; total refined length old %.3f m, new %.3f m (%+.4f %%)\n", n, so, sn, 100 * (sn - so) / so
    printf "worst case: %s, new − old = %+.3f m (worst relative %+.4f %%)\n", wc, worst, 100 * worstRel
    printf "segment checks old %d, new %d; time old %.1f ms, new %.1f ms\n", co, cn, 1e3 * to, 1e3 * tn
  }'

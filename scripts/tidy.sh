#!/usr/bin/env bash
# clang-tidy (bugprone-*, performance-*, functions <= 80 lines; see .clang-tidy) over the CLI and
# the core headers it includes, plus one translation unit per public header. Prints the findings
# and their count; exits 0 (a report, not a gate: docs/architecture.md justifies what remains).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${IACO3D_TIDY_BUILD:-build-tidy}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DIACO3D_BUILD_TESTS=ON >/dev/null
cmake --build "$BUILD" --target iaco3d_header_check -j"$(nproc)" >/dev/null 2>&1 || true
files=$(python3 - "$BUILD" <<'PY'
import json, sys
db = json.load(open(sys.argv[1] + "/compile_commands.json"))
print("\n".join(sorted({e["file"] for e in db
                        if "/header_check/" in e["file"] or e["file"].endswith("iaco3d_plan.cpp")})))
PY
)
out=$(mktemp)
# shellcheck disable=SC2086
clang-tidy -p "$BUILD" --quiet $files 2>/dev/null | grep -E "warning:" | sort -u > "$out" || true
cat "$out"
echo "clang-tidy: $(wc -l < "$out") finding(s)"

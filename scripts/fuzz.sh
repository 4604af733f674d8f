#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang 14, ASan + UBSan, asserts live) and runs each on
# its seed corpus for SECONDS (docs/reliability.md, "Fuzzing").
#
#   scripts/fuzz.sh SECONDS [NAME ...]   each harness (or only those named) for SECONDS seconds;
#                                        0 replays the corpora once (the regression inputs) and stops
#
# The seed corpora fuzz/corpus/NAME/ are read, never written: new inputs go to
# $BUILD/corpus/NAME/, crashes to $BUILD/artifacts/NAME/. A crash, sanitizer report, time-out
# (> 10 s for one input) or allocation beyond the limits below fails the script; copy the
# reported input into fuzz/corpus/NAME/ (as regression-NAME-WHAT) once it is fixed.
# Environment: IACO3D_FUZZ_BUILD_DIR (default build-fuzz), IACO3D_JOBS (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:?usage: scripts/fuzz.sh SECONDS [NAME ...]}"
shift
BUILD="${IACO3D_FUZZ_BUILD_DIR:-build-fuzz}"
JOBS="${IACO3D_JOBS:-$(nproc)}"
CXX_BIN="${IACO3D_FUZZ_CXX:-clang++-14}"

export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)}"

echo "== building the fuzzers in $BUILD"
cmake -S fuzz -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_BIN" \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER="$CMAKE_CXX_COMPILER_LAUNCHER"} >/dev/null
cmake --build "$BUILD" -j"$JOBS"

# Checks turned off for findings whose fix is on another branch (fuzz/known_findings.txt).
if grep -q '^raw-messages' fuzz/known_findings.txt 2>/dev/null; then
  echo "fuzz.sh: the printable-message check is off: known finding (fuzz/known_findings.txt)" >&2
  export IACO3D_FUZZ_RAW_MESSAGES=1
fi

mapfile -t ALL < <(grep -v '^$' "$BUILD/fuzzers.txt")
NAMES=("$@")
[ ${#NAMES[@]} -gt 0 ] || NAMES=("${ALL[@]}")

failed=()
for name in "${NAMES[@]}"; do
  exe="$BUILD/fuzz_$name"
  [ -x "$exe" ] || { echo "fuzz.sh: no harness '$name' in this build (built: ${ALL[*]})" >&2; exit 2; }
  work="$BUILD/corpus/$name" art="$BUILD/artifacts/$name"
  mkdir -p "$work" "$art" "fuzz/corpus/$name"
  log="$BUILD/fuzz_$name.log"
  limits=(-timeout=10 -rss_limit_mb=2560 -malloc_limit_mb=2048 -print_final_stats=1
          -artifact_prefix="$art/")
  [ -f "fuzz/$name.dict" ] && limits+=(-dict="fuzz/$name.dict")
  if [ "$SECONDS_EACH" = 0 ]; then
    echo "== fuzz_$name: replaying fuzz/corpus/$name"
    run=(-runs=0)
  else
    echo "== fuzz_$name for ${SECONDS_EACH} s"
    run=(-max_total_time="$SECONDS_EACH")
  fi
  # Inputs of the harness go to its own temporary files (TMPDIR), not the checkout.
  tmp="$(mktemp -d)"
  if TMPDIR="$tmp" "$exe" "${limits[@]}" "${run[@]}" "$work" "fuzz/corpus/$name" >"$log" 2>&1; then
    grep -E '^#[0-9]+.*(DONE|INITED)' "$log" | tail -1 || true
    grep -E '^stat::number_of_executed_units' "$log" || true
  else
    echo "fuzz.sh: fuzz_$name FAILED (log $log, inputs in $art):" >&2
    grep -E -A25 'ERROR|invariant violated|runtime error|Timeout|out-of-memory|leak' "$log" | head -60 >&2 || tail -40 "$log" >&2
    failed+=("$name")
  fi
  rm -rf "$tmp"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: failing harnesses: ${failed[*]}" >&2
  exit 1
fi
echo "== fuzzers clean: ${NAMES[*]}"

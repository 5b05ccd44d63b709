#!/usr/bin/env bash
# Runs every benchmark executable (build/bench/bench_*) and, after each, its Octave counterpart
# bench/octave/<name>.m if there is one, in one run on this machine. Octave runs with
# OPENBLAS_NUM_THREADS=1 and the glibc malloc settings of the Octave-oracle notes (section 1.3).
#
#   tools/bench.sh [BUILD_DIR]      (default: $MAXQ_BUILD_DIR or build; configure with
#                                     -DMAXQ_BUILD_BENCH=ON -DCMAKE_BUILD_TYPE=Release)
# Output: stdout and bench-out/<name>/ (results files, data exchanged with Octave), plus
# bench-out/bench.log with the machine description.
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-${MAXQ_BUILD_DIR:-build}}
OUT=${MAXQ_BENCH_OUT_ROOT:-bench-out}
mkdir -p "$OUT"
LOG="$OUT/bench.log"
{
  echo "# MaxQ benchmarks, $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine: nproc $(nproc), CPU $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "build: $BUILD_DIR"
} | tee "$LOG"
if [ ! -d "$BUILD_DIR/bench" ]; then
  echo "no $BUILD_DIR/bench: build with -DMAXQ_BUILD_BENCH=ON first" | tee -a "$LOG"
  exit 1
fi
OCTAVE=$(command -v octave-cli || command -v octave || true)
status=0
shopt -s nullglob
for exe in "$BUILD_DIR"/bench/bench_*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  name=$(basename "$exe")
  mkdir -p "$OUT/$name"
  dir=$(cd "$OUT/$name" && pwd)
  echo; echo "=== $name ===" | tee -a "$LOG"
  if ! "$exe" --out "$dir" 2>&1 | tee -a "$LOG"; then status=1; fi
  script="bench/octave/$name.m"
  if [ -f "$script" ]; then
    if [ -z "$OCTAVE" ]; then
      echo "octave not found: skipping $script" | tee -a "$LOG"; status=1; continue
    fi
    echo "--- $script (Octave) ---" | tee -a "$LOG"
    if ! MAXQ_BENCH_OUT="$dir" OPENBLAS_NUM_THREADS=1 MALLOC_MMAP_THRESHOLD_=100000000 \
        MALLOC_TRIM_THRESHOLD_=1000000000 "$OCTAVE" --no-gui --no-history --no-window-system --quiet \
        "$script" 2>&1 | tee -a "$LOG"; then status=1; fi
  fi
done
echo; echo "log: $LOG"
exit $status

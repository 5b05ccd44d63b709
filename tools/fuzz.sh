#!/usr/bin/env bash
# Runs the libFuzzer harnesses of fuzz/ (docs/reliability.md) for SECONDS each, one after the
# other, and reports every crash with the path of its reproducer.
#
#   tools/fuzz.sh [SECONDS] [HARNESS...]        (default 60 s; default every fuzz_* harness)
#
# Build: $MAXQ_FUZZ_BUILD_DIR (default build-san), configured when missing with clang-14,
#   -DMAXQ_BUILD_FUZZ=ON -DMAXQ_BUILD_GUI=OFF (ASan + UBSan everywhere), and built for the
#   harnesses asked for unless MAXQ_FUZZ_NO_BUILD=1 (the ctest label "fuzz" sets it).
# Seed corpus: generated (not committed) into OUT/seeds/<harness>/ from data/examples (the
#   example built by that build's maxq-cli: datasets of the .Inp split one per file, .Qdr entries
#   one per file, m-files, ASCII matrices, the simulation CSVs cut to 40 rows) and the malformed
#   catalog tests/io/malformed. Regenerated when missing (delete OUT/seeds to refresh).
# Output: OUT = $MAXQ_FUZZ_OUT (default BUILD/fuzz-out): corpus/<harness>/ (grows from run to
#   run), crashes/<harness>/ (reproducers: crash-*, leak-*, oom-*, timeout-*), logs/<harness>.log.
# Bounds: -max_len=$MAXQ_FUZZ_MAX_LEN (default 8192 bytes), -rss_limit_mb=$MAXQ_FUZZ_RSS_MB
#   (2048), -timeout=$MAXQ_FUZZ_TIMEOUT s per input (default 10; 60 for fuzz_ds_simulation, whose
#   legal inputs simulate the example's 86-state closed loop through limit episodes: every mode
#   switch is a new block diagonalization, 60 ms in a Release build and up to 25 s under the
#   sanitizers on a loaded machine); each harness writes only in a private TMPDIR removed after it.
#   Runs at nice 10 (MAXQ_FUZZ_NICE).
# Seed: -seed=$MAXQ_FUZZ_SEED when set (the ctest label "fuzz" sets MAXQ_FUZZ_CI_SEED, so a CI run
#   repeats the same mutations and a clean run on one machine answers for CI: the explorations
#   are the runs without it, docs/reliability.md); random otherwise. The committed reproducers of
#   past findings, fuzz/regressions/<harness>/, are among the starting inputs. A crash's reproducer
#   is also printed in base64 (up to 16 KiB), so a finding on a machine that is gone is not lost.
# Exit 0 when no harness crashed; 1 otherwise. Replay a reproducer: BUILD/fuzz/HARNESS FILE
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
SECS=${1:-60}
shift || true
BUILD=$(realpath -m "${MAXQ_FUZZ_BUILD_DIR:-build-san}")
OUT=$(realpath -m "${MAXQ_FUZZ_OUT:-$BUILD/fuzz-out}")
MAXLEN=${MAXQ_FUZZ_MAX_LEN:-8192}
RSS=${MAXQ_FUZZ_RSS_MB:-2048}
TIMEOUT=${MAXQ_FUZZ_TIMEOUT:-}
NICE=${MAXQ_FUZZ_NICE:-10}

if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" -DMAXQ_BUILD_GUI=OFF -DMAXQ_BUILD_BENCH=OFF \
    -DMAXQ_BUILD_FUZZ=ON >/dev/null || { echo "fuzz: configuring $BUILD failed" >&2; exit 1; }
fi
if [ $# -gt 0 ]; then HARNESSES=("$@"); else
  mapfile -t HARNESSES < <(sed -n 's/^maxq_add_fuzzer(\([a-z_]*\) .*/\1/p' fuzz/CMakeLists.txt
    sed -n 's/^ *"\([a-z_]*\)|.*/fuzz_ds_\1/p' fuzz/CMakeLists.txt)
fi
if [ "${MAXQ_FUZZ_NO_BUILD:-0}" != 1 ]; then
  cmake --build "$BUILD" -j "${MAXQ_JOBS:-2}" --target maxq-cli "${HARNESSES[@]}" >/dev/null ||
    { echo "fuzz: building the harnesses failed (cmake --build $BUILD)" >&2; exit 1; }
fi

# ---- seed corpus (once; a lock keeps parallel ctest runs from racing) ----
make_seeds() {
  local S="$OUT/seeds" ex
  ex=$(mktemp -d)
  mkdir -p "$S.new"
  cp data/examples/multi-engine-rlb/*.Inp "$ex/"
  # The example's outputs, by this build's maxq-cli (or MAXQ_FUZZ_CLI, or the Release build's).
  local cli=${MAXQ_FUZZ_CLI:-$BUILD/bin/maxq-cli}
  [ -x "$cli" ] || cli=$ROOT/build/bin/maxq-cli
  (cd "$ex" && "$cli" batch Multi-Eng-RLB.Inp --overwrite >/dev/null 2>&1 &&
    "$cli" batch Eng-Out-RLB.Inp --overwrite >/dev/null 2>&1) ||
    echo "fuzz: note: the example batch failed; seeds from the input files only" >&2
  # split_blocks FILE DIR PREFIX: one file per dataset/entry (header line ... dashes line).
  split_blocks() {
    awk -v dir="$2" -v pre="$3" '
      /^[A-Z][A-Z0-9 \/-]* *\.\.\.\.*/ && !open { n++; f = sprintf("%s/%s_%03d", dir, pre, n); open = 1 }
      open { print > f }
      open && /^ *---+ *$/ { close(f); open = 0 }' "$1"
  }
  local all="$S.new/all"
  mkdir -p "$all"
  for f in "$ex"/*.Inp; do split_blocks "$f" "$all" "$(basename "$f" .Inp)"; done
  for h in "${ALL_DATASET_HARNESSES[@]}"; do mkdir -p "$S.new/$h"; done
  mkdir -p "$S.new/fuzz_inp" "$S.new/fuzz_qdr" "$S.new/fuzz_mfile" "$S.new/fuzz_ascii" \
    "$S.new/fuzz_input_table" "$S.new/fuzz_run_csv"
  for f in "$all"/*; do
    local kw; kw=$(head -1 "$f" | sed 's/ *\.\.\..*//')
    local h=""
    case "$kw" in
      "FLIGHT VEHICLE INPUT DATA") h=fuzz_ds_vehicle ;;
      "MIXING LOGIC MATRIX") h=fuzz_ds_mixing ;;
      "ACTUATOR MODEL") h=fuzz_ds_actuator ;;
      "SYSTEM OF TRANSFER FUNCTIONS") h=fuzz_ds_transfer_functions ;;
      "INTERCONNECTION OF SYSTEMS") h=fuzz_ds_interconnection ;;
      "FREQUENCY CONTROL ANALYSIS") h=fuzz_ds_frequency_analysis ;;
      "SIMULATION") h=fuzz_ds_simulation ;;
      "CONVERT TO MATLAB FORMAT") h=fuzz_ds_convert ;;
      "IMPORT FROM MATLAB FORMAT") h=fuzz_ds_import ;;
      "TRIM / STATIC PERFORMANCE ANALYSIS") h=fuzz_ds_trim ;;
    esac
    [ -n "$h" ] && cp "$f" "$S.new/$h/"
    cp "$f" "$S.new/fuzz_inp/"
  done
  # The mixing logic and the trim read the vehicle dataset they name: seed with both in one file.
  for m in "$S.new/fuzz_ds_mixing"/* "$S.new/fuzz_ds_trim"/*; do
    [ -f "$m" ] || continue
    local base; base=$(basename "$m" | sed 's/_[0-9]*$//')
    cat "$all/${base}"_* | awk '/^FLIGHT VEHICLE INPUT DATA/,/^ *---+ *$/' > "$m.with_vehicle"
    cat "$m" >> "$m.with_vehicle"
  done
  for f in tests/io/malformed/*.Inp; do
    cp "$f" "$S.new/fuzz_inp/"
    for h in "${ALL_DATASET_HARNESSES[@]}"; do cp "$f" "$S.new/$h/"; done
  done
  for d in fuzz/regressions/*/; do
    [ -d "$d" ] && [ -d "$S.new/$(basename "$d")" ] && cp "$d"* "$S.new/$(basename "$d")/"
  done
  for f in "$ex"/*.Qdr; do [ -f "$f" ] && split_blocks "$f" "$S.new/fuzz_qdr" "$(basename "$f" .Qdr)"; done
  for f in "$ex"/*.m; do [ -f "$f" ] && head -c "$MAXLEN" "$f" > "$S.new/fuzz_mfile/$(basename "$f")"; done
  for f in "$ex"/*.mat; do
    [ -f "$f" ] && LC_ALL=C grep -qv '^[-+0-9.eE \t]*$' "$f" && continue  # MAT v5 binary: not ASCII
    [ -f "$f" ] && head -c "$MAXLEN" "$f" > "$S.new/fuzz_ascii/$(basename "$f")"
  done
  for f in "$ex"/*.csv; do
    [ -f "$f" ] || continue
    head -40 "$f" > "$S.new/fuzz_run_csv/$(basename "$f")"
    head -40 "$f" > "$S.new/fuzz_input_table/$(basename "$f")"
  done
  rm -rf "$all" "$ex" "$S"
  mv "$S.new" "$S"
}
mapfile -t ALL_DATASET_HARNESSES < <(sed -n 's/^ *"\([a-z_]*\)|.*/fuzz_ds_\1/p' fuzz/CMakeLists.txt)
mkdir -p "$OUT"
(
  flock 9
  [ -d "$OUT/seeds" ] || make_seeds
) 9>"$OUT/.seeds.lock"

# ---- run ----
status=0
declare -a REPORT
for h in "${HARNESSES[@]}"; do
  exe="$BUILD/fuzz/$h"
  if [ ! -x "$exe" ]; then echo "fuzz: $exe is not built" >&2; status=1; continue; fi
  mkdir -p "$OUT/corpus/$h" "$OUT/crashes/$h" "$OUT/logs" "$OUT/seeds/$h"
  before=$(ls "$OUT/crashes/$h" | grep -v '^slow-unit' | wc -l)
  tmp=$(mktemp -d)
  log="$OUT/logs/$h.log"
  start=$(date +%s)
  TMPDIR="$tmp" nice -n "$NICE" "$exe" -max_total_time="$SECS" -max_len="$MAXLEN" -rss_limit_mb="$RSS" \
    -timeout="${TIMEOUT:-$([ "$h" = fuzz_ds_simulation ] && echo 60 || echo 10)}" -print_final_stats=1 ${MAXQ_FUZZ_SEED:+-seed="$MAXQ_FUZZ_SEED"} -artifact_prefix="$OUT/crashes/$h/" \
    "$OUT/corpus/$h" "$OUT/seeds/$h" >"$log" 2>&1
  rc=$?
  rm -rf "$tmp"
  took=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  corpus=$(ls "$OUT/corpus/$h" | wc -l)
  seeds=$(ls "$OUT/seeds/$h" | wc -l)
  new=$(( $(ls "$OUT/crashes/$h" | grep -v '^slow-unit' | wc -l) - before ))
  line=$(printf '%-28s %5ss %10s execs  seeds %4s  corpus %5s  rc %s' "$h" "$took" "${execs:-?}" "$seeds" "$corpus" "$rc")
  if [ "$rc" -ne 0 ] || [ "$new" -gt 0 ]; then
    status=1
    line+="  CRASH"
    echo "$line"
    grep -m3 -E '^==[0-9]+==ERROR|runtime error|^SUMMARY|maxq fuzz:|Test unit written' "$log" | sed 's/^/    /'
    for r in $(ls -t "$OUT/crashes/$h" | grep -v '^slow-unit' | head -"$(( new > 0 ? new : 1 ))"); do
      echo "    reproducer: $OUT/crashes/$h/$r"
      [ "$(stat -c %s "$OUT/crashes/$h/$r")" -le 16384 ] &&
        echo "    $r in base64 (base64 -d > FILE): $(base64 -w0 "$OUT/crashes/$h/$r")"
    done
    echo "    log: $log; replay: $exe REPRODUCER"
  else
    echo "$line"
  fi
  REPORT+=("$line")
done
echo
echo "fuzz summary ($(date -u '+%Y-%m-%d %H:%M UTC'), ${SECS}s per harness, max_len $MAXLEN, rss ${RSS} MB):"
printf '  %s\n' "${REPORT[@]}"
exit $status

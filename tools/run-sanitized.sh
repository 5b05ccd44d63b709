#!/usr/bin/env bash
# The sanitizer stage of CI (after tools/run-tests.sh). One GUI-off build with clang-14 of the
# core, the CLI, every test program that tests/ defines and the fuzz harnesses, everything
# compiled with -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all and
# the harnesses' coverage instrumentation (-DMAXQ_BUILD_FUZZ=ON -DMAXQ_BUILD_GUI=OFF
# -DMAXQ_BUILD_BENCH=OFF, -O1 -gline-tables-only, build-san/). This build is also CI's
# "-DMAXQ_BUILD_GUI=OFF builds" check (tools/run-nogui.sh, a plain GCC GUI-off build, is kept for
# running by hand). Then
#   1. the whole non-GUI test suite under the sanitizers (ctest -LE fuzz),
#   2. the short fuzz run: every harness for MAXQ_FUZZ_CI_SECONDS (60 s), no crash allowed
#      (ctest -L fuzz), MAXQ_FUZZ_JOBS (2) harnesses at a time.
# Each stage's time is printed. docs/reliability.md has the measured figures.
#   tools/run-sanitized.sh          (MAXQ_SAN_BUILD_DIR, default build-san; MAXQ_JOBS)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${MAXQ_SAN_BUILD_DIR:-build-san}
JOBS=${MAXQ_JOBS:-$(nproc)}
FUZZ_JOBS=${MAXQ_FUZZ_JOBS:-2}
stage() { echo "run-sanitized: $1 took $(( $(date +%s) - $2 )) s"; }
t=$(date +%s)
if [ ! -f "$BUILD/build.ninja" ]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DMAXQ_BUILD_GUI=OFF -DMAXQ_BUILD_BENCH=OFF \
    -DMAXQ_BUILD_FUZZ=ON "${launcher[@]}"
fi
cmake --build "$BUILD" -j "$JOBS"
stage "GUI-off ASan+UBSan build" "$t"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
t=$(date +%s)
ctest --test-dir "$BUILD" -LE fuzz --output-on-failure -j "$JOBS" --timeout 1800
stage "non-GUI tests under ASan+UBSan" "$t"
t=$(date +%s)
ctest --test-dir "$BUILD" -L fuzz --output-on-failure -j "$FUZZ_JOBS"
stage "fuzz run ($(sed -n 's/^MAXQ_FUZZ_CI_SECONDS:STRING=//p' "$BUILD/CMakeCache.txt") s per harness, $FUZZ_JOBS at a time)" "$t"

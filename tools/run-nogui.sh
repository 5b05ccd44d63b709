#!/usr/bin/env bash
# The -DMAXQ_BUILD_GUI=OFF configuration (no Qt Widgets, no QCustomPlot: the engine core, the
# command line and the non-GUI tests) builds and passes its tests. CI runs it after the README's
# test command. Build folder: $MAXQ_NOGUI_BUILD_DIR (default build-nogui).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${MAXQ_NOGUI_BUILD_DIR:-build-nogui}
t=$(date +%s)
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAXQ_BUILD_GUI=OFF -DMAXQ_BUILD_BENCH=OFF
fi
cmake --build "$BUILD" -j "$(nproc)"
echo "run-nogui: GUI-off build took $(( $(date +%s) - t )) s"
t=$(date +%s)
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 900
echo "run-nogui: GUI-off tests took $(( $(date +%s) - t )) s"

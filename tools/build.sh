#!/usr/bin/env bash
# Configure and build MaxQ into build/ (Release, Ninja). Used by run-example.sh and run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${MAXQ_BUILD_DIR:-build}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAXQ_WERROR=ON
fi
cmake --build "$BUILD_DIR" -j "$(nproc)"

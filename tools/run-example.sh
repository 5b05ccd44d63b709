#!/usr/bin/env bash
# Set up a fresh Debian 12 machine (only what is missing), build, and run the main job on the
# bundled example: the batch datasets of both input files (nominal and engine 9 out), which write
# the systems files and the Matlab exports into data/examples/multi-engine-rlb/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
BUILD_DIR=${MAXQ_BUILD_DIR:-build}
EX=data/examples/multi-engine-rlb
for f in "$EX"/Multi-Eng-RLB.Inp "$EX"/Eng-Out-RLB.Inp; do
  if [ -f "$f" ]; then
    "$BUILD_DIR"/bin/maxq-cli batch "$f" --overwrite
  fi
done

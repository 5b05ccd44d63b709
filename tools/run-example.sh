#!/usr/bin/env bash
# Set up a fresh Debian 12 machine (only what is missing), build, and run the main job on the
# bundled example (data/examples/multi-engine-rlb): the batch datasets of both input files
# (nominal, then engine 9 out, which imports the nominal FCS), writing the systems files, the
# Matlab exports and the two 40 s simulations; then the stability report (analysis/). With a
# display (and not under CI) the workbench then opens on the project.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
BUILD_DIR=${MAXQ_BUILD_DIR:-build}
EX=data/examples/multi-engine-rlb
"$BUILD_DIR"/bin/maxq-cli batch "$EX"/Multi-Eng-RLB.Inp --overwrite
"$BUILD_DIR"/bin/maxq-cli batch "$EX"/Eng-Out-RLB.Inp --overwrite
QT_QPA_PLATFORM=${QT_QPA_PLATFORM:-offscreen} "$BUILD_DIR"/bin/maxq-cli analyze "$EX" --out "$EX"/analysis
cat "$EX"/analysis/report.md | sed -n '1,12p'
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ] && [ -x "$BUILD_DIR"/bin/maxq ]; then
  exec "$BUILD_DIR"/bin/maxq --project "$EX"
fi

#!/usr/bin/env bash
# Set up a fresh Debian 12 machine (only what is missing), build, and run the main job on the
# bundled example (data/examples/multi-engine-rlb): the batch datasets of both input files
# (nominal, then engine 9 out, which imports the nominal FCS), writing the systems files, the
# Matlab exports and the two 40 s simulations; then the stability report (analysis/) and the
# simulation figures (analysis/sim_fig13_1.png, sim_fig13_3.png), and the trim along the ascent
# (analysis/trim_trajectory.png). With a display (and not under
# CI) the workbench then opens on the project.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
BUILD_DIR=${MAXQ_BUILD_DIR:-build}
EX=data/examples/multi-engine-rlb
"$BUILD_DIR"/bin/maxq-cli batch "$EX"/Multi-Eng-RLB.Inp --overwrite
"$BUILD_DIR"/bin/maxq-cli batch "$EX"/Eng-Out-RLB.Inp --overwrite
QT_QPA_PLATFORM=${QT_QPA_PLATFORM:-offscreen} "$BUILD_DIR"/bin/maxq-cli analyze "$EX" --out "$EX"/analysis
# The Flixan example's simulation figures 13.1 (vehicle response) and 13.3 (gimbals, throttles): engine 9
# failing at 8 s with the nominal run overlaid, rendered offscreen next to the report (only when
# built with the GUI libraries, like the report's plots). The figures are the "Vehicle response"
# and "Controls" Figure lines of the SIMULATION dataset whose Output File is sim_engine_out.csv.
sim_figure() {  # sim_figure OUT.png PRESET
  QT_QPA_PLATFORM=${QT_QPA_PLATFORM:-offscreen} "$BUILD_DIR"/bin/maxq-cli plot --kind time \
    --csv "$EX"/sim_engine_out.csv --legend "engine 9 out" \
    --overlay-csv "$EX"/sim_nominal.csv --overlay-legend "nominal" --preset "$2" \
    --title "Engine 9 out at 8 s vs nominal: 30 ft/s wind shear, attitude command (-2, 2, 2) deg" \
    --width 1000 --height 1000 --out "$1"
}
if grep -q '^MAXQ_BUILD_GUI:BOOL=ON' "$BUILD_DIR"/CMakeCache.txt; then
  sim_figure "$EX"/analysis/sim_fig13_1.png vehicle
  sim_figure "$EX"/analysis/sim_fig13_3.png controls
  # The trim along the ascent (TRIM dataset of the nominal file, CSV written by its batch).
  QT_QPA_PLATFORM=${QT_QPA_PLATFORM:-offscreen} "$BUILD_DIR"/bin/maxq-cli plot --kind time \
    --csv "$EX"/trim_nominal.csv --legend "nominal trim" \
    --panel "Pitch gimbal trim|deg|dp_1,dp_2,dp_4,dp_7" \
    --panel "Authority ratio (> 1: controllable)|ratio|ratio_roll,ratio_pitch,ratio_yaw" \
    --title "Trim along the ascent, 60-84 s" --width 900 --height 700 --out "$EX"/analysis/trim_trajectory.png
fi
"$BUILD_DIR"/bin/maxq-cli trim "$EX"/Eng-Out-RLB.Inp --dataset "Trim at Max-Q, Engine-9 Out" | sed -n '1,2p'

cat "$EX"/analysis/report.md | sed -n '1,12p'
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ] && [ -x "$BUILD_DIR"/bin/maxq ]; then
  exec "$BUILD_DIR"/bin/maxq --project "$EX"
fi

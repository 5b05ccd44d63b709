#!/usr/bin/env bash
# Screenshots of the workbench under Xvfb into docs/screenshots/*.png (see docs/gui.md).
#   tools/screenshots.sh [BUILD_DIR]        (default build/; needs the `maxq` and `maxq-cli` targets)
# The scenes show the bundled example (data/examples/multi-engine-rlb), copied to a scratch folder
# and built there by `maxq-cli batch` (nominal first: the engine-out file imports its fcs.m and
# closedloop_sim.m): the main window, the file selection dialog, the pitch Nichols chart of
# "Open-Loop System" with "Open-Loop System, Engine-9 Out" overlaid, and the engine-9 failure
# simulation (the Time Simulation flow on the SIMULATION dataset, its "Controls" figure) overlaid on
# the nominal one.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-${MAXQ_BUILD_DIR:-build}}
APP=$(realpath -m "$BUILD_DIR/bin/maxq")
CLI=$(realpath -m "${MAXQ_CLI:-$BUILD_DIR/bin/maxq-cli}")  # MAXQ_CLI: another build's maxq-cli
OUT=docs/screenshots
mkdir -p "$OUT"
[ -x "$APP" ] || { echo "screenshots: $APP not built" >&2; exit 1; }
[ -x "$CLI" ] || { echo "screenshots: $CLI not built" >&2; exit 1; }

EX=$(mktemp -d)
trap 'rm -rf "$EX"' EXIT
cp data/examples/multi-engine-rlb/*.Inp "$EX/"
(cd "$EX" && "$CLI" batch Multi-Eng-RLB.Inp --overwrite >/dev/null &&
  "$CLI" batch Eng-Out-RLB.Inp --overwrite >/dev/null) ||
  { echo "screenshots: the example batch runs failed" >&2; exit 1; }

shot() {  # shot NAME OUTFILE SETTLE_SECONDS ARGS...   (SETTLE: time for the scene's core run)
  local name=$1 out=$2 settle=$3
  shift 3
  env -u QT_QPA_PLATFORM xvfb-run -a -s "-screen 0 1280x800x24" bash -c '
    "$0" "$@" --quit-after '"$(( (settle + 8) * 1000 ))"' & app=$!
    for i in $(seq 1 100); do xwininfo -root -tree 2>/dev/null | grep -q "\"MaxQ" && break; sleep 0.1; done
    sleep '"$settle"'
    import -window root "'"$out"'"
    wait $app || true' "$APP" --scene "$name" "$@"
  echo "screenshots: $out"
}

NOMINAL=(--project "$EX" --inp Multi-Eng-RLB.Inp)
shot main "$OUT/main_window.png" 4 "${NOMINAL[@]}"
shot dialog "$OUT/select_files_dialog.png" 4 "${NOMINAL[@]}"
shot nichols "$OUT/nichols_pane.png" ${NICHOLS_SETTLE:-20} "${NOMINAL[@]}" --system "Open-Loop System" \
  --overlay Eng-Out-RLB.Qdr --overlay-system "Open-Loop System, Engine-9 Out" --axis 1
shot simulation "$OUT/simulation_pane.png" ${SIM_SETTLE:-30} --project "$EX" --inp Eng-Out-RLB.Inp \
  --dataset "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg" \
  --compare-inp Multi-Eng-RLB.Inp --compare-dataset "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg" \
  --figure Controls

#!/usr/bin/env bash
# Screenshots of the workbench under Xvfb into docs/screenshots/*.png (see docs/gui.md).
#   tools/screenshots.sh [BUILD_DIR]        (default build/; needs the `maxq` target built)
# Uses the bundled example when its systems file has the open-loop and closed-loop systems;
# until then a small demo project (three loops k/(s(s+1)(s+2)) and the 2nd-order actuator of
# docs/file-formats/transfer-functions.md), built by the core's own batch run, stands in.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-${MAXQ_BUILD_DIR:-build}}
APP="$BUILD_DIR/bin/maxq"
OUT=docs/screenshots
mkdir -p "$OUT"
[ -x "$APP" ] || { echo "screenshots: $APP not built" >&2; exit 1; }

DEMO=$(mktemp -d)
trap 'rm -rf "$DEMO"' EXIT
cat > "$DEMO/Demo.Inp" <<'INP'
BATCH MODE INSTRUCTIONS ......
Demo models
Transfer Functions : Open-Loop Demo (Roll, Pitch, Yaw)
Transfer Functions : Actuator 2nd Order
-----------------------------------------------------------------------
SYSTEM OF TRANSFER FUNCTIONS ......
Open-Loop Demo (Roll, Pitch, Yaw)
! three decoupled loops, physically closed with u = +y: L_i = k_i / (s (s+1) (s+2))
Continuous
TF 1 : Roll
  Numerator   : -2.0
  Denominator : 1.0  3.0  2.0  0.0
TF 2 : Pitch
  Numerator   : -1.0
  Denominator : 1.0  3.0  2.0  0.0
TF 3 : Yaw
  Numerator   : -3.0
  Denominator : 1.0  3.0  2.0  0.0
Input 1 -> TF 1 {Roll}, Gain : 1.0
Input 2 -> TF 2 {Pitch}, Gain : 1.0
Input 3 -> TF 3 {Yaw}, Gain : 1.0
TF 1 {Roll} -> Output 1, Gain : 1.0
TF 2 {Pitch} -> Output 2, Gain : 1.0
TF 3 {Yaw} -> Output 3, Gain : 1.0
Input 1 Name : DP_tvc (rad/sec^2)
Input 2 Name : DQ_tvc (rad/sec^2)
Input 3 Name : DR_tvc (rad/sec^2)
Output 1 Name : Roll FCS Demand (rad/sec^2)
Output 2 Name : Pitch FCS Demand (rad/sec^2)
Output 3 Name : Yaw FCS Demand (rad/sec^2)
-----------------------------------------------------------------------
SYSTEM OF TRANSFER FUNCTIONS ......
Actuator 2nd Order
! 3.5 Hz second-order gimbal actuator: deflection and gimbal acceleration outputs
Continuous
TF 1 : Position
  Numerator   : 483.6
  Denominator : 1.0  30.8  483.6
TF 2 : Accel
  Numerator   : 483.6  0.0  0.0
  Denominator : 1.0  30.8  483.6
Input 1 -> TF 1 {Position}, Gain : 1.0
Input 1 -> TF 2 {Accel}, Gain : 1.0
TF 1 {Position} -> Output 1, Gain : 1.0
TF 2 {Accel} -> Output 2, Gain : 1.0
Input 1 Name : Deflection Command (rad)
Output 1 Name : Gimbal Deflection (rad)
Output 2 Name : Gimbal Acceleration (rad/sec^2)
-----------------------------------------------------------------------
INP

shot() {  # shot NAME OUTFILE ARGS...
  local name=$1 out=$2
  shift 2
  env -u QT_QPA_PLATFORM xvfb-run -a -s "-screen 0 1280x800x24" bash -c '
    "$0" "$@" --quit-after 9000 & app=$!
    for i in $(seq 1 100); do xwininfo -root -tree 2>/dev/null | grep -q "\"MaxQ" && break; sleep 0.1; done
    sleep 4
    import -window root "'"$out"'"
    wait $app || true' "$APP" --scene "$name" "$@"
  echo "screenshots: $out"
}

shot main "$OUT/main_window.png" --project "$DEMO" --run-batch
shot dialog "$OUT/select_files_dialog.png" --project "$DEMO"
shot nichols "$OUT/nichols_pane.png" --project "$DEMO" --system "Open-Loop Demo (Roll, Pitch, Yaw)"
shot simulation "$OUT/simulation_pane.png" --project "$DEMO" --system "Actuator 2nd Order"

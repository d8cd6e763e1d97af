#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A cut plane of any orientation, under Xvfb with real input (xdotool), on the 128^3 phantom with
# one seed at its centre cutting away the front: (1) the Matte panel's "plane" combo fixes the
# plane and its "axial" button turns its normal to S (0, 0, 1 in this RAS-ordered volume); (2) a
# drag of the picker's yellow handle (the widget "cut plane normal") by (+70, +45) px tilts the
# normal by more than 20 degrees, and the plane stays fixed in the patient when the camera turns
# (the saved normal does not follow the view); (3) the live image of each state equals
# `seedlings-cli render` of the session saved there, bit for bit. Exit 77 (skipped) without Xvfb,
# xdotool or ImageMagick. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_pid=""
gui_cleanup_extra() { [ -n "$gui_pid" ] && kill "$gui_pid" 2>/dev/null || true; }
. "$(dirname "$0")/gui_xvfb.sh" xdotool compare
python=/usr/bin/python3; [ -x "$python" ] || python=python3
"$SEEDLINGS_CLI" session "$SRC/assets/sessions/phantom.json" --set /camera/width=160 --set /camera/height=160 \
  --set '/seeds=[{"positionVoxel":[64,64,64],"mn":1,"mx":1,"radiusMm":10,"cut":"keepBehind"}]' -o "$tmp/s.json" >/dev/null
w=$((60 * ${GUI_TIME_SCALE:-1}))
cat > "$tmp/script.txt" <<SCRIPT
wait-idle $w
wait-frames 3
print-status
wait-file fixed.flag $w
wait-idle $w
wait-frames 3
save-session axial.json
save-live-image axial.png
wait-file dragged.flag $w
wait-idle $w
wait-frames 3
save-session dragged.json
save-live-image dragged.png
set /camera/azimuthDeg 60
wait-idle $w
wait-frames 3
save-session turned.json
save-live-image turned.png
quit
SCRIPT
(cd "$tmp" && exec timeout $((150 * ${GUI_TIME_SCALE:-1})) "$SEEDLINGS" s.json --script script.txt \
   --dump-widgets widgets.json > status.json) &
gui_pid=$!
centre() { echo "$1" | awk -v X="$X" -v Y="$Y" '{ printf "%d %d\n", X + ($1 + $3) / 2, Y + ($2 + $4) / 2 }'; }
click() {  # LABEL: a left click on the item's centre
  read -r cx cy <<< "$(centre "$(gui_rect "$1")")"
  xdotool mousemove "$cx" "$cy" sleep 0.25 mousedown 1 sleep 0.15 mouseup 1 sleep 0.3
}
# Clicks only once the first image is up: until then the panels may still move.
for _ in $(seq 1 $((600 * ${GUI_TIME_SCALE:-1}))); do
  [ "$(grep -c '^{' "$tmp/status.json" 2>/dev/null || true)" -ge 1 ] && break
  kill -0 "$gui_pid" 2>/dev/null || { echo "FAIL: the workbench exited early"; exit 1; }
  sleep 0.1
done
window=$(xdotool search --sync --name '^Seedlings' | head -1)
eval "$(xdotool getwindowgeometry --shell "$window")"  # X, Y: the window's origin on the screen
xdotool windowfocus "$window" 2>/dev/null || true
# (1) The plane combo: "fixed in the patient", then the axial button.
click "plane"
click "fixed in the patient"
click "axial"
sleep 0.5
touch "$tmp/fixed.flag"
for _ in $(seq 1 600); do [ -f "$tmp/axial.png" ] && break; sleep 0.1; done
sleep 0.5
# (2) Drag the handle by (+70, +45) px in steps (ImGui reads the mouse once a frame).
read -r hx hy <<< "$(centre "$(gui_rect "cut plane normal")")"
xdotool mousemove "$hx" "$hy" sleep 0.3 mousedown 1 sleep 0.2
for k in 1 2 3 4 5 6 7; do xdotool mousemove $((hx + 10 * k)) $((hy + 45 * k / 7)) sleep 0.12; done
xdotool sleep 0.2 mouseup 1 sleep 0.2 mousemove $((X + 5)) $((Y + 5))
touch "$tmp/dragged.flag"
wait "$gui_pid" || { echo "FAIL: the workbench exited with $?"; cat "$tmp/status.json"; exit 1; }
gui_pid=""

fail=0
"$python" - "$tmp" <<'PY' || fail=1
import json, math, os, sys
d = sys.argv[1]
load = lambda n: json.load(open(os.path.join(d, n)))["seeds"][0]
axial, dragged, turned = load("axial.json"), load("dragged.json"), load("turned.json")
n = lambda s: s.get("cutNormalMm", [0, 0, 0])
unit = lambda v: [c / math.sqrt(sum(x * x for x in v)) for c in v]
angle = math.degrees(math.acos(max(-1.0, min(1.0, sum(a * b for a, b in zip(unit(n(axial)), unit(n(dragged))))))))
print(f"axial normal {n(axial)}, dragged {n(dragged)} ({angle:.1f} deg), after the turn {n(turned)}")
checks = [
    ("the axial button gives the S normal (0, 0, 1)", all(abs(a - b) < 1e-4 for a, b in zip(n(axial), [0, 0, 1]))),
    ("the cut stays on (keepBehind)", axial["cut"] == dragged["cut"] == "keepBehind"),
    ("dragging the handle tilted the plane by more than 20 degrees", angle > 20),
    ("the saved normal is a unit vector", abs(math.sqrt(sum(c * c for c in n(dragged))) - 1) < 1e-3),
    ("turning the camera keeps the plane in the patient", all(abs(a - b) < 1e-5 for a, b in zip(n(turned), n(dragged)))),
]
for what, ok in checks:
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
for state in axial dragged turned; do
  "$SEEDLINGS_CLI" render "$tmp/$state.json" -o "$tmp/${state}_cli.png" >/dev/null 2>&1 \
    || { echo "FAIL: seedlings-cli render $state.json failed"; fail=1; continue; }
  ae=$(compare -metric AE "$tmp/$state.png" "$tmp/${state}_cli.png" null: 2>&1 | awk '{print $1}' || true)
  echo "$state: $ae pixels of the live image differ from seedlings-cli render"
  [ "$ae" = "0" ] || { echo "FAIL: the saved session ($state) does not render the live image"; fail=1; }
done
ch=$(compare -metric AE "$tmp/axial.png" "$tmp/dragged.png" null: 2>&1 | awk '{print $1}' || true)
echo "pixels changed by the drag: $ch"
[ "${ch%.*}" -ge 100 ] 2>/dev/null || { echo "FAIL: the tilted plane cut the same image"; fail=1; }
[ "$fail" = 0 ] && echo "gui cut plane test passed"
exit "$fail"

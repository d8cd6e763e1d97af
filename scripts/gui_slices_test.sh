#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The slice views under Xvfb with real input (xdotool) on the 128^3 phantom (RAS voxel order):
# (1) the window/level starts at the 1-99% percentiles; a right-drag on the axial view by
# (+80, -40) px widens the window by 80 and lowers the level by 40 times range/400, and the
# picker's slice re-colours with it; (2) a left click on axial pixel (30, 90) plants the seed at
# voxel (97, 37, k) (radiological: x = 127 - i, y = 127 - j), makes it seedling 0's seed and moves
# the crosshair there, so the coronal and sagittal views follow (j 37, i 97); (3) three wheel
# notches up on the axial view move it 3 slices toward S, two down on the sagittal view 2 toward
# L; (4) a click on coronal pixel (50, 40) moves the same seed to (77, 37, 87). The views are
# found in the widget dump (--dump-widgets), the values read from print-status and the saved
# sessions. Exit 77 (skipped) without Xvfb, xdotool or ImageMagick. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_pid=""
gui_cleanup_extra() { [ -n "$gui_pid" ] && kill "$gui_pid" 2>/dev/null || true; }
. "$(dirname "$0")/gui_xvfb.sh" xdotool compare convert
python=/usr/bin/python3; [ -x "$python" ] || python=python3
"$SEEDLINGS_CLI" session "$SRC/assets/sessions/phantom.json" --set /camera/width=192 --set /camera/height=192 \
  -o "$tmp/s.json" >/dev/null
w=$((60 * ${GUI_TIME_SCALE:-1}))
cat > "$tmp/script.txt" <<SCRIPT
wait-idle $w
wait-frames 3
print-status
screenshot before.png
wait-file dragged.flag $w
wait-frames 5
print-status
screenshot after.png
wait-file clicked.flag $w
wait-frames 5
print-status
save-session clicked.json
wait-file wheeled.flag $w
wait-frames 5
print-status
wait-file moved.flag $w
wait-frames 5
print-status
save-session moved.json
wait-file zoomed.flag $w
wait-frames 5
print-status
save-session zoomed.json
wait-file panned.flag $w
wait-frames 5
print-status
save-session panned.json
wait-file undone.flag $w
wait-frames 5
print-status
save-session undone.json
quit
SCRIPT
(cd "$tmp" && exec timeout $((150 * ${GUI_TIME_SCALE:-1})) "$SEEDLINGS" s.json --script script.txt \
   --dump-widgets widgets.json > status.json) &
gui_pid=$!
lines() { grep -c '^{' "$tmp/status.json" 2>/dev/null || true; }
wait_lines() {  # N: until print-status wrote N lines
  for _ in $(seq 1 $((600 * ${GUI_TIME_SCALE:-1}))); do
    [ "$(lines)" -ge "$1" ] 2>/dev/null && return 0
    kill -0 "$gui_pid" 2>/dev/null || { echo "FAIL: the workbench exited early"; cat "$tmp/status.json"; exit 1; }
    sleep 0.1
  done
  echo "FAIL: print-status $1 never came"; exit 1
}
at() {  # X0 Y0 X1 Y1 W H PX PY: screen position of pixel (PX, PY)'s centre of a W x H view image
  awk -v x0="$1" -v y0="$2" -v x1="$3" -v y1="$4" -v w="$5" -v h="$6" -v px="$7" -v py="$8" -v X="$X" -v Y="$Y" \
    'BEGIN { printf "%d %d\n", X + x0 + (px + 0.5) / w * (x1 - x0), Y + y0 + (py + 0.5) / h * (y1 - y0) }'
}
wait_lines 1
window=$(xdotool search --sync --name '^Seedlings' | head -1)
eval "$(xdotool getwindowgeometry --shell "$window")"  # X, Y: the window's origin on the screen
xdotool windowfocus "$window" 2>/dev/null || true
read -r ax0 ay0 ax1 ay1 <<< "$(gui_rect "axial view")"
# (1) Right-drag from the axial view's centre by (+80, -40), in steps.
read -r cx cy <<< "$(at "$ax0" "$ay0" "$ax1" "$ay1" 128 128 64 64)"
xdotool mousemove "$cx" "$cy" sleep 0.2 mousedown 3 sleep 0.2 \
  mousemove $((cx + 20)) $((cy - 10)) sleep 0.1 mousemove $((cx + 40)) $((cy - 20)) sleep 0.1 \
  mousemove $((cx + 60)) $((cy - 30)) sleep 0.1 mousemove $((cx + 80)) $((cy - 40)) sleep 0.2 mouseup 3 sleep 0.1 \
  mousemove $((X + 5)) $((Y + 5))
touch "$tmp/dragged.flag"
wait_lines 2
# (2) A left click on axial pixel (30, 90).
read -r mx my <<< "$(at "$ax0" "$ay0" "$ax1" "$ay1" 128 128 30 90)"
xdotool mousemove "$mx" "$my" sleep 0.2 mousedown 1 sleep 0.15 mouseup 1 sleep 0.1
touch "$tmp/clicked.flag"
wait_lines 3
# (3) Wheel: three notches up on the axial view, two down on the sagittal view.
xdotool mousemove "$cx" "$cy" sleep 0.2 click 4 sleep 0.15 click 4 sleep 0.15 click 4 sleep 0.15
read -r sx0 sy0 sx1 sy1 <<< "$(gui_rect "sagittal view")"
read -r qx qy <<< "$(at "$sx0" "$sy0" "$sx1" "$sy1" 128 128 64 64)"
xdotool mousemove "$qx" "$qy" sleep 0.2 click 5 sleep 0.15 click 5 sleep 0.15 mousemove $((X + 5)) $((Y + 5))
touch "$tmp/wheeled.flag"
wait_lines 4
# (4) A left click on coronal pixel (50, 40): the same seed moves.
read -r kx0 ky0 kx1 ky1 <<< "$(gui_rect "coronal view")"
read -r mx my <<< "$(at "$kx0" "$ky0" "$kx1" "$ky1" 128 128 50 40)"
xdotool mousemove "$mx" "$my" sleep 0.2 mousedown 1 sleep 0.15 mouseup 1 sleep 0.1
touch "$tmp/moved.flag"
wait_lines 5
# (5) Ctrl+wheel: three notches up at the axial view's centre zoom 1.25^3 about it; then a click
# at the screen point of (2)'s pixel (30, 90) lands where the zoom put it.
xdotool mousemove "$cx" "$cy" sleep 0.2 keydown ctrl sleep 0.15 click 4 sleep 0.15 click 4 sleep 0.15 click 4 \
  sleep 0.2 keyup ctrl sleep 0.3
read -r mx my <<< "$(at "$ax0" "$ay0" "$ax1" "$ay1" 128 128 30 90)"
xdotool mousemove "$mx" "$my" sleep 0.2 mousedown 1 sleep 0.15 mouseup 1 sleep 0.1
echo "$((mx - X)) $((my - Y)) $ax0 $ay0 $ax1 $ay1" > "$tmp/zoom_click.txt"
touch "$tmp/zoomed.flag"
wait_lines 6
# (6) A middle-drag by (-40, +24) px pans: the image follows the mouse.
xdotool mousemove "$cx" "$cy" sleep 0.2 mousedown 2 sleep 0.2 mousemove $((cx - 20)) $((cy + 12)) sleep 0.12 \
  mousemove $((cx - 40)) $((cy + 24)) sleep 0.2 mouseup 2 sleep 0.2
touch "$tmp/panned.flag"
wait_lines 7
# (7) Another window/level drag on the sagittal view, then Ctrl+Z: one undo step brings back the
# window saved in (6) (the session's sliceWindow), on the views too.
xdotool mousemove "$qx" "$qy" sleep 0.2 mousedown 3 sleep 0.2 mousemove $((qx + 30)) $((qy + 30)) sleep 0.12 \
  mousemove $((qx + 60)) $((qy + 50)) sleep 0.2 mouseup 3 sleep 0.4 mousemove $((X + 5)) $((Y + 5)) sleep 0.2 \
  key ctrl+z sleep 0.4
touch "$tmp/undone.flag"
wait "$gui_pid" || { echo "FAIL: the workbench exited with $?"; cat "$tmp/status.json"; exit 1; }
gui_pid=""
cat "$tmp/status.json"

fail=0
"$python" - "$tmp" <<'PY' || fail=1
import json, os, sys
d = sys.argv[1]
st = [json.loads(l)["slices"] for l in open(os.path.join(d, "status.json")) if l.startswith("{")]
load = lambda n: json.load(open(os.path.join(d, n)))
clicked, moved = load("clicked.json"), load("moved.json")
a, b = st[0], st[1]
per_px = a["valueRange"] / 400.0
dw, dl = b["window"] - a["window"], b["level"] - a["level"]
print(f"window {a['window']:.1f} -> {b['window']:.1f} (delta {dw / per_px:.1f} px), "
      f"level {a['level']:.1f} -> {b['level']:.1f} (delta {dl / per_px:.1f} px)")
seed = lambda s: [round(c, 3) for c in s["seeds"][0]["positionVoxel"]]
checks = [
    ("the window starts at the 1-99% percentiles (narrower than the range)", 0 < a["window"] < a["valueRange"]),
    ("the crosshair starts at the centre voxel", a["crosshair"] == [64, 64, 64]),
    ("the right-drag widened the window by 80 px (+-3)", abs(dw / per_px - 80) <= 3),
    ("the right-drag lowered the level by 40 px (+-3)", abs(dl / per_px + 40) <= 3),
    ("the click planted one seed at voxel (97, 37, 64)", len(clicked["seeds"]) == 1 and seed(clicked) == [97, 37, 64]),
    ("it is seedling 0's seed", clicked["seedlings"][0]["growth"]["seedVoxel"] == [97, 37, 64]),
    ("the crosshair followed the click", st[2]["crosshair"] == [97, 37, 64]),
    ("the coronal and sagittal views follow it", (st[2]["coronal"], st[2]["sagittal"], st[2]["axial"]) == (37, 97, 64)),
    ("three notches up moved the axial view to k 67", st[3]["axial"] == 67 and st[3]["crosshair"][2] == 67),
    ("two notches down moved the sagittal view to i 95", st[3]["sagittal"] == 95 and st[3]["crosshair"][0] == 95),
    ("the coronal click moved the same seed to (77, 37, 87)", len(moved["seeds"]) == 1 and seed(moved) == [77, 37, 87]),
    ("and the seedling's seed with it", moved["seedlings"][0]["growth"]["seedVoxel"] == [77, 37, 87]),
]
# (5) The zoomed click: texture coordinate u = centre - 0.5/zoom + fraction/zoom, voxel i = 127 - px
# (radiological), j = 127 - py, k the axial slice (87 after (4)).
zoomed, panned, undone = load("zoomed.json"), load("panned.json"), load("undone.json")
mx, my, x0, y0, x1, y1 = (float(v) for v in open(os.path.join(d, "zoom_click.txt")).read().split())
z, (ux, uy) = st[5]["axialZoom"], st[5]["axialCentre"]
px = int((ux - 0.5 / z + (mx - x0) / (x1 - x0) / z) * 128)
py = int((uy - 0.5 / z + (my - y0) / (y1 - y0) / z) * 128)
want = [127 - px, 127 - py, 87]
got = seed(zoomed)
print(f"zoom {z:.4f} centre ({ux:.4f}, {uy:.4f}): click -> voxel {got}, expected {want} (+-1)")
pan = st[6]["axialCentre"]
dux, duy = pan[0] - ux, pan[1] - uy
print(f"pan: centre moved by ({dux:.4f}, {duy:.4f}), expected ({40 / (x1 - x0) / z:.4f}, {-24 / (y1 - y0) / z:.4f})")
sw = lambda s: s.get("sliceWindow")
checks += [
    ("the right-drag put the window/level into the session (sliceWindow)",
     sw(clicked) is not None and abs(sw(clicked)["window"] - b["window"]) < 1e-6),
    ("three ctrl+wheel notches zoom 1.25^3", abs(z - 1.953125) < 1e-4),
    ("the zoomed click lands on the voxel under the mouse", all(abs(a - b) <= 1 for a, b in zip(got, want))),
    ("the middle-drag pans the image with the mouse",
     abs(dux - 40 / (x1 - x0) / z) < 0.01 and abs(duy + 24 / (y1 - y0) / z) < 0.01),
    ("the session holds the window/level shown",
     abs(sw(panned)["window"] - st[6]["window"]) < 1e-6 and abs(sw(panned)["level"] - st[6]["level"]) < 1e-6),
    ("one ctrl+z undoes the second window/level drag", sw(undone) == sw(panned)),
    ("and the views show it again", abs(st[7]["window"] - sw(panned)["window"]) < 1e-6),
]
for what, ok in checks:
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
# The picker's slice takes the same window/level: its view changed with the drag.
read -r px0 py0 px1 py1 <<< "$("$python" - "$tmp/widgets.json" <<'PY'
import json, sys
w = [w for w in json.load(open(sys.argv[1]))["windows"] if w["name"].startswith("Seedlings/picker")][0]["rect"]
print(int(w[0]), int(w[1] + 30), int(w[2]), int(w[3]))  # below the picker's control row
PY
)"
crop="$((px1 - px0))x$((py1 - py0))+$px0+$py0"
convert "$tmp/before.png" -crop "$crop" +repage "$tmp/picker_before.png"
convert "$tmp/after.png" -crop "$crop" +repage "$tmp/picker_after.png"
changed=$(compare -metric AE -fuzz 3% "$tmp/picker_before.png" "$tmp/picker_after.png" null: 2>&1 | awk '{print $1}' || true)
echo "picker pixels changed by the window/level drag: $changed"
[ "${changed%.*}" -ge 500 ] 2>/dev/null || { echo "FAIL: the picker's slice did not take the window/level"; fail=1; }
[ "$fail" = 0 ] && echo "gui slices test passed"
exit "$fail"

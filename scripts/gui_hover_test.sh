#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The live image's hover readout under Xvfb with the real mouse (xdotool), on the analytic sphere
# (a signed distance in mm, radius 20, opaque inside): over the image's centre the readout names
# the pixel under the mouse, a voxel on the sphere's surface (20 mm from its centre, +-1.5), the
# value there (the distance, within [-1.5, 1.5]), an accumulated opacity near 1, a depth in front
# of the centre, and the RAS position the volume's affine (`seedlings-cli info --json`) gives for
# that voxel; over a corner of the image, where rays miss the sphere, there is no readout. Exit 77
# (skipped) without Xvfb or xdotool. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_pid=""
gui_cleanup_extra() { [ -n "$gui_pid" ] && kill "$gui_pid" 2>/dev/null || true; }
. "$(dirname "$0")/gui_xvfb.sh" xdotool
python=/usr/bin/python3; [ -x "$python" ] || python=python3
"$SEEDLINGS_CLI" session sphere --set /camera/width=128 --set /camera/height=128 -o "$tmp/s.json" >/dev/null
"$SEEDLINGS_CLI" info sphere --json > "$tmp/info.json"
w=$((60 * ${GUI_TIME_SCALE:-1}))
cat > "$tmp/script.txt" <<SCRIPT
wait-idle $w
wait-file centre.flag $w
wait-frames 4
print-status
wait-file corner.flag $w
wait-frames 4
print-status
quit
SCRIPT
(cd "$tmp" && exec timeout $((120 * ${GUI_TIME_SCALE:-1})) "$SEEDLINGS" s.json --script script.txt \
   --dump-widgets widgets.json > status.json) &
gui_pid=$!
window=$(xdotool search --sync --name '^Seedlings' | head -1)
eval "$(xdotool getwindowgeometry --shell "$window")"  # X, Y: the window's origin on the screen
read -r x0 y0 x1 y1 <<< "$(gui_rect "live image")"
at() { awk -v a="$1" -v b="$2" -v x0="$x0" -v y0="$y0" -v x1="$x1" -v y1="$y1" -v X="$X" -v Y="$Y" \
  'BEGIN { printf "%d %d\n", X + x0 + a * (x1 - x0), Y + y0 + b * (y1 - y0) }'; }
read -r cx cy <<< "$(at 0.5 0.5)"
xdotool mousemove "$cx" "$cy" sleep 0.3 mousemove $((cx + 1)) "$cy" sleep 0.3
touch "$tmp/centre.flag"
for _ in $(seq 1 $((300 * ${GUI_TIME_SCALE:-1}))); do [ "$(grep -c '^{' "$tmp/status.json" || true)" -ge 1 ] && break; sleep 0.1; done
read -r kx ky <<< "$(at 0.03 0.03)"
xdotool mousemove "$kx" "$ky" sleep 0.3 mousemove $((kx + 1)) "$ky" sleep 0.3
touch "$tmp/corner.flag"
wait "$gui_pid" || { echo "FAIL: the workbench exited with $?"; cat "$tmp/status.json"; exit 1; }
gui_pid=""
"$python" - "$tmp" "$x0" "$x1" "$cx" "$X" <<'PY'
import json, math, os, sys
d, x0, x1, cx, X = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
st = [json.loads(l) for l in open(os.path.join(d, "status.json")) if l.startswith("{")]
info = json.load(open(os.path.join(d, "info.json")))
A = info["affine_ras"]
h = st[0].get("hover")
print("centre:", h)
print("corner:", st[1].get("hover"))
checks = [("a readout over the sphere", h is not None)]
if h:
    dims = info["dims"]
    centre = [(n - 1) / 2 for n in dims]  # the analytic scenes: 1 mm voxels, the centre of the box
    r = math.dist(h["voxel"], centre)
    ras = [sum(A[i][j] * h["voxel"][j] for j in range(3)) + A[i][3] for i in range(3)]
    px = (cx + 1 - X - x0) / (x1 - x0) * 128
    checks += [
        ("the pixel is the one under the mouse (+-1)", abs(h["pixel"][0] - px) <= 1.01 and abs(h["pixel"][1] - 64) <= 2),
        (f"the voxel lies on the surface, {r:.2f} mm from the centre (20 +-1.5)", abs(r - 20) <= 1.5),
        ("the value is the distance there, within [-1.5, 1.5]", -1.5 <= h["value"] <= 1.5),
        ("the ray's accumulated opacity is about 1 (opaque inside)", h["opacity"] > 0.99),
        ("the depth is positive", h["depthMm"] > 0),
        ("RAS is the affine of the voxel (1e-3 mm)", all(abs(a - b) < 1e-3 for a, b in zip(ras, h["ras"]))),
        ("the seedling membership is said", h["seedlings"] == "in no seedling"),
    ]
checks.append(("no readout over a corner, where rays miss", st[1].get("hover") is None))
for what, ok in checks:
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
echo "gui hover test passed"

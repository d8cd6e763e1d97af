#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The frame slider of a 4-D dataset under Xvfb, with real input (xdotool): a 3-frame NIfTI-2
# whose frame f holds f + 1 inside a box that shrinks with f is opened at frame 0; a drag of the slider past its
# right end re-reads frame 2, then the script's "frame mip" the time MIP. Each state's saved session must
# name its frame and its image must equal `seedlings-cli render` of that session.
# Exit 77 (skipped) without Xvfb, xdotool, compare or nibabel. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_pid=""
gui_cleanup_extra() { [ -n "$gui_pid" ] && kill "$gui_pid" 2>/dev/null || true; }
. "$(dirname "$0")/gui_xvfb.sh" xdotool compare
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$py" -c 'import nibabel' 2>/dev/null || { echo "python3-nibabel missing: skipped"; exit 77; }
"$py" - "$tmp/bold.nii" <<'PY'
import sys, numpy as np, nibabel as nib
data = np.zeros((24, 20, 16, 3), np.float32)
for f in range(3):  # frame f: f + 1 inside a box that shrinks from the left frame by frame
    data[4 + 4 * f:20, 5:15, 4:12, f] = f + 1
img = nib.Nifti2Image(data, np.diag([2.0, 2.0, 2.0, 1.0]))
img.header.set_xyzt_units("mm", "sec")
nib.save(img, sys.argv[1])
PY
"$SEEDLINGS_CLI" session "$tmp/bold.nii" --set /camera/width=160 --set /camera/height=160 -o "$tmp/s.json" >/dev/null
cat > "$tmp/script.txt" <<'SCRIPT'
wait-idle 120
print-status
save-live-image first.png
wait-file pressed.flag 120
wait-frames 5
wait-open
wait-idle 120
print-status
save-session slider.json
save-live-image slider.png
frame mip
wait-open
wait-idle 120
print-status
save-session mip.json
save-live-image mip.png
quit
SCRIPT
(cd "$tmp" && timeout 200 "$SEEDLINGS" s.json --script script.txt --window-width 1200 --window-height 800 \
   --dump-widgets every_third_frame.json \
   > status.json) &
gui_pid=$!
# The slider's rectangle from the widget dump (--dump-widgets: every third frame).
pos=""
for _ in $(seq 1 600); do
  pos=$("$py" - "$tmp/every_third_frame.json" 2>/dev/null <<'PY' || true
import json, sys
items = json.load(open(sys.argv[1]))["items"]
slider = [i for i in items if i["label"] == "frame"]
if slider:
    r = slider[0]["rect"]
    print(int(r[0] + 5), int((r[1] + r[3]) / 2), int(r[2] + 300))  # its left end, past its right end
PY
)
  [ -n "$pos" ] && break
  sleep 0.2
done
[ -n "$pos" ] || { echo "FAIL: no frame slider in the widget dump"; exit 1; }
read -r x y x_end <<< "$pos"
window=$(xdotool search --sync --name '^Seedlings' | head -1)
eval "$(xdotool getwindowgeometry --shell "$window")"  # X, Y: the window's origin on the screen
# A drag from the slider's left end to past its right end: the last frame, read on release.
xdotool windowfocus "$window" mousemove $((X + x)) $((Y + y)) sleep 0.1 mousedown 1 sleep 0.1 \
  mousemove $((X + (x + x_end) / 2)) $((Y + y)) sleep 0.1 mousemove $((X + x_end)) $((Y + y)) sleep 0.2 mouseup 1
touch "$tmp/pressed.flag"
wait "$gui_pid"
gui_pid=""
fail=0
"$py" - "$tmp" <<'PY' || fail=1
import json, os, sys
d = sys.argv[1]
lines = [json.loads(l) for l in open(os.path.join(d, "status.json")) if l.startswith("{")]
frames = [l["frame"] for l in lines]
saved = [json.load(open(os.path.join(d, f)))["dataset"].get("frame", 0) for f in ("slider.json", "mip.json")]
print(f"frames shown: {frames}; saved sessions: {saved}")
if frames != [0, 2, -1] or saved != [2, "mip"]:
    print("FAIL: the slider or the script did not re-read the frame"); sys.exit(1)
PY
for state in slider mip; do
  "$SEEDLINGS_CLI" render "$tmp/$state.json" -o "$tmp/${state}_cli.png" >/dev/null 2>&1
  ae=$(compare -metric AE "$tmp/$state.png" "$tmp/${state}_cli.png" null: 2>&1 | awk '{print $1}' || true)
  echo "$state: $ae pixels differ from seedlings-cli render"
  [ "$ae" = 0 ] || { echo "FAIL: the $state image differs from the CLI's"; fail=1; }
done
moved=$(compare -metric AE "$tmp/first.png" "$tmp/slider.png" null: 2>&1 | awk '{print $1}' || true)
echo "frame 0 against frame 2: $moved pixels differ"
[ "$moved" != 0 ] || { echo "FAIL: the image did not change with the frame"; fail=1; }
[ "$fail" = 0 ] && echo "gui frame test passed"
exit "$fail"

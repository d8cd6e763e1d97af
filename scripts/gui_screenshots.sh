#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the workbench screenshots of docs/img/ under Xvfb with the app's own `screenshot`
# script command (issue 10: the seed model and playback, the render-mode combo, the quit and
# overwrite confirmations, the live image filling in while the cache builds), the slice views on ch2 and the
# first session's steps (when mricron-data is installed). Paths show relative to the folder the
# workbench runs in, so no machine path appears. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
: "${SEEDLINGS:?path of seedlings}" "${SEEDLINGS_CLI:?path of seedlings-cli}"
SEEDLINGS="$(realpath "$SEEDLINGS")" SEEDLINGS_CLI="$(realpath "$SEEDLINGS_CLI")"  # run from a work folder
SRC="$(cd "$(dirname "$0")/.." && pwd)"
out="$SRC/docs/img"
work="$(mktemp -d /tmp/seedlings-demo.XXXX)"
Xvfb -displayfd 3 -screen 0 1600x1000x24 3>"$work/xvfb-display" >/dev/null 2>&1 &  # a free display
xvfb_pid=$!
trap 'kill $xvfb_pid 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 1 100); do [ -s "$work/xvfb-display" ] && break; sleep 0.1; done
display=":$(head -n1 "$work/xvfb-display")"
export DISPLAY="$display" SEEDLINGS_CONFIG_DIR="$work/config"
cp "$SRC/assets/sessions/phantom.json" "$work/phantom.json"
touch "$work/growth.mp4"
cat > "$work/script.txt" <<'SCRIPT'
wait-idle 120
grow 9000
wait-idle 120
screenshot workbench.png
wait-frames 2
mode mip
wait-idle 60
screenshot workbench_mip.png
wait-frames 2
mode composite
set /camera/azimuthDeg 60
wait-idle 120
press-record growth.mp4
wait-frames 3
screenshot workbench_record.png
wait-frames 2
press-quit
wait-frames 3
screenshot workbench_quit.png
wait-frames 2
quit
SCRIPT
(cd "$work" && timeout 300 "$SEEDLINGS" phantom.json --script script.txt)
# The live image filling in while a camera change rebuilds the cache: each row is slowed by 3 ms
# (a test hook) so the screenshot catches the build about half done.
cat > "$work/preview.txt" <<'SCRIPT'
wait-idle 120
grow 9000
wait-idle 120
set /camera/azimuthDeg 60
wait-preview 0.45 120
screenshot workbench_preview.png
wait-frames 2
quit
SCRIPT
(cd "$work" && SEEDLINGS_TEST_BUILD_ROW_MS=3 timeout 300 "$SEEDLINGS" phantom.json --script preview.txt)
for f in workbench workbench_mip workbench_preview; do
  convert "$work/$f.png" -resize 1200x "$out/$f.png"
done
# The dialogs: the middle of the window.
for f in workbench_record workbench_quit; do
  convert "$work/$f.png" -gravity center -crop 900x300+0+0 +repage "$out/$f.png"
done
# The slice views on ch2 (mricron-data): white matter at window 40, level 115 with the ch2_wm
# seedling grown 60,000 voxels, the crosshair on its seed; the picker, live image and slices only.
if "$SEEDLINGS_CLI" info ch2 >/dev/null 2>&1; then
  cp "$SRC/assets/sessions/ch2_wm.json" "$work/ch2_wm.json"
  cat > "$work/slices.txt" <<'SCRIPT'
wait-idle 300
grow 60000
wait-idle 300
slice-crosshair 65 116 107
slice-window 40 115
wait-frames 5
screenshot workbench_slices.png
wait-frames 2
quit
SCRIPT
  (cd "$work" && timeout 400 "$SEEDLINGS" ch2_wm.json --script slices.txt)
  convert "$work/workbench_slices.png" -crop 815x1000+410+0 +repage -resize 800x "$out/workbench_slices.png"
fi
# The user guide's first session on ch2: the screenshots of its Xvfb test, which does each step
# with real input (scripts/gui_first_session_test.py).
if [ -f /usr/share/mricron/templates/ch2.nii.gz ]; then
  /usr/bin/python3 "$SRC/scripts/gui_first_session_test.py" --seedlings "$SEEDLINGS" --cli "$SEEDLINGS_CLI" \
    --shots "$out"
fi
ls -la "$out"/workbench*.png "$out"/first_*.png

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Undo and redo in the workbench under Xvfb with real keys (xdotool): a TF edit and a camera
# edit, then Ctrl+Z twice and Ctrl+Shift+Z once. Each state saved by the workbench must equal
# the one it returns to (the session file, timelines included), and the live image after the
# undos must equal `seedlings-cli render` of the first session. Exit 77 (skipped) without Xvfb.
# Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_pid=""
gui_cleanup_extra() { [ -n "$gui_pid" ] && kill "$gui_pid" 2>/dev/null || true; }
. "$(dirname "$0")/gui_xvfb.sh" xdotool compare
"$SEEDLINGS_CLI" session "$SRC/assets/sessions/phantom.json" --set /camera/width=192 --set /camera/height=192 \
  -o "$tmp/s.json" >/dev/null

cat > "$tmp/script.txt" <<'SCRIPT'
wait-idle 120
save-session a.json
set /transferFunctions/opaque/opacity/2/opacity 0.2
wait-idle 120
save-session b.json
set /camera/azimuthDeg 40
wait-idle 120
save-session c.json
wait-file undo1.flag 120
wait-frames 3
save-session u1.json
wait-file undo2.flag 120
wait-frames 3
wait-idle 120
save-session u2.json
save-live-image u2.png
wait-file redo.flag 120
wait-frames 3
save-session r1.json
print-status
quit
SCRIPT
(cd "$tmp" && exec timeout 300 "$SEEDLINGS" s.json --script script.txt > status.json) &
gui_pid=$!
wait_for() {  # FILE: until the workbench wrote it (or died)
  for _ in $(seq 1 1200); do
    [ -s "$tmp/$1" ] && return 0
    kill -0 "$gui_pid" 2>/dev/null || { echo "FAIL: the workbench exited before writing $1"; exit 1; }
    sleep 0.1
  done
  echo "FAIL: no $1 after 120 s"; exit 1
}
key() {  # real key presses into the workbench's window
  local wid
  wid=$(xdotool search --name '^Seedlings' | head -1)
  xdotool windowfocus --sync "$wid" 2>/dev/null || true
  xdotool key --window "$wid" --clearmodifiers "$1"
}
wait_for c.json
key ctrl+z && touch "$tmp/undo1.flag"
wait_for u1.json
key ctrl+z && touch "$tmp/undo2.flag"
wait_for u2.json
key ctrl+shift+z && touch "$tmp/redo.flag"
wait "$gui_pid" || { echo "FAIL: the workbench exited with $?"; cat "$tmp/status.json"; exit 1; }
gui_pid=""
cat "$tmp/status.json"

fail=0
python3 - "$tmp" <<'PY' || fail=1
import json, os, sys
d = sys.argv[1]
load = lambda n: json.load(open(os.path.join(d, n)))
a, b, c, u1, u2, r1 = (load(n + ".json") for n in ("a", "b", "c", "u1", "u2", "r1"))
checks = [("the TF edit and the camera edit happened", a != b and b != c),
          ("Ctrl+Z undid the camera edit", u1 == b),
          ("a second Ctrl+Z undid the TF edit", u2 == a),
          ("Ctrl+Shift+Z redid the TF edit", r1 == b)]
for what, ok in checks:
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
"$SEEDLINGS_CLI" render "$tmp/a.json" -o "$tmp/a_cli.png" >/dev/null 2>&1
ae=$(compare -metric AE "$tmp/u2.png" "$tmp/a_cli.png" null: 2>&1 | awk '{print $1}' || true)
echo "live image after two undos vs seedlings-cli render of the first session: $ae pixels differ"
[ "$ae" = 0 ] || { echo "FAIL: the undone live image differs"; fail=1; }
[ "$fail" = 0 ] && echo "undo test passed"
exit "$fail"

# SPDX-License-Identifier: MIT
# Sourced by the workbench's Xvfb tests (gui_test.sh, gui_tf_test.sh, gui_undo_test.sh): checks
# the tools (exit 77, skipped, when one is missing), makes $tmp, starts Xvfb on a display it
# picks itself (-displayfd: a random number may be another test's server, and the workbench would
# then draw there) and exports DISPLAY and SEEDLINGS_CONFIG_DIR. On exit it runs `gui_cleanup_extra` (a script
# may define it: unmount, kill its GUI), stops Xvfb and removes $tmp.
# Usage: . scripts/gui_xvfb.sh TOOL...   (tools besides Xvfb, e.g. compare xdotool)
for tool in Xvfb "$@"; do
  command -v "$tool" >/dev/null || { echo "$tool missing: skipped"; exit 77; }
done
: "${SEEDLINGS:?path of seedlings}" "${SEEDLINGS_CLI:?path of seedlings-cli}"
# Absolute: the tests run the binaries from $tmp (scripts/tsan.sh passes build-tsan/app/...).
SEEDLINGS="$(realpath "$SEEDLINGS")" SEEDLINGS_CLI="$(realpath "$SEEDLINGS_CLI")"
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tmp="$(mktemp -d)"
xvfb_pid=""
gui_cleanup() {
  declare -F gui_cleanup_extra >/dev/null && gui_cleanup_extra
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap gui_cleanup EXIT
Xvfb -displayfd 3 -screen 0 1600x1000x24 3>"$tmp/xvfb-display" >/dev/null 2>&1 &
xvfb_pid=$!
for _ in $(seq 1 100); do  # Xvfb writes the number once it listens
  [ -s "$tmp/xvfb-display" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || { echo "FAIL: Xvfb did not start"; exit 1; }
  sleep 0.1
done
[ -s "$tmp/xvfb-display" ] || { echo "FAIL: Xvfb named no display in 10 s"; exit 1; }
display=":$(head -n1 "$tmp/xvfb-display")"
export DISPLAY="$display" SEEDLINGS_CONFIG_DIR="$tmp/config"
# LABEL: the first item of that label's rectangle "x0 y0 x1 y1" (window pixels) from the widget
# dump $tmp/widgets.json (--dump-widgets), once it is there; fails the test if the workbench
# ($gui_pid) exits or the item never shows.
gui_rect() {
  local py=/usr/bin/python3 r
  [ -x "$py" ] || py=python3
  for _ in $(seq 1 $((600 * ${GUI_TIME_SCALE:-1}))); do
    r=$("$py" - "$tmp/widgets.json" "$1" 2>/dev/null <<'PY' || true
import json, sys
items = [i for i in json.load(open(sys.argv[1]))["items"] if i["label"] == sys.argv[2]]
if items:
    print(" ".join(f"{v:.1f}" for v in items[0]["rect"]))
PY
)
    [ -n "$r" ] && { echo "$r"; return 0; }
    kill -0 "${gui_pid:-0}" 2>/dev/null || break
    sleep 0.2
  done
  echo "FAIL: no '$1' in the widget dump" >&2; exit 1
}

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

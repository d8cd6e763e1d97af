# SPDX-License-Identifier: MIT
# Sourced by the workbench's Xvfb tests (gui_test.sh, gui_tf_test.sh, gui_undo_test.sh): checks
# the tools (exit 77, skipped, when one is missing), makes $tmp, starts Xvfb on a random display
# and exports DISPLAY and SEEDLINGS_CONFIG_DIR. On exit it runs `gui_cleanup_extra` (a script
# may define it: unmount, kill its GUI), stops Xvfb and removes $tmp.
# Usage: . scripts/gui_xvfb.sh TOOL...   (tools besides Xvfb, e.g. compare xdotool)
for tool in Xvfb "$@"; do
  command -v "$tool" >/dev/null || { echo "$tool missing: skipped"; exit 77; }
done
: "${SEEDLINGS:?path of seedlings}" "${SEEDLINGS_CLI:?path of seedlings-cli}"
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tmp="$(mktemp -d)"
xvfb_pid=""
gui_cleanup() {
  declare -F gui_cleanup_extra >/dev/null && gui_cleanup_extra
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap gui_cleanup EXIT
display=":$(( 100 + RANDOM % 400 ))"
Xvfb "$display" -screen 0 1600x1000x24 >/dev/null 2>&1 &
xvfb_pid=$!
sleep 1
export DISPLAY="$display" SEEDLINGS_CONFIG_DIR="$tmp/config"

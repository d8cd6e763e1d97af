#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ParaView presets in the workbench under Xvfb: `seedlings --tf PRESET.json` shows the preset's
# image (as `seedlings-cli render --tf` does), the TF panel's export (script: tf-export, the
# panel's own code path) writes the same file as `seedlings-cli tf export`, its import switches
# the live image to the imported TF, and a bad --tf preset exits 2 naming the file and pointer.
# Exit 77 (skipped) without Xvfb or ImageMagick. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
. "$(dirname "$0")/gui_xvfb.sh" compare

cli() { "$SEEDLINGS_CLI" "$@" >/dev/null; }
cli session "$SRC/assets/sessions/phantom.json" --set /camera/width=160 --set /camera/height=160 \
  --set /dataset/phantom/size=64 -o "$tmp/s.json"
cli tf export "$tmp/s.json" translucent -o "$tmp/translucent.json"
cli tf export "$tmp/s.json" opaque -o "$tmp/opaque.json"
cli render "$tmp/s.json" --tf "$tmp/translucent.json" -o "$tmp/cli_translucent.png"
cli render "$tmp/s.json" -o "$tmp/cli_opaque.png"
cat > "$tmp/bad.json" <<'JSON'
[{"Name": "bad", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0, 5, 1, 0.5, 0, 2, 0, 0.5, 0]}]
JSON

cat > "$tmp/script.txt" <<'SCRIPT'
wait-idle 60
save-live-image live_translucent.png
tf-export exported.json
tf-import opaque.json
wait-idle 60
save-live-image live_opaque.png
save-session after.json
quit
SCRIPT
(cd "$tmp" && timeout 90 "$SEEDLINGS" s.json --tf translucent.json --script script.txt > status.txt)

fail=0
# Live texture vs CLI, as gui_test.sh (1): 8-bit quantizations of one compositor image.
same() {
  local psnr maxerr
  psnr=$(compare -metric PSNR "$1" "$2" null: 2>&1 | awk '{print $1}' || true)
  maxerr=$(convert "$1" "$2" -compose difference -composite -separate -format "%[fx:maxima]\n" info: | sort -g | tail -1)
  echo "$(basename "$1") vs $(basename "$2"): PSNR $psnr dB, max error $maxerr"
  awk -v p="$psnr" -v m="$maxerr" 'BEGIN { ok = (p == "inf" || p + 0 >= 40) && m + 0 <= 2.0 / 255 + 1e-6; exit ok ? 0 : 1 }'
}
same "$tmp/live_translucent.png" "$tmp/cli_translucent.png" || { echo "FAIL: --tf image differs from the CLI's"; fail=1; }
same "$tmp/live_opaque.png" "$tmp/cli_opaque.png" || { echo "FAIL: imported preset image differs"; fail=1; }
if same "$tmp/live_opaque.png" "$tmp/live_translucent.png" >/dev/null; then
  echo "FAIL: the import did not change the image"; fail=1
fi
cmp "$tmp/exported.json" "$tmp/translucent.json" || { echo "FAIL: the panel's export differs from tf export"; fail=1; }
python3 - "$tmp/after.json" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
assert s["activeTransferFunction"] == "opaque", s["activeTransferFunction"]
assert "translucent" in s["transferFunctions"]
PY

# A bad preset: the workbench refuses to start with it, naming the file and the pointer.
set +e
err=$("$SEEDLINGS" "$tmp/s.json" --tf "$tmp/bad.json" 2>&1 >/dev/null)
code=$?
set -e
echo "bad preset: exit $code: $err"
[ "$code" = 2 ] && [[ "$err" == "$tmp/bad.json: /0/Points/8: x values must be sorted"* ]] \
  || { echo "FAIL: a bad --tf preset must exit 2 with file and pointer"; fail=1; }

[ "$fail" = 0 ] && echo "gui tf presets: all checks passed"
exit "$fail"

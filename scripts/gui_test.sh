#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The workbench under Xvfb (llvmpipe): drives `seedlings --script` on a 256x256 phantom session
# and checks (1) the live view's texture matches `seedlings-cli render` of the same session,
# (2) a click at the centre of the picker's slice plants a seed at the volume centre, (3) growing
# a seedling changes the image. Exit 77 (skipped) without Xvfb. Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
command -v Xvfb >/dev/null || { echo "Xvfb missing: skipped"; exit 77; }
command -v compare >/dev/null || { echo "ImageMagick compare missing: skipped"; exit 77; }
: "${SEEDLINGS:?path of seedlings}" "${SEEDLINGS_CLI:?path of seedlings-cli}"
SRC="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp -d)"
xvfb_pid=""
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
display=":$(( 100 + RANDOM % 400 ))"
Xvfb "$display" -screen 0 1600x1000x24 >/dev/null 2>&1 &
xvfb_pid=$!
sleep 1
export DISPLAY="$display" SEEDLINGS_CONFIG_DIR="$tmp/config"

"$SEEDLINGS_CLI" session "$SRC/assets/sessions/phantom.json" --set /camera/width=256 --set /camera/height=256 \
  -o "$tmp/s.json" >/dev/null
"$SEEDLINGS_CLI" render "$tmp/s.json" -o "$tmp/cli.png" >/dev/null 2>&1

cat > "$tmp/script.txt" <<'SCRIPT'
wait-idle 60
save-live-image live.png
click-slice 0.5 0.5
wait-frames 3
save-session after.json
matte seedling
priority eligibility 0
wait-idle 60
save-live-image before_grow.png
grow 4000
wait-idle 60
save-live-image grown.png
screenshot screen.png
wait-frames 1
print-status
quit
SCRIPT
(cd "$tmp" && timeout 90 "$SEEDLINGS" s.json --script script.txt > status.json)
cat "$tmp/status.json"

fail=0
# (1) Live texture vs CLI: both are 8-bit quantizations of the same compositor image; allow
# 2/255 max error (rounding of the upload path) and PSNR >= 40 dB.
psnr=$(compare -metric PSNR "$tmp/live.png" "$tmp/cli.png" null: 2>&1 | awk '{print $1}' || true)
maxerr=$(convert "$tmp/live.png" "$tmp/cli.png" -compose difference -composite -separate \
         -format "%[fx:maxima]\n" info: | sort -g | tail -1)
echo "live vs cli: PSNR $psnr dB, max error $maxerr"
awk -v p="$psnr" -v m="$maxerr" 'BEGIN { ok = (p == "inf" || p + 0 >= 40) && m + 0 <= 2.0 / 255 + 1e-6; exit ok ? 0 : 1 }' \
  || { echo "FAIL: live image differs from seedlings-cli render"; fail=1; }

# (2) The seed: slice depth 0.5 through the centre of a 128^3 volume -> voxel (63.5, 63.5, 63.5),
# within 1.5 voxels (one picker pixel is about 0.7 mm here).
python3 - "$tmp/after.json" <<'PY' || fail=1
import json, sys
seeds = json.load(open(sys.argv[1]))["seeds"]
assert len(seeds) == 1, f"expected one planted seed, got {len(seeds)}"
p = seeds[0]["positionVoxel"]
err = max(abs(c - 63.5) for c in p)
print(f"seed at {p}, max |delta| {err:.2f} voxels")
if err > 1.5:
    print("FAIL: seed not at the slice centre"); sys.exit(1)
PY

# (3) Growth changes the image: at least 200 pixels differ by more than 2%.
changed=$(compare -metric AE -fuzz 2% "$tmp/before_grow.png" "$tmp/grown.png" null: 2>&1 | awk '{print $1}' || true)
echo "pixels changed by growth: $changed"
[ "${changed%.*}" -ge 200 ] || { echo "FAIL: growing did not change the image"; fail=1; }
grep -q '"timeline": [1-9]' "$tmp/status.json" || { echo "FAIL: no voxels grown"; fail=1; }
[ -s "$tmp/screen.png" ] || { echo "FAIL: no screenshot"; fail=1; }
[ "$fail" = 0 ] && echo "gui test passed"
exit "$fail"

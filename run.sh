#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Main job on the default vessel phantom (no file needed). With a display and the GUI built it
# opens the workbench; headless it renders the default scene into out/ and writes a report.
set -euo pipefail
cd "$(dirname "$0")"
scripts/install-deps.sh
mkdir -p out
if ! scripts/build.sh >out/build.log 2>&1; then
  tail -n 30 out/build.log >&2
  echo "run.sh: build failed; full log in out/build.log" >&2
  exit 1
fi
bin=${BUILD_DIR:-build}/app
session=${1:-assets/sessions/phantom.json}
if [ -n "${DISPLAY:-}" ] && [ -x "$bin/seedlings" ]; then
  exec "$bin/seedlings" "$session"
fi
"$bin/seedlings-cli" render "$session" -o out/phantom.png
"$bin/seedlings-cli" render "$session" --mip -o out/phantom_mip.png
"$bin/seedlings-cli" render "$session" --set /activeTransferFunction='"translucent"' -o out/phantom_translucent.png
# Grow the session's seedling with the image kept current: video, per-step CSV (with Dice
# against the phantom's truth), the grown mask.
"$bin/seedlings-cli" grow "$session" --every 100 --video out/growth.mp4 --csv out/growth.csv \
  --mask out/seedling.nii.gz --frames out/frames > out/grow.txt
{
  echo "# Seedlings default run ($(date -u +%F))"
  echo; echo "Session: $session"; echo
  echo '## Cache statistics'; echo '```'; "$bin/seedlings-cli" cache-stats "$session"; echo '```'
  echo '## Growth'; echo '```'; cat out/grow.txt; echo; tail -n 3 out/growth.csv; echo '```'
  echo '## Benchmark'; echo '```'; "$bin/seedlings-cli" bench "$session" --json; echo '```'
} > out/report.md
echo "wrote out/phantom.png out/phantom_mip.png out/phantom_translucent.png out/growth.mp4 out/growth.csv out/seedling.nii.gz out/frames/ out/report.md"

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The workbench under Xvfb (llvmpipe): drives `seedlings --script` on a 256x256 phantom session
# and checks (1) the live view's texture matches `seedlings-cli render` of the same session,
# (1b) GUI Save after growing (and after scrubbing back) then `render` equals the live image bit
# for bit, (2) a click at the centre of the picker's slice plants a seed at the volume centre and makes it the
# selected seedling's seed, (3) growing
# the session's own seedling (eligibility 0.2, in the vessel) changes the image, (4) scrubbing back to step k restores exactly the
# image of step k, (5) recording writes an MP4 with one frame per growth image (ffprobe), (6) a
# failed open keeps the session and a good one replaces it, (7) an added seedling grows on its own,
# (8) a camera change rebuilds by itself, (9) grow re-grows a stopped seedling whose settings
# changed, (10) saving clears the unsaved-changes state, (11) File > Save onto a full disk says
# why and keeps the earlier file and the scene. Exit 77 (skipped) without Xvfb.
# Env: SEEDLINGS, SEEDLINGS_CLI.
set -euo pipefail
gui_cleanup_extra() { mountpoint -q "$tmp/full" 2>/dev/null && umount -l "$tmp/full" || true; }
. "$(dirname "$0")/gui_xvfb.sh" compare

"$SEEDLINGS_CLI" session "$SRC/assets/sessions/phantom.json" --set /camera/width=256 --set /camera/height=256 \
  -o "$tmp/s.json" >/dev/null
"$SEEDLINGS_CLI" render "$tmp/s.json" -o "$tmp/cli.png" >/dev/null 2>&1

# (11) A full disk: a 64 KiB tmpfs (root only; skipped otherwise) holding an earlier s.json, filled.
full_disk=0
mkdir -p "$tmp/full"
if mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  full_disk=1
  echo '{"earlier": true}' > "$tmp/full/s.json"
  dd if=/dev/zero of="$tmp/full/filler" bs=4k 2>/dev/null || true
  while printf x >> "$tmp/full/filler" 2>/dev/null; do :; done
fi

# GUI_TIME_SCALE stretches every wait (scripts/tsan.sh: the instrumented workbench is 5-15x slower).
w=$((60 * ${GUI_TIME_SCALE:-1}))
cat > "$tmp/script.txt" <<SCRIPT
wait-idle $w
save-live-image live.png
set /camera/azimuthDeg 35
wait-idle $w
save-session camera.json
save-live-image camera.png
set /camera/azimuthDeg 20
wait-idle $w
save-live-image before_grow.png
grow 1500
wait-idle $w
save-live-image grown.png
save-session grown.json
grow 4000
wait-idle $w
save-live-image grown_more.png
scrub 1500
wait-idle $w
save-live-image scrubbed_back.png
save-session scrubbed_back.json
record-start rec.mp4
wait-idle $w
grow 4500
wait-idle $w
grow 5000
wait-idle $w
scrub 3000
wait-idle $w
scrub 1000
wait-idle $w
grow 2000
wait-idle $w
record-stop
wait-idle $w
save-live-image post_playback.png
save-session post_playback.json
click-slice 0.5 0.5
wait-frames 3
save-session after.json
seedling-add
wait-idle $w
priority eligibility 0
grow 300
wait-idle $w
screenshot screen.png
wait-frames 1
print-status
priority max-voxels 400
grow 600
wait-idle $w
priority max-voxels 0
grow 600
wait-idle $w
print-status
save-session final.json
print-status
open no-such-volume.nii.gz
wait-open
wait-frames 1
print-status
open brainsmall
wait-open
wait-idle $w
print-status
press-save full/s.json
wait-frames 1
print-status
quit
SCRIPT
(cd "$tmp" && timeout $((200 * ${GUI_TIME_SCALE:-1})) "$SEEDLINGS" s.json --script script.txt > status.json)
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

# (1b) GUI Save after growing, then `render`, equals the live image bit for bit: after a grow,
# after a scrub back (shown < recorded) and after grows and scrubs while recording.
for state in grown scrubbed_back post_playback; do
  "$SEEDLINGS_CLI" render "$tmp/$state.json" -o "$tmp/${state}_cli.png" >/dev/null 2>&1 \
    || { echo "FAIL: seedlings-cli render $state.json failed"; fail=1; continue; }
  ae=$(compare -metric AE "$tmp/$state.png" "$tmp/${state}_cli.png" null: 2>&1 | awk '{print $1}' || true)
  echo "GUI Save after growth ($state) -> render: $ae pixels differ from the live image"
  [ "$ae" = "0" ] || { echo "FAIL: the saved session ($state) does not render the live image"; fail=1; }
done

# (2) The seed: slice depth 0.5 through the centre of a 128^3 volume -> voxel (63.5, 63.5, 63.5),
# within 1.5 voxels (one picker pixel is about 0.7 mm here).
python3 - "$tmp/after.json" <<'PY' || fail=1
import json, sys
session = json.load(open(sys.argv[1]))
seeds = session["seeds"]
assert len(seeds) == 1, f"expected one planted seed, got {len(seeds)}"
p = seeds[0]["positionVoxel"]
err = max(abs(c - 63.5) for c in p)
print(f"seed at {p}, max |delta| {err:.2f} voxels")
if err > 1.5:
    print("FAIL: seed not at the slice centre"); sys.exit(1)
# The model (issue 10 item 3): the planted seed is the selected seedling's seed.
sv = session["seedlings"][0]["growth"]["seedVoxel"]
print(f"seedling 0 seed voxel {sv}")
if max(abs(a - round(b)) for a, b in zip(sv, p)) > 0:
    print("FAIL: the planted seed did not become the selected seedling's seed"); sys.exit(1)
PY

# (3) Growth changes the image: at least 200 pixels differ by more than 2%.
changed=$(compare -metric AE -fuzz 2% "$tmp/before_grow.png" "$tmp/grown.png" null: 2>&1 | awk '{print $1}' || true)
echo "pixels changed by growth: $changed"
[ "${changed%.*}" -ge 200 ] || { echo "FAIL: growing did not change the image"; fail=1; }
grep -q '"timeline":[1-9]' "$tmp/status.json" || { echo "FAIL: no voxels grown"; fail=1; }
[ -s "$tmp/screen.png" ] || { echo "FAIL: no screenshot"; fail=1; }

# (4) Scrub back to step 1500 after growing to 4000: bit-exact the image of step 1500 (the
# distance channel is restored from a checkpoint and replayed, not approximated).
more=$(compare -metric AE "$tmp/grown.png" "$tmp/grown_more.png" null: 2>&1 | awk '{print $1}' || true)
back=$(compare -metric AE "$tmp/grown.png" "$tmp/scrubbed_back.png" null: 2>&1 | awk '{print $1}' || true)
echo "pixels differing: step 1500 vs 4000: $more; step 1500 vs scrubbed back to 1500: $back"
[ "${more%.*}" -ge 100 ] || { echo "FAIL: growing from 1500 to 4000 did not change the image"; fail=1; }
[ "$back" = 0 ] || { echo "FAIL: scrubbing back to step 1500 did not restore its image exactly"; fail=1; }

# (5) Recording: 5 growth images (2 grows, 2 scrubs, 1 grow after a back-scrub) -> 5 frames,
# under the final name only (the temporary file was renamed).
grep -q '"framesRecorded":5' "$tmp/status.json" || { echo "FAIL: status does not report 5 frames recorded"; fail=1; }
ls "$tmp" | grep -v '^rec.mp4$' | grep -q 'rec' && { echo "FAIL: a temporary recording file was left"; fail=1; }
if command -v ffprobe >/dev/null; then
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
           -of default=nokey=1:noprint_wrappers=1 "$tmp/rec.mp4" || echo none)
  echo "recorded frames (ffprobe): $frames"
  [ "$frames" = 5 ] || { echo "FAIL: expected 5 frames in rec.mp4"; fail=1; }
else
  echo "ffprobe missing: MP4 frame count not checked"
fi

# (7) A second seedling (added at the planted seed: a cache rebuild with two distance channels)
# grows on its own timeline.
python3 - "$tmp/status.json" <<'PY' || fail=1
import json, sys
st = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")][0]
print(f"after adding a seedling: {st['seedlings']} seedlings, selected {st['selectedSeedling']}, {st['timeline']} voxels")
if not (st["seedlings"] == 2 and st["selectedSeedling"] == 1 and st["timeline"] == 300 and st["error"] == ""):
    print("FAIL: the added seedling did not grow on its own"); sys.exit(1)
PY

# (6) Open: the missing file leaves the phantom loaded with an error in the status line; then
# brainsmall replaces it.
python3 - "$tmp/status.json" <<'PY' || fail=1
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
assert len(lines) == 6, lines
failed, opened = lines[3], lines[4]
ok = failed["volume"] == lines[0]["volume"] and failed["status"].startswith("open failed") \
     and "no-such-volume" in failed["status"] and opened["volume"] != lines[0]["volume"] \
     and opened["status"].startswith("opened")
print(f"after a bad open: {failed['volume']!r} / {failed['status']!r}; after opening brainsmall: {opened['volume']!r}")
if not ok:
    print("FAIL: open did not keep the session on error or did not replace it on success"); sys.exit(1)
PY
# (8) A camera change rebuilds by itself (no rebuild command): the image equals the CLI's.
"$SEEDLINGS_CLI" render "$tmp/camera.json" -o "$tmp/camera_cli.png" >/dev/null 2>&1
cam=$(compare -metric AE "$tmp/camera.png" "$tmp/camera_cli.png" null: 2>&1 | awk '{print $1}' || true)
echo "after a camera change without rebuild: $cam pixels differ from seedlings-cli render"
[ "$cam" = 0 ] || { echo "FAIL: the camera change did not rebuild by itself"; fail=1; }

# (9) Grow on a seedling that stopped (its budget of 400 voxels) after its
# settings changed re-grows from its seed and says so; (10) saving clears "unsaved changes".
python3 - "$tmp/status.json" <<'PY' || fail=1
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
regrown, saved = lines[1], lines[2]
print(f"after the stop and a settings change: {regrown['timeline']} voxels, {regrown['status']!r}")
if not (regrown["timeline"] == 600 and "re-growing from its seed" in regrown["status"]):
    print("FAIL: grow did not re-grow the stopped seedling"); sys.exit(1)
if not (lines[0]["dirty"] and not saved["dirty"]):
    print("FAIL: unsaved changes not tracked"); sys.exit(1)
PY
# (11) File > Save onto a full disk: the status line names the file and the reason, the earlier
# file is kept, no temporary file is left, the scene stays (same volume).
if [ "$full_disk" = 1 ]; then
  python3 - "$tmp/status.json" "$tmp/full" <<'PY' || fail=1
import json, os, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
opened, full = lines[4], lines[5]
print(f"save onto a full disk: {full['status']!r}")
kept = open(os.path.join(sys.argv[2], "s.json")).read() == '{"earlier": true}\n'
left = sorted(f for f in os.listdir(sys.argv[2]) if f not in ("s.json", "filler"))
if not (full["status"].startswith("save failed") and "s.json" in full["status"]
        and "no space left on device" in full["status"].lower() and full["volume"] == opened["volume"]):
    print("FAIL: a save onto a full disk did not say why, or lost the scene"); sys.exit(1)
if not kept or left:
    print(f"FAIL: the earlier file was not kept ({kept}) or temporary files were left: {left}"); sys.exit(1)
PY
else
  echo "full-disk save: skipped (mounting a tmpfs needs root)"
fi
[ "$fail" = 0 ] && echo "gui test passed"
exit "$fail"

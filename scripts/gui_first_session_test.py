#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A new user's first session (issue 14's "done when"), as a user does it, with real X input.

The workbench starts on its default scene (the phantom). Then, with xdotool only:
1. Ctrl+O (File > Open...), ch2's folder typed into the dialog's path field, Return, a click on
   ch2.nii.gz's row, Return: ch2 opens;
2. a right-drag on the axial view sets the window/level (white matter brightens);
3. a click on a white-matter voxel of the axial view (found with nibabel: a 5x5x5 block of
   values 108-130 on the centre slice) plants the seed there;
4. the Priority panel's "from seed" takes the material's value range from the voxels about the
   seed; the Seedling playback panel's "grow" grows it, "pause" stops it;
5. the render mode combo: "side-by-side" (composite and MIP from one cache); a recording (a
   name typed by "record", record, back, play, stop recording) decodes to frames (ffprobe);
6. File > Export seedling mask..., a name typed, Return: the mask is written;
7. the Transfer function panel's "active" combo switches to another TF, Ctrl+Z undoes it.
Checks: ch2 opened (its dims); the window changed and is in the saved session; the seed is the
white-matter voxel and the grown voxels lie in white matter (their ch2 values, read by nibabel
from the exported mask, in 100-140 for 95%); the mode; the mask's grid is ch2's and its label 1
holds the shown voxels; after Ctrl+Z the active TF is the first again and the live image equals
`seedlings-cli render` of the session saved then. With --shots DIR the screenshots of each step
are copied there (docs/img/first_*.png, scripts/gui_screenshots.sh). Exit 77 (skipped) without
Xvfb, xdotool, ImageMagick, nibabel or ch2 (mricron-data).
"""
import json
import os
import subprocess
import sys

from gui_driver import SCALE, log, missing, run_with_xvfb, test_arguments

CH2 = "/usr/share/mricron/templates/ch2.nii.gz"

FIND_WM = r"""
import json, sys
import nibabel as nib, numpy as np
a = np.asarray(nib.load(sys.argv[1]).dataobj).astype(float)
k = a.shape[2] // 2
best = None
for i in range(40, a.shape[0] - 40):
    for j in range(60, a.shape[1] - 60):
        b = a[i - 2:i + 3, j - 2:j + 3, k - 2:k + 3]
        if b.min() >= 108 and b.max() <= 130:
            d = (i - 65) ** 2 + (j - 116) ** 2
            if best is None or d < best[0]:
                best = (d, i, j)
print(json.dumps({"voxel": [best[1], best[2], k], "dims": list(a.shape)}))
"""

MASK_CHECK = r"""
import json, sys
import nibabel as nib, numpy as np
vol, mask = nib.load(sys.argv[1]), nib.load(sys.argv[2])
v, m = np.asarray(vol.dataobj).astype(float), np.asarray(mask.dataobj)
grown = v[m == 1]
print(json.dumps({"same_grid": v.shape == m.shape and bool(np.allclose(vol.affine, mask.affine, atol=1e-4)),
                  "labelled": int((m == 1).sum()),
                  "in_white_matter": float(((grown >= 100) & (grown <= 140)).mean()) if grown.size else 0.0}))
"""

SCRIPT = """wait-idle 120
print-status
wait-file dialog.flag 300
wait-frames 4
screenshot first_open.png
wait-file opened.flag 300
wait-open
wait-idle 300
wait-frames 3
print-status
wait-file wl.flag 300
wait-frames 4
print-status
screenshot first_window_level.png
wait-file planted.flag 300
wait-frames 5
print-status
wait-file grown.flag 300
wait-idle 300
wait-frames 3
save-session grown.json
print-status
screenshot first_grown.png
wait-file mode.flag 300
wait-idle 300
wait-frames 3
print-status
screenshot first_side_by_side.png
wait-file exported.flag 300
wait-files
print-status
wait-file tf.flag 300
wait-idle 300
wait-frames 3
print-status
wait-file undone.flag 300
wait-idle 300
wait-frames 3
print-status
save-session undone.json
save-live-image undone.png
quit
"""


def run(args, tmp, d):
    wm = json.loads(subprocess.run([args.python, "-c", FIND_WM, CH2], check=True, capture_output=True,
                                   text=True).stdout)
    seed, dims = wm["voxel"], wm["dims"]
    with open(os.path.join(tmp, "script.txt"), "w") as f:
        f.write(SCRIPT)
    fails = []
    d.launch([args.seedlings, "--script", "script.txt", "--window-width", "1600", "--window-height", "1000"])
    first = d.wait_lines(1)[0]
    # 1. Open: Ctrl+O, the path typed, Return.
    d.key("ctrl+o")
    d.type_into("##folder", os.path.dirname(CH2))  # Return in the path field opens the folder
    d.flag("dialog.flag")
    for _ in range(300):  # the script's screenshot of the dialog, then the file's row and Return
        if os.path.exists(os.path.join(tmp, "first_open.png")):
            break
        d.settle(1)
    d.click(os.path.basename(CH2) + "##row")
    d.key("Return")
    d.flag("opened.flag")
    opened = d.wait_lines(2)[1]
    log(f"started on {first['volume']!r}; opened {opened['volume']!r}: {opened['status']!r}")
    if "ch2" not in opened["volume"]:
        fails.append("ch2 did not open through the dialog")
    # 2. Window/level: a right-drag on the axial view, left by 60 px (narrower) and down by 20.
    x0, y0, x1, y1 = d.rect("axial view")
    centre = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
    d.drag(centre, (centre[0] - 60, centre[1] + 20), button=3)
    d.flag("wl.flag")
    wl = d.wait_lines(3)[2]["slices"]
    log(f"window/level {opened['slices']['window']:.1f}/{opened['slices']['level']:.1f} -> "
        f"{wl['window']:.1f}/{wl['level']:.1f}")
    if not wl["window"] < opened["slices"]["window"]:
        fails.append("the right-drag did not narrow the window")
    # 3. Plant: a click on the white-matter voxel's pixel (radiological: x = I - 1 - i, y = J - 1 - j).
    px, py = dims[0] - 1 - seed[0], dims[1] - 1 - seed[1]
    x0, y0, x1, y1 = d.rect("axial view")
    d.click_at(x0 + (px + 0.5) / dims[0] * (x1 - x0), y0 + (py + 0.5) / dims[1] * (y1 - y0))
    d.flag("planted.flag")
    planted = d.wait_lines(4)[3]
    log(f"crosshair after the click {planted['slices']['crosshair']}, white-matter voxel {seed}")
    if planted["slices"]["crosshair"] != seed:
        fails.append(f"the click did not land on voxel {seed}")
    # 4. The Priority panel's "from seed": the material range from the voxels about the seed; grow,
    # then pause after a few seconds.
    d.click("from seed")
    d.click("grow")
    d.settle(40)
    try:
        d.click("pause")
    except RuntimeError:
        pass  # it stopped by itself
    d.flag("grown.flag")
    grown = d.wait_lines(5)[4]
    log(f"grown: {grown['shown']} voxels")
    # The memory panel (Cache statistics) as drawn: every large allocation, all within the budget.
    rows = {r["name"]: r["bytes"] for r in grown.get("memory", [])}
    log("memory panel: " + ", ".join(f"{k} {v / 2**20:.1f} MiB" for k, v in rows.items()))
    wanted = ("volume", "sampler", "growth, seedling 0", "checkpoints, seedling 0", "isosurface", "textures (GPU)")
    missing = [w for w in wanted if w not in rows]
    if missing or not any(k.startswith("sample cache") or k.startswith("cache") for k in rows):
        fails.append(f"the memory panel lacks {missing or 'the sample cache'}: {sorted(rows)}")
    elif not 0 < sum(rows.values()) < grown["memoryBudget"] or rows["volume"] not in [181 * 217 * 181 * b for b in (1, 2, 4)]:
        fails.append(f"the memory panel's rows do not add up: {rows}")
    if grown["shown"] < 500:
        fails.append(f"growth gave only {grown['shown']} voxels")
    saved = json.load(open(os.path.join(tmp, "grown.json")))
    if saved["seedlings"][0]["growth"]["seedVoxel"] != seed:
        fails.append(f"the seedling's seed is {saved['seedlings'][0]['growth']['seedVoxel']}, not {seed}")
    if saved.get("sliceWindow", {}).get("window") != wl["window"]:
        fails.append("the saved session does not hold the window/level")
    # 5. Side by side.
    d.click("render mode")
    d.click("side-by-side (composite | mip)")
    d.flag("mode.flag")
    mode = d.wait_lines(6)[5]
    log(f"render mode {mode['mode']!r}")
    if mode["mode"] != "side-by-side":
        fails.append("the render mode combo did not switch to side-by-side")
    # 5b. Record: a name by the record button, record, two steps, stop recording.
    d.click("##video")  # a name replacing the field's text: select all, type, Return
    d.key("ctrl+a")
    d.xdo("type", "--delay", "15", "growth.mp4")
    d.key("Return")
    d.click("record")
    d.settle(10)
    d.click("<< back")
    d.settle(10)
    d.click("play >>")
    d.settle(30)
    d.click("stop recording")
    d.settle(10)
    video = os.path.join(tmp, "growth.mp4")
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames", "-of", "csv=p=0", video], capture_output=True, text=True)
    frames = int(probe.stdout.strip() or 0) if probe.returncode == 0 else 0
    log(f"recorded growth.mp4: {frames} frames")
    if frames < 2:
        fails.append(f"the recording holds {frames} frames")
    # 6. Export the mask.
    d.menu("Export seedling mask...")
    d.type_into("##folder", tmp)  # the dialog opens where it last was (ch2's folder): back to ours
    d.type_into("##name", "wm_mask.nii.gz")
    d.flag("exported.flag")
    exported = d.wait_lines(7)[6]
    log(f"export: {exported['status']!r}")
    mask = os.path.join(tmp, "wm_mask.nii.gz")
    if os.path.exists(mask):
        m = json.loads(subprocess.run([args.python, "-c", MASK_CHECK, CH2, mask], check=True, capture_output=True,
                                      text=True).stdout)
        log(f"mask: {m}")
        if not (m["same_grid"] and m["labelled"] == grown["shown"] and m["in_white_matter"] >= 0.95):
            fails.append(f"the mask is off: {m} (shown {grown['shown']})")
    else:
        fails.append("no wm_mask.nii.gz was written")
    # 7. A TF edit (the active TF) and Ctrl+Z.
    before_tf = saved["activeTransferFunction"]
    d.click("active")
    others = [i["label"] for i in d.settle(2)["items"] if i["label"] in saved["transferFunctions"] and
              i["label"] != before_tf]
    if others:
        d.click(others[0])
    d.flag("tf.flag")
    tf = d.wait_lines(8)[7]
    d.xdo("mousemove", d.origin[0] + 5, d.origin[1] + 5)
    d.key("ctrl+z")
    d.flag("undone.flag")
    d.wait_lines(9)
    d.proc.wait(timeout=120 * SCALE)
    undone = json.load(open(os.path.join(tmp, "undone.json")))
    log(f"active TF {before_tf!r} -> {others[:1]} -> after Ctrl+Z {undone['activeTransferFunction']!r}")
    if not others or undone["activeTransferFunction"] != before_tf:
        fails.append("Ctrl+Z did not undo the TF switch")
    cli = subprocess.run([args.cli, "render", os.path.join(tmp, "undone.json"), "-o", os.path.join(tmp, "cli.png")],
                         capture_output=True, text=True)
    ae = subprocess.run(["compare", "-metric", "AE", os.path.join(tmp, "undone.png"), os.path.join(tmp, "cli.png"),
                         "null:"], capture_output=True, text=True).stderr.split()
    log(f"live image after undo vs seedlings-cli render: {ae[:1]} pixels differ")
    if cli.returncode != 0 or not ae or ae[0] != "0":
        fails.append("the live image after Ctrl+Z differs from seedlings-cli render of the saved session")
    if args.shots:
        os.makedirs(args.shots, exist_ok=True)
        for name in ("first_open", "first_window_level", "first_grown", "first_side_by_side"):
            src = os.path.join(tmp, name + ".png")
            if os.path.exists(src):
                subprocess.run(["convert", src, "-resize", "1200x", os.path.join(args.shots, name + ".png")])
    return fails


def main():
    p = test_arguments(__doc__, "a python3 with nibabel (Debian's)", src=False)
    p.add_argument("--shots", help="copy the step screenshots here (docs/img)")
    args = p.parse_args()
    skip = missing(("Xvfb", "xdotool", "compare", "convert", "ffprobe"), args.python, ("nibabel",))
    if skip:
        return skip
    if not os.path.exists(CH2):
        print(f"{CH2} missing (mricron-data): skipped")
        return 77
    args.seedlings, args.cli = os.path.abspath(args.seedlings), os.path.abspath(args.cli)
    return run_with_xvfb(args, "seedlings-first-", run, "first session", screen="1600x1000x24")

if __name__ == "__main__":
    sys.exit(main())

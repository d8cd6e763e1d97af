#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The workbench's File menu under Xvfb with real X input (xdotool).

The workbench starts on the analytic `slab` scene. Through File > Open... (the path field typed,
a row clicked, Return) it opens a 192x192 phantom session; its script grows the session's
seedling and a second one planted on the slice, and saves the session. Then, through the dialogs:
File > Export seedling mask... (mask.nii.gz), File > Screenshot of the live image... (live.png),
File > Save as... onto a read-only folder, then (Ctrl+Shift+S) into a writable one, then onto that file again
(the overwrite question answered "keep it", then "overwrite"). Drops are real XDND drops
from tests/tools/xdnd_drop.cpp (xdotool sends none) when it is built (--xdnd), else the script's
`drop` hook, which calls what GLFW's drop callback calls.

Checks: the phantom opened through the dialog; the mask reads back in nibabel on the phantom's
grid and affine (as `seedlings-cli info` gives them), label n on exactly seedling n's shown voxels
(`seedlings-cli grow --mask` of the saved session writes the same labels); the screenshot equals
`seedlings-cli render` of the saved session, pixel for pixel; the read-only save says why and keeps
the scene and the unsaved-changes state; Save as writes the file and the title loses its '*';
the recent list holds what was opened and saved; dropping the mask opens it, dropping a missing
file says why and keeps the scene. Exit 77 (skipped) without Xvfb, xdotool, ImageMagick or nibabel.
"""
import json
import os
import subprocess
import sys
import time

from gui_driver import log, missing, run_with_xvfb, test_arguments

NIBABEL_CHECK = r"""
import json, sys
import nibabel as nib, numpy as np
mask, info, session, cli_mask = sys.argv[1:5]
img = nib.load(mask)
a = np.asarray(img.dataobj)
ref = json.load(open(info))
shown = [s.get("timeline", {}).get("shownVoxels", 0) for s in json.load(open(session))["seedlings"]]
cli = np.asarray(nib.load(cli_mask).dataobj)
out = {"dims": list(a.shape), "dtype": str(a.dtype),
       "affine_max_delta": float(np.abs(img.affine - np.array(ref["affine_ras"])).max()),
       "dims_ok": list(a.shape) == list(ref["dims"]),
       "labels": {int(v): int((a == v).sum()) for v in np.unique(a)},
       "shown": shown, "same_as_cli": bool((a == cli).all())}
print(json.dumps(out))
"""


SCRIPT = """wait-idle 120
print-status
wait-file opened.flag 300
wait-open
wait-idle 120
print-status
grow 1500
wait-idle 120
click-slice 0.5 0.5
wait-frames 3
seedling-add
wait-idle 120
priority eligibility 0
grow 300
wait-idle 120
save-session grown.json
print-status
wait-file exported.flag 300
wait-files
print-status
wait-file shot.flag 300
wait-files
print-status
set /transferFunctions/opaque/opacity/2/opacity 0.2
wait-idle 120
wait-file readonly.flag 300
wait-frames 3
print-status
wait-file saved.flag 300
wait-frames 12
print-status
wait-file overwrite.flag 300
DROP data/mask.nii.gz
wait-open
wait-idle 120
print-status
DROP data/no-such-file.nii.gz
wait-open
wait-frames 2
print-status
open data/oblique.nii.gz
wait-open
set /camera/width 128
set /camera/height 128
wait-idle 120
grow 2500
wait-idle 120
export-mask data/oblique_mask.nii.gz
wait-files
print-status
quit
"""

# An oblique, anisotropic, off-centre grid with an off-centre ellipsoid holding the centre voxel
# (where a volume's default seedling starts): a mask written in the wrong frame or axis order
# would not fall on it.
MAKE_OBLIQUE = r"""
import sys
import nibabel as nib, numpy as np
n = (40, 36, 44)
i, j, k = np.meshgrid(*[np.arange(d) for d in n], indexing="ij")
c = np.array(n) / 2 + np.array([5, -3, 4])
inside = ((i - c[0]) / 11) ** 2 + ((j - c[1]) / 8) ** 2 + ((k - c[2]) / 10) ** 2 <= 1
v = np.where(inside, 1000, 100).astype(np.int16)
t = np.radians(30)
rot = np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])
aff = np.eye(4)
aff[:3, :3] = rot @ np.diag([1.2, 0.9, 1.5])
aff[:3, 3] = [-20, 15, -30]
img = nib.Nifti1Image(v, aff)
img.set_sform(aff, 1)
img.set_qform(aff, 1)
nib.save(img, sys.argv[1])
"""

OBLIQUE_CHECK = r"""
import json, sys
import nibabel as nib, numpy as np
vol, mask = nib.load(sys.argv[1]), nib.load(sys.argv[2])
v, m = np.asarray(vol.dataobj), np.asarray(mask.dataobj)
bright, labelled = v > 500, m > 0
print(json.dumps({"affine_max_delta": float(np.abs(vol.affine - mask.affine).max()),
                  "same_shape": v.shape == m.shape, "labelled": int(labelled.sum()),
                  "labelled_outside_blob": int((labelled & ~bright).sum()), "blob": int(bright.sum())}))
"""


def run(args, tmp, d):
    env = d.env
    cli = args.cli
    data = os.path.join(tmp, "data")
    os.makedirs(data)
    subprocess.run([args.python, "-c", MAKE_OBLIQUE, os.path.join(data, "oblique.nii.gz")], check=True)
    subprocess.run([cli, "session", os.path.join(args.src, "assets/sessions/phantom.json"), "--set",
                    "/camera/width=192", "--set", "/camera/height=192", "-o", os.path.join(data, "p.json")],
                   check=True, stdout=subprocess.DEVNULL)
    # A read-only folder: a read-only tmpfs as root (root writes through mode bits), else mode 555.
    ro = os.path.join(tmp, "ro")
    os.makedirs(ro)
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", ro],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode == 0
    if not mounted:
        os.chmod(ro, 0o555)
    # Drops: real XDND drops by the xdnd_drop helper when built, else the script's `drop` hook.
    script = SCRIPT
    for n, name in enumerate(("mask.nii.gz", "no-such-file.nii.gz")):
        script = script.replace(f"DROP data/{name}", f"wait-file drop{n}.flag 300\nwait-frames 3" if args.xdnd
                                else f"drop data/{name}")
    with open(os.path.join(tmp, "script.txt"), "w") as f:
        f.write(script)
    fails = []
    try:
        d.launch([args.seedlings, "slab", "--script", "script.txt", "--window-width", "1280", "--window-height", "860"])
        first = d.wait_lines(1)[0]
        # Open: the folder typed into the path field, the row clicked, Return (keyboard).
        d.menu("Open...")
        d.type_into("##folder", data)
        d.click("p.json##row")
        d.key("Return")
        d.flag("opened.flag")
        lines = d.wait_lines(3)
        opened, grown = lines[1], lines[2]
        log(f"started on {first['volume']!r}; after the dialog: {opened['volume']!r} ({opened['status']!r})")
        if not (opened["volume"] != first["volume"] and "p.json" in opened["status"]):
            fails.append("the phantom session did not open through the dialog")
        # Export: the browser in save mode, in the folder it was last in; a name typed, Return.
        d.menu("Export seedling mask...")
        d.type_into("##name", "mask.nii.gz")
        d.flag("exported.flag")
        exported = d.wait_lines(4)[3]
        log(f"export: {exported['status']!r}")
        d.menu("Screenshot of the live image...")
        d.type_into("##name", "live.png")
        d.flag("shot.flag")
        shot = d.wait_lines(5)[4]
        log(f"screenshot: {shot['status']!r}")
        # Save as onto the read-only folder: browse there by the path field, then name it.
        d.menu("Save as...")
        d.type_into("##folder", ro)
        d.type_into("##name", "s.json")
        d.flag("readonly.flag")
        readonly = d.wait_lines(6)[5]
        log(f"save onto a read-only folder: {readonly['status']!r}")
        if not (readonly["status"].startswith("save failed") and ("read-only" in readonly["status"]
                                                                  or "ermission" in readonly["status"])
                and readonly["volume"] == opened["volume"] and readonly["dirty"]):
            fails.append("a save onto a read-only folder did not say why, or lost the scene or its unsaved state")
        if os.listdir(ro):
            fails.append(f"the read-only folder holds {os.listdir(ro)}")
        d.key("Escape")  # the dialog stayed open? (it closes on a choice; Escape is harmless then)
        dirty_title = d.title()
        d.key("ctrl+shift+s")  # the shortcut opens the same dialog as File > Save as...
        d.type_into("##folder", data)
        d.type_into("##name", "saved")
        d.flag("saved.flag")
        saved = d.wait_lines(7)[6]
        clean_title = d.title()
        log(f"save as: {saved['status']!r}; title {dirty_title!r} -> {clean_title!r}")
        if not (os.path.exists(os.path.join(data, "saved.json")) and not saved["dirty"]):
            fails.append("Save as did not write saved.json (the .json added) or left the session unsaved")
        if not (dirty_title.endswith("*") and clean_title == "Seedlings - saved.json"):
            fails.append(f"the title does not mark unsaved changes: {dirty_title!r}, then {clean_title!r}")
        # Save as onto the file just saved: the browser asks; "keep it" keeps it, "overwrite" writes.
        path = os.path.join(data, "saved.json")
        os.utime(path, (1, 1))
        d.menu("Save as...")
        d.type_into("##name", "saved.json")
        d.click("keep it")
        kept = os.stat(path).st_mtime == 1
        d.type_into("##name", "saved.json")
        d.click("overwrite")
        d.settle(6)
        written = os.stat(path).st_mtime > 1
        d.flag("overwrite.flag")
        log(f"overwrite question: kept on 'keep it' {kept}, written on 'overwrite' {written}")
        if not (kept and written):
            fails.append("Save as onto an existing file did not ask, or did not follow the answer")
        if args.xdnd:
            for n, name in enumerate(("mask.nii.gz", "no-such-file.nii.gz")):
                if n == 1:
                    d.wait_lines(8)  # the first drop opened (or failed) before the second
                r = subprocess.run([args.xdnd, str(d.window), str(d.origin[0] + 640), str(d.origin[1] + 430),
                                    os.path.join(data, name)], env=env, capture_output=True, text=True, timeout=30)
                log(f"xdnd_drop {name}: {(r.stdout + r.stderr).strip()}")
                if r.returncode != 0:
                    fails.append(f"the XDND drop of {name} was not finished by the workbench")
                d.flag(f"drop{n}.flag")
        lines = d.wait_lines(9)
        dropped, missing = lines[7], lines[8]
        log(f"dropped the mask: {dropped['volume']!r}; dropped a missing file: {missing['status']!r}")
        if not dropped["status"].startswith("opened") or "mask.nii.gz" not in dropped["status"]:
            fails.append("dropping the mask did not open it")
        volume_title = d.title()
        log(f"title with a volume open: {volume_title!r}")
        # The script goes on opening the oblique volume and setting its camera meanwhile, which may
        # already mark it unsaved (" *"): the file Save points at is what is checked here.
        if volume_title.removesuffix(" *") != "Seedlings - session.json":
            fails.append("after opening a volume, Save still points at the earlier session file")
        if not (missing["status"].startswith("open failed") and missing["volume"] == dropped["volume"]):
            fails.append("dropping a missing file did not say why or lost the scene")
        oblique = d.wait_lines(10)[9]
        log(f"oblique volume: {oblique['status']!r}")
        code = d.proc.wait(timeout=60)
        if code != 0:
            fails.append(f"exit code {code}")
    finally:
        if d.proc and d.proc.poll() is None:
            d.proc.kill()
        if mounted:
            subprocess.run(["umount", "-l", ro], check=False)

    # The mask: nibabel against `info` of the session, the saved session's shown voxels, and the
    # CLI's own mask of the same session (grow --steps 1: nothing grows past the saved timelines).
    mask, grown_json = os.path.join(data, "mask.nii.gz"), os.path.join(tmp, "grown.json")
    info = os.path.join(tmp, "info.json")
    with open(info, "w") as f:
        subprocess.run([cli, "info", os.path.join(data, "p.json"), "--json"], stdout=f, check=True)
    subprocess.run([cli, "grow", grown_json, "--steps", "1", "--mask", os.path.join(tmp, "cli_mask.nii.gz")],
                   cwd=tmp, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    r = subprocess.run([args.python, "-c", NIBABEL_CHECK, mask, info, grown_json,
                        os.path.join(tmp, "cli_mask.nii.gz")], capture_output=True, text=True)
    if r.returncode != 0:
        fails.append("nibabel could not read the mask: " + r.stderr.strip()[-400:])
    else:
        m = json.loads(r.stdout)
        log(f"mask in nibabel: {m}")
        labels = {int(k): v for k, v in m["labels"].items()}
        shown = m["shown"]
        if not (m["dims_ok"] and m["affine_max_delta"] < 1e-4 and m["dtype"] == "uint8"):
            fails.append("the mask is not on the phantom's grid and affine")
        if sorted(labels) != list(range(len(shown) + 1)) or labels.get(1) != shown[0] or \
                not (0 < labels.get(2, 0) <= shown[1]):
            fails.append(f"labels {labels} do not match the seedlings' shown voxels {shown}")
        if not m["same_as_cli"]:
            fails.append("the GUI's mask differs from seedlings-cli grow --mask of the saved session")
    r = subprocess.run([args.python, "-c", OBLIQUE_CHECK, os.path.join(data, "oblique.nii.gz"),
                        os.path.join(data, "oblique_mask.nii.gz")], capture_output=True, text=True)
    if r.returncode != 0:
        fails.append("nibabel could not read the oblique mask: " + r.stderr.strip()[-400:])
    else:
        o = json.loads(r.stdout)
        log(f"oblique mask in nibabel: {o}")
        if not (o["same_shape"] and o["affine_max_delta"] < 1e-4 and o["labelled"] >= 0.5 * o["blob"]
                and o["labelled_outside_blob"] == 0):
            fails.append("the oblique volume's mask is not on its grid, affine and blob")
    cli_png = os.path.join(tmp, "cli.png")
    subprocess.run([cli, "render", grown_json, "-o", cli_png], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    ae = subprocess.run(["compare", "-metric", "AE", os.path.join(data, "live.png"), cli_png, "null:"],
                        capture_output=True, text=True).stderr.split()
    log(f"screenshot vs seedlings-cli render: {ae[0] if ae else '?'} pixels differ")
    if not ae or ae[0] != "0":
        fails.append("the screenshot differs from seedlings-cli render of the saved session")
    recent = json.load(open(os.path.join(tmp, "config", "recent.json")))["recent"]
    log(f"recent: {recent}")
    for name in ("saved.json", "p.json", "mask.nii.gz"):
        if os.path.join(data, name) not in recent:
            fails.append(f"{name} is not in the recent list")
    return fails


def main():
    p = test_arguments(__doc__, "a python3 with nibabel (Debian's)")
    p.add_argument("--xdnd", help="the xdnd_drop helper (tests/tools/xdnd_drop.cpp): real drops, else a script hook")
    args = p.parse_args()
    skip = missing(("Xvfb", "xdotool", "compare"), args.python, ("nibabel",))
    if skip:
        return skip
    args.seedlings, args.cli = os.path.abspath(args.seedlings), os.path.abspath(args.cli)
    return run_with_xvfb(args, "seedlings-files-", run, "files")

if __name__ == "__main__":
    sys.exit(main())

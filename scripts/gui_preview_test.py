#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The live image while the sample cache builds, under Xvfb with real X input (xdotool).

A 256x256 phantom session; SEEDLINGS_TEST_BUILD_ROW_MS slows each cache row down (the build's
threads sleep after each row), so a build lasts a few seconds. The script saves the live
texture once the build is a third done (wait-preview), again when it is over, then turns the
camera (a rebuild by itself) and saves the live texture a fifth of the way into that build;
there the test clicks the Session panel's "cancel" and the live texture is saved once more.

Checks: while the first build runs, the live image is the build's progressive image (the status
says how many rows are done, more than the coarsest pass and fewer than all); it already holds
non-background pixels over most of the area the final image covers; the rows done first (the
coarse-to-fine order, less the rows other threads may still have in flight) equal
`seedlings-cli render` of the session. The final live image equals that render. Into the second
build the done rows equal the render of the turned session, not the old image; cancelled, the
live image is the one from before that build again. Exit 77 (skipped) without Xvfb, xdotool or
a python3 with numpy and PIL.
"""
import json
import os
import subprocess
import sys

from gui_driver import SCALE, log, missing, run_with_xvfb, test_arguments

# Sleep per row: 256 rows on 2 threads, about 4 s a build, so the click on cancel lands inside
# one (stretched by GUI_TIME_SCALE like every wait: slower frames, a slower driver).
ROW_MS = 30 * SCALE

# Image checks with numpy (Debian's python3): prints a JSON summary.
ANALYSE = r"""
import json, sys
import numpy as np
from PIL import Image
d = json.loads(sys.argv[1])
def load(name):
    return np.asarray(Image.open(name).convert("RGB")).astype(int)
def order(h):  # coarseToFineRows (engine/render/sample_cache.cpp)
    return list(range(0, h, 16)) + [y for y in range(h) if y % 16]
out = {}
for early, ref, rows in d["pairs"]:
    e, r = load(early), load(ref)
    h = r.shape[0]
    first = order(h)[:max(0, rows - d["inFlight"])]
    diff = np.abs(e - r).max(axis=(1, 2))  # per row, 8-bit units
    covered = (r.max(axis=2) > 0).sum()
    out[early + " vs " + ref] = {"rows_checked": len(first),
                  "max_diff_first_rows": int(diff[first].max()) if first else None,
                  "max_diff": int(diff.max()),
                  "exact_rows": int((diff == 0).sum()),
                  "non_background": int((e.max(axis=2) > 0).sum()),
                  "reference_non_background": int(covered)}
for a, b in d["same"]:
    out[a + " vs " + b] = int(np.abs(load(a) - load(b)).max())
print(json.dumps(out))
"""

SCRIPT = """wait-preview 0.33 {w}
save-live-image early.png
print-status
wait-idle {w}
save-live-image final.png
print-status
set /camera/azimuthDeg 60
wait-preview 0.2 {w}
save-live-image early_turned.png
print-status
wait-file cancelled.flag {w}
wait-frames 20
save-live-image cancelled.png
print-status
save-session turned.json
quit
"""


def run(args, tmp, d):
    fails = []
    cli = args.cli
    subprocess.run([cli, "session", os.path.join(args.src, "assets/sessions/phantom.json"), "--set",
                    "/camera/width=256", "--set", "/camera/height=256", "-o", os.path.join(tmp, "s.json")],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([cli, "render", os.path.join(tmp, "s.json"), "-o", os.path.join(tmp, "cli.png")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    w = int(120 * SCALE)
    open(os.path.join(tmp, "script.txt"), "w").write(SCRIPT.format(w=w))
    d.env["SEEDLINGS_TEST_BUILD_ROW_MS"] = str(ROW_MS)
    d.launch([args.seedlings, "s.json", "--script", "script.txt"])
    early = d.wait_lines(1)[0]
    log(f"while the first build runs: {early['livePreviewRows']} rows done, build {early['buildFraction']:.2f}")
    if not early["building"] or not 16 <= early["livePreviewRows"] < 256:
        fails.append(f"the early live image is not a progressive one: {early}")
    turned = d.wait_lines(3)[2]
    # Into the second build: cancel it with the real mouse.
    d.click("cancel")
    d.flag("cancelled.flag")
    lines = d.wait_lines(4)
    final, cancelled = lines[1], lines[3]
    log(f"into the turned build: {turned['livePreviewRows']} rows done; after cancel: {cancelled['error']!r}")
    if not turned["building"] or not 16 <= turned["livePreviewRows"] < 256:
        fails.append(f"the turned build's live image is not a progressive one: {turned}")
    if final["building"] or final["livePreviewRows"] != 0:
        fails.append(f"the final image is still a preview: {final}")
    if cancelled["building"] or cancelled["error"] != "cache build cancelled" or cancelled["livePreviewRows"] != 0:
        fails.append(f"the cancel did not stop the build and restore a final image: {cancelled}")
    code = d.proc.wait(timeout=60 * SCALE)
    if code != 0:
        fails.append(f"the workbench exited with {code}")
    subprocess.run([cli, "render", os.path.join(tmp, "turned.json"), "-o", os.path.join(tmp, "cli_turned.png")],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    in_flight = os.cpu_count() or 2  # rows other threads may still have in flight at a snapshot
    spec = {"inFlight": in_flight,
            "pairs": [["early.png", "cli.png", early["livePreviewRows"]],
                      ["early_turned.png", "cli_turned.png", turned["livePreviewRows"]],
                      ["early_turned.png", "final.png", 0]],
            "same": [["final.png", "cli.png"], ["cancelled.png", "final.png"]]}
    r = subprocess.run([args.python, "-c", ANALYSE, json.dumps(spec)], cwd=tmp, capture_output=True, text=True)
    if r.returncode != 0:
        return fails + ["image analysis failed: " + r.stderr.strip()[-400:]]
    m = json.loads(r.stdout)
    log(json.dumps(m, indent=1))
    e, t = m["early.png vs cli.png"], m["early_turned.png vs cli_turned.png"]
    # 2/255: the texture path's rounding, as in gui_test.sh (8-bit both ways; today exact).
    if e["rows_checked"] < 16 or e["max_diff_first_rows"] > 2:
        fails.append("the early live image's finished rows differ from seedlings-cli render")
    if e["non_background"] < 0.8 * e["reference_non_background"]:
        fails.append("the early live image does not yet cover the picture")
    if t["rows_checked"] < 16 or t["max_diff_first_rows"] > 2:
        fails.append("the turned build's finished rows differ from seedlings-cli render of the turned session")
    if m["early_turned.png vs final.png"]["max_diff"] < 64:
        fails.append("the turned build's live image is still the old view's image")
    if m["final.png vs cli.png"] > 2:
        fails.append("the final live image differs from seedlings-cli render")
    if m["cancelled.png vs final.png"] != 0:
        fails.append("after the cancel the live image is not the one from before the build")
    return fails


def main():
    p = test_arguments(__doc__, "a python3 with numpy and PIL (Debian's)")
    args = p.parse_args()
    skip = missing(python=args.python, modules=("numpy", "PIL"))
    if skip:
        return skip
    args.seedlings, args.cli = os.path.abspath(args.seedlings), os.path.abspath(args.cli)
    return run_with_xvfb(args, "seedlings-preview-", run, "preview")


if __name__ == "__main__":
    sys.exit(main())

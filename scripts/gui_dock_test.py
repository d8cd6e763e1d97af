#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Docking the workbench's panels under Xvfb with real X input (xdotool), as a user would.

Run 1 (a fresh config folder): the panels start in their default columns. Drag the Matte header
onto the right column, above Priority; drag the Seedling playback header onto the Session panel
(a tab beside it); hide Priority from the View menu; widen the left column by its splitter; quit
by File > Quit. Run 2 (the same config folder): the layout is as it was left (Matte right above
Cache statistics, Session and Seedling playback tabs in one row with playback the active one,
Priority gone, the left column wider); then both right panels are dragged into the left column
(the right column collapses) and Matte onto the centre's right edge (the right column is back);
View > Reset layout restores the defaults (on screen and in layout.json); quit. Run 3 starts on a
layout file from before docking (its widths and View ticks apply), runs 4 and 5 on broken ones
(defaults for the broken parts). Every drag is a
mousedown, several mousemoves a frame or more apart, and a mouseup (ImGui 1.86 reads the mouse
once a frame). Positions come from the widget dump (--dump-widgets); layout.json is read too.
Exit 77 (skipped) without Xvfb or xdotool. Standard library only.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from gui_driver import SCALE, Driver, missing
from gui_xvfb import start_xvfb


def pause(seconds):
    """An xdotool sleep, stretched by GUI_TIME_SCALE."""
    return f"{seconds * SCALE:.2f}"


COLUMN_PANELS = ["Session", "Transfer function", "Matte", "Priority", "Seedling playback", "Cache statistics"]
DEFAULT = {"left": ["Session", "Transfer function", "Matte"], "right": ["Priority", "Seedling playback",
                                                                        "Cache statistics"]}


def log(*a):
    print(*a, flush=True)


class Workbench(Driver):
    """One run of the workbench on the slab scene, in `tmp`, with the config folder of `env`."""

    def __init__(self, args, tmp, env, run):
        super().__init__(tmp, env)  # xdo, read and settle are the driver's (scripts/gui_driver.py)
        self.args = args
        self.dump = os.path.join(tmp, f"widgets{run}.json")
        self.stderr = open(os.path.join(tmp, f"stderr{run}.txt"), "w")
        self.proc = subprocess.Popen([args.seedlings, "slab", "--dump-widgets", self.dump, "--window-width", "1280",
                                      "--window-height", "860"], cwd=tmp, env=env, stdout=subprocess.DEVNULL,
                                     stderr=self.stderr)
        start = time.time()
        while self.read() is None:
            if self.proc.poll() is not None or time.time() - start > 60:
                raise RuntimeError(f"the workbench did not start (run {run})")
            time.sleep(0.1)
        wid = subprocess.run(["xdotool", "search", "--sync", "--name", "^Seedlings"], env=env, capture_output=True,
                             text=True, timeout=60).stdout.split()
        geo = subprocess.run(["xdotool", "getwindowgeometry", "--shell", wid[0]], env=env, capture_output=True,
                             text=True).stdout
        kv = dict(l.split("=", 1) for l in geo.split() if "=" in l)
        self.origin = (int(kv.get("X", 0)), int(kv.get("Y", 0)))
        self.xdo("windowfocus", wid[0])
        # A first click on the menu bar's empty middle, as a user's first click focuses a new
        # window: without it, the first drag's press was seen landing on no item (ASan build,
        # 1 run in 3; Xvfb has no window manager to give the window the focus).
        self.xdo("mousemove", *self.screen(640, 5))
        self.settle(2)
        self.xdo("click", 1)
        self.settle(10)

    def items(self, label, window=None):
        d = self.settle(1)
        return [i for i in d["items"] if i["label"] == label and (window is None or i["window"].startswith(window))]

    def rect(self, label, window=None):
        hits = self.items(label, window)
        if not hits:
            raise RuntimeError(f"no {label!r} on screen")
        return hits[-1]["rect"]

    def screen(self, x, y):
        return int(self.origin[0] + x), int(self.origin[1] + y)

    def click(self, label, window=None, settle=True):
        r = self.rect(label, window)
        x, y = self.screen(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]))
        self.xdo("mousemove", x, y, "sleep", pause(0.15), "mousedown", 1, "sleep", pause(0.15), "mouseup", 1)
        return self.settle() if settle else None

    def drag(self, fx, fy, tx, ty, steps=8):
        """A user's drag: press, move a frame or more per step, hold on the target, release. Each
        step waits for frames drawn after it (ImGui takes the press where the mouse is in the
        first frame that sees it; a sanitizer build's frame can outlast a fixed pause)."""
        self.xdo("mousemove", *self.screen(fx, fy))
        self.settle(2)
        self.xdo("mousedown", 1)
        self.settle(2)
        for k in range(1, steps + 1):
            self.xdo("mousemove", *self.screen(fx + (tx - fx) * k / steps, fy + (ty - fy) * k / steps))
            self.settle(1)
        self.settle(4)
        self.xdo("mouseup", 1)
        self.settle(2)
        self.xdo("mousemove", *self.screen(640, 5))
        return self.settle(6)

    def drag_header(self, label, tx, ty):
        r = self.rect(label)
        return self.drag(0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]), tx, ty)

    def menu(self, menu, item):
        self.click(menu, window="Seedlings")
        return self.click(item, window="##Menu")

    def columns(self):
        """What the dump shows: {"left": [titles top to bottom], "right": [...]} (tabs of one row in
        their order), the rows of tabs, and each column window's rectangle."""
        d = self.settle(1)
        out, rows, rects = {}, {}, {}
        for side in ("left", "right"):
            prefix = f"Seedlings/{side}_"
            hits = sorted((i for i in d["items"] if i["label"] in COLUMN_PANELS and i["window"].startswith(prefix)),
                          key=lambda i: (round(i["rect"][1]), i["rect"][0]))
            out[side] = [i["label"] for i in hits]
            by_row = {}
            for i in hits:
                by_row.setdefault(round(i["rect"][1]), []).append(i["label"])
            rows[side] = [r for r in by_row.values() if len(r) > 1]
            rects[side] = next((w["rect"] for w in d["windows"] if w["name"].startswith(prefix)), None)
        return out, rows, rects

    def quit(self):
        self.click("File", window="Seedlings")
        self.click("Quit", window="##Menu", settle=False)
        code = self.proc.wait(timeout=60)
        if code != 0:
            raise RuntimeError(f"the workbench exited with {code}")


def check(fails, what, ok):
    log(("ok   " if ok else "FAIL ") + what)
    if not ok:
        fails.append(what)


def run(args, tmp, env):
    fails = []
    layout_file = os.path.join(tmp, "config", "layout.json")
    wb = Workbench(args, tmp, env, 1)
    try:
        cols, rows, rects = wb.columns()
        log(f"run 1 at start: {cols}")
        check(fails, "the panels start in their default columns", cols == DEFAULT and not rows[
            "left"] and not rows["right"])
        # Matte onto the right column, just above Priority (the upper edge of Priority's header).
        pr = wb.rect("Priority", "Seedlings/right_")
        wb.drag_header("Matte", 0.5 * (pr[0] + pr[2]), pr[1] + 3)
        cols, rows, rects = wb.columns()
        log(f"after dragging Matte above Priority: {cols}")
        check(fails, "Matte moved to the right column above Priority",
              cols["left"] == ["Session", "Transfer function"] and cols["right"][:2] == ["Matte", "Priority"])
        # Seedling playback onto the middle of the Session panel: a tab beside it.
        se, tf = wb.rect("Session", "Seedlings/left_"), wb.rect("Transfer function", "Seedlings/left_")
        wb.drag_header("Seedling playback", 0.5 * (se[0] + se[2]), 0.5 * (se[1] + tf[1]))
        cols, rows, rects = wb.columns()
        log(f"after dragging Seedling playback onto Session: {cols}, tab rows {rows}")
        check(fails, "Seedling playback became a tab beside Session",
              rows["left"] == [["Session", "Seedling playback"]] and "Seedling playback" not in cols["right"])
        check(fails, "its tab is the one shown (Session's open field is not drawn)",
              not wb.items("##open", "Seedlings/left_"))
        # Priority hidden from the View menu.
        wb.menu("View", "Priority")
        cols, rows, rects = wb.columns()
        log(f"after View > Priority: {cols}")
        check(fails, "View > Priority hid it", "Priority" not in cols["left"] + cols["right"])
        # The left column 60 px wider by its splitter.
        width_before = rects["left"][2] - rects["left"][0]
        sp = wb.rect("##split-left")
        cx, cy = 0.5 * (sp[0] + sp[2]), 0.5 * (sp[1] + sp[3])
        wb.drag(cx, cy, cx + 60, cy, steps=6)
        cols, rows, rects = wb.columns()
        width_after = rects["left"][2] - rects["left"][0]
        log(f"left column {width_before:.0f} -> {width_after:.0f} px")
        check(fails, "the splitter widened the left column by 60 px (+-3)", abs(width_after - width_before - 60) <= 3)
        saved_mid = json.load(open(layout_file)) if os.path.exists(layout_file) else {}
        check(fails, "the layout file was written on the change, before quitting",
              saved_mid.get("dock", {}).get("hidden") == ["Priority"])
        wb.quit()
    finally:
        if wb.proc.poll() is None:
            wb.proc.kill()
    saved = json.load(open(layout_file))
    log(f"layout.json after run 1: {json.dumps(saved['dock'])}, leftWidth {saved['leftWidth']}")
    check(fails, "layout.json holds the tabs with statistics active",
          {"panels": ["Session", "Seedling playback"], "active": "Seedling playback"} in saved["dock"]["left"])

    wb = Workbench(args, tmp, env, 2)
    try:
        cols, rows, rects = wb.columns()
        log(f"run 2 at start: {cols}, tab rows {rows}")
        check(fails, "after a restart: Matte still right, above Cache statistics (Priority hidden)",
              cols["right"] == ["Matte", "Cache statistics"])
        check(fails, "after a restart: Session and Seedling playback still tabs, playback shown",
              rows["left"] == [["Session", "Seedling playback"]] and not wb.items("##open", "Seedlings/left_"))
        check(fails, "after a restart: Priority still hidden", "Priority" not in cols["left"] + cols["right"])
        check(fails, "after a restart: the left column kept its width",
              abs((rects["left"][2] - rects["left"][0]) - width_after) <= 1)
        # Both right panels into the left column, above Transfer function: the right column goes.
        for label in ("Cache statistics", "Matte"):
            tf = wb.rect("Transfer function", "Seedlings/left_")
            wb.drag_header(label, 0.5 * (tf[0] + tf[2]), tf[1] + 3)
        cols, rows, rects = wb.columns()
        log(f"after dragging both right panels left: {cols}, right window {rects['right']}")
        check(fails, "the emptied right column collapsed", rects["right"] is None and cols["right"] == [])
        left = [s["panels"] for s in json.load(open(layout_file))["dock"]["left"]]
        check(fails, "the two panels are in the left column, above Transfer function (on screen and in layout.json)",
              cols["left"][2:4] == ["Cache statistics", "Matte"] and
              left == [["Session", "Seedling playback"], ["Cache statistics"], ["Matte"], ["Transfer function"]])
        # Matte onto the centre's right edge: the right column comes back with it.
        d = wb.settle(1)
        main = next(w["rect"] for w in d["windows"] if w["name"] == "Seedlings")
        ma = wb.rect("Matte", "Seedlings/left_")
        wb.drag(0.5 * (ma[0] + ma[2]), 0.5 * (ma[1] + ma[3]), main[2] - 20, 0.5 * (main[1] + main[3]))
        cols, rows, rects = wb.columns()
        log(f"after dragging Matte onto the centre's right edge: {cols}")
        check(fails, "the centre's right edge brought the right column back, with Matte",
              rects["right"] is not None and cols["right"] == ["Matte"])
        wb.menu("View", "Reset layout")
        cols, rows, rects = wb.columns()
        log(f"after View > Reset layout: {cols}")
        check(fails, "Reset layout restored the default columns", cols == DEFAULT and not rows["left"])
        check(fails, "and the default width", abs((rects["left"][2] - rects["left"][0]) - width_before) <= 1)
        wb.quit()
    finally:
        if wb.proc.poll() is None:
            wb.proc.kill()

    dock = json.load(open(layout_file))["dock"]
    check(fails, "layout.json holds the default layout after the reset",
          {side: [s["panels"] for s in dock[side]] for side in DEFAULT} ==
          {side: [[p] for p in DEFAULT[side]] for side in DEFAULT} and dock["hidden"] == [])

    # A layout file from before docking (no "dock"): its widths and View ticks still apply.
    old = {"leftWidth": 450, "rightWidth": 380, "pickerFraction": 0.5, "slicesFraction": 0.4,
           "show": {p: p != "Matte" for p in COLUMN_PANELS + ["Slice views"]}}
    with open(layout_file, "w") as f:
        json.dump(old, f)
    wb = Workbench(args, tmp, env, 3)
    try:
        cols, rows, rects = wb.columns()
        log(f"run 3 (a layout file from before docking) at start: {cols}, left column {rects['left']}")
        check(fails, "an old layout file loads: default places, Matte hidden as it said",
              cols == {"left": ["Session", "Transfer function"], "right": DEFAULT["right"]})
        check(fails, "and its left column width (450 px)", abs(rects["left"][2] - rects["left"][0] - 450) <= 1)
        wb.quit()
    finally:
        if wb.proc.poll() is None:
            wb.proc.kill()

    # Broken files: defaults for the broken parts (a duplicate, an unknown name, a column that is
    # not a list, a width that is not a number), all defaults for a file that is not JSON.
    broken = ('{"dock": {"left": [{"panels": ["Matte", "Matte", "Nope"]}], "right": 7}, "leftWidth": "wide"}',
              '{"dock": {"left": [{"panels": ["Matte"')
    want = ({"left": ["Matte", "Session", "Transfer function"], "right": DEFAULT["right"]}, DEFAULT)
    for n, (text, expected) in enumerate(zip(broken, want)):
        with open(layout_file, "w") as f:
            f.write(text)
        wb = Workbench(args, tmp, env, 4 + n)
        try:
            cols, rows, rects = wb.columns()
            log(f"run {4 + n} (layout file {text!r}) at start: {cols}")
            check(fails, f"layout file {text!r}: {expected}", cols == expected and not rows["left"] and
                  abs(rects["left"][2] - rects["left"][0] - width_before) <= 1)
            wb.quit()
        finally:
            if wb.proc.poll() is None:
                wb.proc.kill()
    return fails


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seedlings", default=os.environ.get("SEEDLINGS"))
    p.add_argument("--keep", help="copy the work folder here")
    args = p.parse_args()
    skip = missing()
    if skip:
        return skip
    if not args.seedlings:
        print("set SEEDLINGS (or --seedlings)")
        return 2
    args.seedlings = os.path.abspath(args.seedlings)
    tmp = tempfile.mkdtemp(prefix="seedlings-dock-")
    xvfb, display = start_xvfb()
    if display is None:
        print("Xvfb did not start: skipped")
        return 77
    env = dict(os.environ, DISPLAY=display, SEEDLINGS_CONFIG_DIR=os.path.join(tmp, "config"))
    try:
        fails = run(args, tmp, env)
    except (RuntimeError, OSError, subprocess.SubprocessError, ValueError, KeyError, IndexError) as e:
        fails = [f"{type(e).__name__}: {e}"]
    finally:
        xvfb.kill()
    for name in sorted(os.listdir(tmp)):
        path = os.path.join(tmp, name)
        if fails and name.startswith("stderr") and os.path.getsize(path):
            log(f"--- {name}:\n" + open(path).read().strip()[-3000:])
    if args.keep:
        shutil.copytree(tmp, args.keep, dirs_exist_ok=True)
    shutil.rmtree(tmp, ignore_errors=True)
    for f in fails:
        log("FAIL: " + f)
    if not fails:
        log("dock test passed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

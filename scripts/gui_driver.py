# SPDX-License-Identifier: MIT
"""Drives the real workbench under Xvfb with X input (xdotool), for the Python GUI tests
(gui_files_test.py, gui_first_session_test.py): finds widgets in the widget dump
(--dump-widgets), clicks, types, presses keys held over frames, and waits for the script's
print-status lines and frames."""
import json
import os
import shutil
import subprocess
import tempfile
import time

# Waits stretch by GUI_TIME_SCALE (sanitizer builds draw 5-15x slower), as in the shell tests.
SCALE = max(1.0, float(os.environ.get("GUI_TIME_SCALE", "1") or 1))


def log(*a):
    print(*a, flush=True)


class Driver:
    def __init__(self, tmp, env):
        self.tmp, self.env = tmp, env
        self.dump = os.path.join(tmp, "widgets.json")
        self.proc = None
        self.origin = (0, 0)
        self.window = 0

    def xdo(self, *words):
        subprocess.run(["xdotool", *map(str, words)], check=False, env=self.env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def read(self):
        try:
            with open(self.dump) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None

    def settle(self, frames=4, timeout=30):
        start, first = time.time(), self.read()
        base = first["frame"] if first else -1
        timeout *= SCALE
        while time.time() - start < timeout:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the workbench exited ({self.proc.returncode})")
            d = self.read()
            if d and d["frame"] >= base + 2 + frames:
                return d
            time.sleep(0.03)
        raise RuntimeError("the workbench drew no frames")

    def find(self, label, timeout=20, window=None):
        """The rectangle of the newest item labelled `label` (optionally in a window whose name has `window`)."""
        start = time.time()
        while time.time() - start < timeout:
            d = self.settle(1)
            hits = [i for i in d["items"] if i["label"] == label and (window is None or window in i["window"])]
            if hits:
                r = hits[-1]["rect"]
                return (0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]))
        labels = sorted({i["label"] for i in (self.read() or {"items": []})["items"]})
        raise RuntimeError(f"no item {label!r} on screen; labels seen: {labels[:80]}")

    def click(self, label, window=None):
        x, y = self.find(label, window=window)
        sx, sy = int(self.origin[0] + x), int(self.origin[1] + y)
        self.xdo("mousemove", sx, sy, "sleep", "0.05", "mousedown", 1, "sleep", "0.08", "mouseup", 1)
        return self.settle()

    def type_into(self, label, text):
        """Clicks a text field (the click selects all of it), types `text` over it, presses Return."""
        self.click(label)
        self.xdo("type", "--delay", "15", text)
        self.settle(2)
        return self.key("Return")

    def key(self, k):
        # Held over a few frames: ImGui 1.86 reads key state once a frame, so a shorter tap is lost.
        keys = k.split("+")
        self.xdo(*[w for key in keys for w in ("keydown", key)], "sleep", "0.15",
                 *[w for key in reversed(keys) for w in ("keyup", key)])
        return self.settle()

    def menu(self, item):
        self.click("File", window="Seedlings")
        return self.click(item)

    def wait_lines(self, n, timeout=240):
        """Until the script printed n status lines; returns them parsed."""
        path = os.path.join(self.tmp, "status.json")
        start = time.time()
        timeout *= SCALE
        while time.time() - start < timeout:
            if self.proc.poll() is not None and self.proc.returncode != 0:
                raise RuntimeError(f"the workbench exited ({self.proc.returncode})")
            lines = [json.loads(l) for l in open(path) if l.startswith("{")] if os.path.exists(path) else []
            if len(lines) >= n:
                return lines
            time.sleep(0.1)
        raise RuntimeError(f"the script printed fewer than {n} status lines in {timeout} s")

    def flag(self, name):
        open(os.path.join(self.tmp, name), "w").close()

    def title(self):
        r = subprocess.run(["xdotool", "search", "--name", "^Seedlings", "getwindowname"], env=self.env,
                           capture_output=True, text=True)
        return r.stdout.strip()

    def launch(self, argv):
        """Starts the workbench (argv: the binary and its arguments; --dump-widgets is added) in
        the test folder, status lines to status.json, and finds and focuses its window."""
        self.proc = subprocess.Popen(argv + ["--dump-widgets", self.dump], cwd=self.tmp, env=self.env,
                                     stdout=open(os.path.join(self.tmp, "status.json"), "w"),
                                     stderr=open(os.path.join(self.tmp, "stderr.txt"), "w"))
        wid = subprocess.run(["xdotool", "search", "--sync", "--name", "^Seedlings"], env=self.env,
                             capture_output=True, text=True, timeout=60).stdout.split()
        if wid:
            self.window = int(wid[0])
            geo = subprocess.run(["xdotool", "getwindowgeometry", "--shell", wid[0]], env=self.env,
                                 capture_output=True, text=True).stdout
            kv = dict(l.split("=", 1) for l in geo.split() if "=" in l)
            self.origin = (int(kv.get("X", 0)), int(kv.get("Y", 0)))
            self.xdo("windowfocus", wid[0])

    def rect(self, label, window=None, timeout=20):
        """The newest item labelled `label`: (x0, y0, x1, y1) in window pixels."""
        start = time.time()
        while time.time() - start < timeout:
            d = self.settle(1)
            hits = [i for i in d["items"] if i["label"] == label and (window is None or window in i["window"])]
            if hits:
                return hits[-1]["rect"]
        raise RuntimeError(f"no item {label!r} on screen")

    def drag(self, start, end, button=1, steps=6):
        """A press at `start`, moves in steps, a release at `end` (window pixels)."""
        sx, sy = int(self.origin[0] + start[0]), int(self.origin[1] + start[1])
        ex, ey = int(self.origin[0] + end[0]), int(self.origin[1] + end[1])
        words = ["mousemove", sx, sy, "sleep", "0.2", "mousedown", button, "sleep", "0.15"]
        for k in range(1, steps + 1):
            words += ["mousemove", sx + (ex - sx) * k // steps, sy + (ey - sy) * k // steps, "sleep", "0.1"]
        self.xdo(*words, "sleep", "0.15", "mouseup", button, "sleep", "0.1")
        return self.settle()

    def click_at(self, x, y, button=1):
        self.xdo("mousemove", int(self.origin[0] + x), int(self.origin[1] + y), "sleep", "0.2", "mousedown", button,
                 "sleep", "0.12", "mouseup", button, "sleep", "0.1")
        return self.settle()


def test_arguments(doc, python_help, src=True):
    """The arguments every workbench test takes: the two binaries (default: $SEEDLINGS,
    $SEEDLINGS_CLI), the python that checks the outputs, the source tree (src) and --keep.
    Returns the parser, for a test to add its own."""
    import argparse
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--seedlings", default=os.environ.get("SEEDLINGS"))
    p.add_argument("--cli", default=os.environ.get("SEEDLINGS_CLI"))
    p.add_argument("--python", default="/usr/bin/python3", help=python_help)
    if src:
        p.add_argument("--src", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    p.add_argument("--keep", help="copy the work folder here")
    return p


def missing(tools=("Xvfb", "xdotool"), python=None, modules=()):
    """What a GUI test needs and the machine lacks: prints it and returns 77 (ctest's skip code),
    or None when everything is there. `modules` are imported by the `python` interpreter."""
    for tool in tools:
        if not shutil.which(tool):
            print(f"{tool} missing: skipped")
            return 77
    if modules:
        code = "import " + ", ".join(modules)
        if subprocess.run([python, "-c", code], capture_output=True).returncode != 0:
            print(f"{python} has no {' or '.join(modules)}: skipped")
            return 77
    return None


def run_with_xvfb(args, prefix, body, name, screen="1280x860x24"):
    """The frame of a test: a fresh folder, an Xvfb on a free display, a Driver; `body(args, tmp,
    driver)` returns the failures. The workbench is killed if still running; on failure its
    stderr and status lines are printed; args.keep (if set) gets a copy of the folder. Returns
    the exit code: 0 passed, 1 failed, 77 skipped (no Xvfb)."""
    from gui_xvfb import start_xvfb
    tmp = tempfile.mkdtemp(prefix=prefix)
    xvfb, display = start_xvfb(screen)
    if display is None:
        print("Xvfb did not start: skipped")
        return 77
    env = dict(os.environ, DISPLAY=display, SEEDLINGS_CONFIG_DIR=os.path.join(tmp, "config"))
    d = Driver(tmp, env)
    try:
        fails = body(args, tmp, d)
    except (RuntimeError, OSError, subprocess.SubprocessError, ValueError, KeyError, IndexError) as e:
        fails = [f"{type(e).__name__}: {e}"]
    finally:
        if d.proc and d.proc.poll() is None:
            d.proc.kill()
        xvfb.kill()
    for log_name in ("stderr.txt", "status.json"):
        path = os.path.join(tmp, log_name)
        if fails and os.path.exists(path) and os.path.getsize(path):
            log(f"--- {log_name}:\n" + open(path).read().strip()[-3000:])
    if getattr(args, "keep", None):
        shutil.copytree(tmp, args.keep, dirs_exist_ok=True)
    shutil.rmtree(tmp, ignore_errors=True)
    for f in fails:
        log("FAIL: " + f)
    if not fails:
        log(f"{name} test passed")
    return 1 if fails else 0


# SPDX-License-Identifier: MIT
"""Xvfb for the Python GUI tests (gui_monkey.py, gui_files_test.py); scripts/gui_xvfb.sh is the
shell tests' twin."""
import os
import subprocess


def start_xvfb(screen="1280x860x24"):
    """Starts Xvfb on a display it picks itself (-displayfd: a fixed or random number may be
    another test's server). Returns (process, ":N"), or (process, None) when it did not start."""
    rfd, wfd = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(wfd), "-screen", "0", screen], pass_fds=(wfd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(wfd)
    with os.fdopen(rfd) as f:
        number = f.readline().strip()
    return xvfb, (":" + number if number else None)

// SPDX-License-Identifier: MIT
#pragma once
// A stderr progress bar for batch tools. The engine stays synchronous: the caller's work runs on
// one worker thread while the calling thread polls a Progress and redraws about 10 times a second.
#include <functional>
#include <string>

#include "engine/base/progress.h"

namespace seed {

// True when stderr is a terminal (bars are drawn only then).
bool progressBarWanted();

// Runs work(progress) to completion and returns when it is done. Draws
// "label [####   ] 42%  ETA 12 s" on stderr if progressBarWanted() (then on a worker thread), and
// "label [#######] 100%  in 31 s" when done; otherwise calls work on this thread.
void runWithProgressBar(const std::string& label, const std::function<void(Progress*)>& work);

// The bar's text for a fraction in [0, 1] (clamped), `width` cells wide, after `elapsedSeconds`
// (< 0: no time shown). The ETA assumes the rest goes at the mean rate so far; it is shown once
// there is something to extrapolate from (1% done and 1 s gone). `done` shows the total instead.
std::string formatProgressBar(const std::string& label, double fraction, int width = 30, double elapsedSeconds = -1,
                              bool done = false);

// "7 s", "2 min 05 s", "1 h 02 min": durations for people.
std::string durationText(double seconds);

}  // namespace seed

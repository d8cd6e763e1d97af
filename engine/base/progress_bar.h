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

// Runs work(progress) to completion and returns when it is done. Draws "label [####   ] 42%" on
// stderr if progressBarWanted() (then on a worker thread); otherwise calls work on this thread.
void runWithProgressBar(const std::string& label, const std::function<void(Progress*)>& work);

// The bar's text for a fraction in [0, 1] (clamped), `width` cells wide; for tests.
std::string formatProgressBar(const std::string& label, double fraction, int width = 30);

}  // namespace seed

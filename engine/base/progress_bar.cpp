// SPDX-License-Identifier: MIT
#include "engine/base/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

namespace seed {

bool progressBarWanted() { return isatty(fileno(stderr)) == 1; }

std::string formatProgressBar(const std::string& label, double fraction, int width) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = int(fraction * width + 1e-9);
  std::string bar = label + " [";
  bar.append(size_t(filled), '#');
  bar.append(size_t(width - filled), ' ');
  bar += "] " + std::to_string(int(fraction * 100 + 1e-9)) + "%";
  return bar;
}

void runWithProgressBar(const std::string& label, const std::function<void(Progress*)>& work) {
  Progress progress;
  if (!progressBarWanted()) {
    work(&progress);
    return;
  }
  std::atomic<bool> done{false};
  std::exception_ptr failure;  // e.g. bad_alloc: rethrown on the calling thread
  std::thread worker([&] {
    try {
      work(&progress);
    } catch (...) {
      failure = std::current_exception();
    }
    done.store(true, std::memory_order_release);
  });
  while (!done.load(std::memory_order_acquire)) {
    std::fprintf(stderr, "\r%s", formatProgressBar(label, progress.fraction.load()).c_str());
    std::fflush(stderr);
    for (int i = 0; i < 10 && !done.load(std::memory_order_acquire); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  worker.join();
  std::fprintf(stderr, "\r%s\n", formatProgressBar(label, failure ? progress.fraction.load() : 1.0).c_str());
  std::fflush(stderr);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace seed

// SPDX-License-Identifier: MIT
#include "engine/base/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <thread>

namespace seed {

bool progressBarWanted() { return isatty(fileno(stderr)) == 1; }

std::string durationText(double seconds) {
  const long long s = std::llround(std::max(0.0, seconds));
  char buf[48];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  return buf;
}

std::string formatProgressBar(const std::string& label, double fraction, int width, double elapsedSeconds, bool done) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = int(fraction * width + 1e-9);
  std::string bar = label + " [";
  bar.append(size_t(filled), '#');
  bar.append(size_t(width - filled), ' ');
  bar += "] " + std::to_string(int(fraction * 100 + 1e-9)) + "%";
  if (elapsedSeconds < 0) return bar;
  if (done) return bar + "  in " + durationText(elapsedSeconds);
  if (fraction >= 0.01 && elapsedSeconds >= 1.0)
    return bar + "  ETA " + durationText(elapsedSeconds * (1.0 - fraction) / fraction);
  return bar + "  ETA ...";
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
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (!done.load(std::memory_order_acquire)) {
    // \033[K clears what a longer previous line left (the ETA text changes length).
    std::fprintf(stderr, "\r%s\033[K", formatProgressBar(label, progress.fraction.load(), 30, elapsed()).c_str());
    std::fflush(stderr);
    for (int i = 0; i < 10 && !done.load(std::memory_order_acquire); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  worker.join();
  std::fprintf(stderr, "\r%s\033[K\n",
               formatProgressBar(label, failure ? progress.fraction.load() : 1.0, 30, elapsed(), !failure).c_str());
  std::fflush(stderr);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace seed

// SPDX-License-Identifier: MIT
// The compositor's whole-image loop alone, for tuning it: builds a session's cache once, then
// times Compositor::compositeAll for each of its transfer functions, many times, and prints the
// median and the quartiles (ms) with the samples visited. Compare two builds by running them
// alternately (docs/benchmarks.md): this VM's speed drifts by more than most changes.
//   compositor_loop assets/sessions/ch2.json [--repeats 301] [--threads 2]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/render/compositor.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"

int main(int argc, char** argv) {
  using namespace seed;
  std::string input;
  int repeats = 301, threads = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      input = argv[i];
  }
  if (input.empty()) {
    std::fprintf(stderr, "usage: compositor_loop SESSION [--repeats N] [--threads N]\n");
    return 2;
  }
  Result<LoadedSession> ls = openSessionOrVolume(input, {"/threads=" + std::to_string(threads)});
  if (!ls) {
    std::fprintf(stderr, "%s\n", ls.error().message().c_str());
    return 2;
  }
  const Session session = ls->session;
  Result<std::unique_ptr<Scene>> scene = Scene::create(std::move(*ls), SceneOptions{.growable = false});
  if (!scene) return 2;
  for (const auto& [name, tf] : session.transferFunctions) {
    Session edit = (*scene)->session();
    edit.activeTransferFunction = name;
    (*scene)->edit(edit);
    if (!(*scene)->update()) return 2;
    if (!(*scene)->cache()) continue;
    const Compositor c(*(*scene)->cache(), session.shading, (*scene)->mapSettings());
    Image image;
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      c.compositeAll(image, threads);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%-12s median %.3f ms  quartiles %.3f %.3f  visited %lld\n", name.c_str(), ms[ms.size() / 2],
                ms[ms.size() / 4], ms[ms.size() * 3 / 4], (long long)c.lastSamplesVisited());
  }
  return 0;
}

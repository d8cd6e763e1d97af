// SPDX-License-Identifier: MIT
#pragma once
// The SIMD targets the Highway loops (compositor_simd.h, ray_values_simd.h) were compiled for and
// this CPU runs, best first; dispatch picks the first. Tests run each against the scalar code.
#include <cstdint>
#include <string>
#include <vector>

namespace seed {

std::vector<int64_t> simdTargets();
std::string simdTargetName(int64_t target);  // "AVX3", "AVX2", "SSE4", ...
std::string simdTargetName();                // the one dispatch picks
// Restricts dispatch to one target, for every Highway loop (tests, benchmarks); 0 restores the
// automatic choice. Not thread-safe against running loops.
void forceSimdTarget(int64_t target);

}  // namespace seed

// SPDX-License-Identifier: MIT
#include "engine/render/simd_targets.h"

#include "hwy/targets.h"

namespace seed {

std::vector<int64_t> simdTargets() { return hwy::SupportedAndGeneratedTargets(); }

std::string simdTargetName(int64_t target) { return hwy::TargetName(target); }

std::string simdTargetName() {
  const std::vector<int64_t> t = simdTargets();
  return t.empty() ? "none" : simdTargetName(t.front());
}

void forceSimdTarget(int64_t target) { hwy::SetSupportedTargetsForTest(target); }

}  // namespace seed

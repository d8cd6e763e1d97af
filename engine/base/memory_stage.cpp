// SPDX-License-Identifier: MIT
#include "engine/base/memory_stage.h"

#include <atomic>
#include <exception>

namespace seed {
namespace {

thread_local MemoryStage* tInnermost = nullptr;
// The failure record is shared by all threads: runWithProgressBar and the workbench run stages
// on a worker thread and report on another. The first failure since the last report wins.
std::atomic<const char*> gFailedName{nullptr};
std::atomic<uint64_t> gFailedBudget{0};

std::string mib(uint64_t bytes) { return std::to_string((bytes + (1u << 19)) >> 20) + " MiB"; }

}  // namespace

MemoryStage::MemoryStage(const char* name, uint64_t budgetBytes) noexcept
    : name_(name),
      budgetBytes_(budgetBytes != 0 || !tInnermost ? budgetBytes : tInnermost->budgetBytes_),
      outer_(tInnermost),
      uncaught_(std::uncaught_exceptions()) {
  if (!outer_) gFailedName.store(nullptr);  // a new outermost stage: an older record is stale
  tInnermost = this;
}

MemoryStage::~MemoryStage() {
  // Left by an exception: the first (innermost) scope to unwind records itself.
  const char* none = nullptr;
  if (std::uncaught_exceptions() > uncaught_ && gFailedName.compare_exchange_strong(none, name_))
    gFailedBudget.store(budgetBytes_);
  tInnermost = outer_;
}

Error outOfMemoryError(const std::string& file) {
  const char* name = gFailedName.exchange(nullptr);
  const uint64_t budget = name ? gFailedBudget.load() : 0;
  std::string reason = "out of memory";
  if (budget > 0)
    reason += " within the memory budget of " + mib(budget) +
              " (memoryBudgetBytes): the process may allocate less (ulimit -v, cgroup); lower the budget, the "
              "volume or the image size";
  else
    reason += ": the process may allocate less than this stage needs (ulimit -v, cgroup)";
  return Error{file, name ? std::string(name) : std::string("memory"), reason};
}

}  // namespace seed

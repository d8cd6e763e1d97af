// SPDX-License-Identifier: MIT
#pragma once
// Names the pipeline stage running on this thread (sampler, vesselness, sample cache,
// checkpoints, video...), so that a std::bad_alloc caught at a front end's boundary becomes an
// Error naming the stage and the memory budget, not "out of memory" from nowhere. Scopes nest
// (the innermost names the failure) and cost two thread-local stores; no allocation. The
// failure record is process-wide, so a report on another thread than the failure still names it.
#include <cstdint>
#include <string>

#include "engine/base/result.h"

namespace seed {

class MemoryStage {
 public:
  // `name` must outlive the scope (a literal). budgetBytes 0: the enclosing stage's budget.
  explicit MemoryStage(const char* name, uint64_t budgetBytes = 0) noexcept;
  ~MemoryStage();
  MemoryStage(const MemoryStage&) = delete;
  MemoryStage& operator=(const MemoryStage&) = delete;

 private:
  const char* name_;
  uint64_t budgetBytes_;
  MemoryStage* outer_;
  int uncaught_;
};

// For a front end's catch (const std::bad_alloc&): Error{file, stage, "out of memory ..."} with
// the innermost stage an exception left (on any thread) and its budget; field "memory" when no
// stage was running. Clears the record.
Error outOfMemoryError(const std::string& file);

// A named amount of heap memory: a row of a memory table (the workbench's stats panel).
struct NamedBytes {
  std::string name;
  uint64_t bytes = 0;
  bool operator==(const NamedBytes&) const = default;
};

}  // namespace seed

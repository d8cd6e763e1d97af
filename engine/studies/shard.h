// SPDX-License-Identifier: MIT
#pragma once
// Splitting a study (tune configurations, batch items) into N shards for a cluster job array:
// shard i of N takes the items k with k % N == i. The shard comes from a flag ("i/N") or from
// Slurm's array variables; each shard writes its own folder DIR/shard-i-of-N, published
// atomically (written under a temporary name, renamed when complete), so a folder that exists is
// a complete shard and a killed shard leaves none.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/result.h"

namespace seed {

struct Shard {
  int index = 0;  // 0-based, < count
  int count = 1;  // >= 1
  bool operator==(const Shard&) const = default;
};

// "i/N" with 0 <= i < N. Errors name `flag`.
Result<Shard> parseShard(const std::string& text, const std::string& flag = "--shard");

// Environment lookup (std::getenv by default; tests pass their own). nullptr = unset.
using EnvLookup = std::function<const char*(const char*)>;

// The shard of a Slurm array task, or nullopt outside an array job (SLURM_ARRAY_TASK_ID unset).
// Count: SLURM_ARRAY_TASK_COUNT, else (MAX - MIN) / STEP + 1; index (ID - MIN) / STEP (MIN 0
// and STEP 1 when unset). So --array=0-3 and --array=1-4 both give shards 0..3 of 4; a sparse
// array (--array=1,5) is an error, not a silent gap. Errors name the variable.
Result<std::optional<Shard>> shardFromSlurm(const EnvLookup& env);

// The flag if given (it wins), else the Slurm array's shard, else nullopt (the whole study).
Result<std::optional<Shard>> resolveShard(const std::string& flag, const EnvLookup& env);
EnvLookup processEnvironment();

// "shard-002-of-004": zero-padded so folder listings sort by index.
std::string shardFolderName(const Shard& shard);
// The inverse of shardFolderName; nullopt for any other name.
std::optional<Shard> parseShardFolderName(const std::string& name);

// The shard folders under `dir` (complete ones only: temporaries are skipped), sorted by index.
struct ShardFolder {
  Shard shard;
  std::filesystem::path path;
};
std::vector<ShardFolder> listShardFolders(const std::filesystem::path& dir);

// Checks that `found` are exactly shards 0..N-1 of one N (N = `expectedCount` when > 0, else
// the N the folders name). Error: "missing shards 1, 3 of 4" (or mixed/duplicate counts).
Status checkShardsComplete(const std::vector<ShardFolder>& found, const std::filesystem::path& dir,
                           int expectedCount = 0);

// A temporary folder next to `target` (".NAME.tmp-PID", emptied), for publishFolder. Stale
// temporaries of the same target from killed runs are removed first.
Result<std::filesystem::path> makeTemporaryFolder(const std::filesystem::path& target);
// Moves the complete `temporary` folder to `target` by rename(2), replacing an older `target`.
Status publishFolder(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace seed

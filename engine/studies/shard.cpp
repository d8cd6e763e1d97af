// SPDX-License-Identifier: MIT
#include "engine/studies/shard.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace seed {
namespace {

// A whole decimal integer in [lo, hi], nothing else.
std::optional<long> parseInt(const std::string& text, long lo, long hi) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

}  // namespace

Result<Shard> parseShard(const std::string& text, const std::string& flag) {
  const size_t slash = text.find('/');
  if (slash != std::string::npos) {
    const auto i = parseInt(text.substr(0, slash), 0, INT_MAX);
    const auto n = parseInt(text.substr(slash + 1), 1, INT_MAX);
    if (i && n && *i < *n) return Shard{int(*i), int(*n)};
  }
  return Error{flag, text, "expected i/N with 0 <= i < N"};
}

Result<std::optional<Shard>> shardFromSlurm(const EnvLookup& env) {
  const char* id = env("SLURM_ARRAY_TASK_ID");
  if (!id) return std::optional<Shard>{};
  auto read = [&](const char* name, long fallback, long lo) -> Result<long> {
    const char* v = env(name);
    if (!v) return fallback;
    if (auto n = parseInt(v, lo, INT_MAX)) return *n;
    return Error{name, v, "expected an integer >= " + std::to_string(lo)};
  };
  const Result<long> task = read("SLURM_ARRAY_TASK_ID", 0, 0);
  const Result<long> lo = read("SLURM_ARRAY_TASK_MIN", 0, 0);
  const Result<long> step = read("SLURM_ARRAY_TASK_STEP", 1, 1);
  for (const Result<long>* r : {&task, &lo, &step})
    if (!*r) return r->error();
  long count = 0;
  if (env("SLURM_ARRAY_TASK_COUNT")) {
    const Result<long> c = read("SLURM_ARRAY_TASK_COUNT", 1, 1);
    if (!c) return c.error();
    count = *c;
  } else if (env("SLURM_ARRAY_TASK_MAX")) {
    const Result<long> hi = read("SLURM_ARRAY_TASK_MAX", 0, *lo);
    if (!hi) return hi.error();
    count = (*hi - *lo) / *step + 1;
  } else {
    return Error{"SLURM_ARRAY_TASK_COUNT", "", "unset (and no SLURM_ARRAY_TASK_MAX): cannot tell the shard count"};
  }
  const long offset = *task - *lo;
  if (offset < 0 || offset % *step != 0 || offset / *step >= count)
    return Error{"SLURM_ARRAY_TASK_ID", id,
                 "not in a contiguous array of " + std::to_string(count) + " tasks from " + std::to_string(*lo) +
                     " (use --array=0-" + std::to_string(count - 1) + ", or pass --shard i/N)"};
  return std::optional<Shard>{Shard{int(offset / *step), int(count)}};
}

Result<std::optional<Shard>> resolveShard(const std::string& flag, const EnvLookup& env) {
  if (!flag.empty()) {
    Result<Shard> s = parseShard(flag);
    if (!s) return s.error();
    return std::optional<Shard>{*s};
  }
  return shardFromSlurm(env);
}

EnvLookup processEnvironment() {
  return [](const char* name) -> const char* { return std::getenv(name); };
}

std::string shardFolderName(const Shard& shard) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "shard-%03d-of-%03d", shard.index, shard.count);
  return buf;
}

std::optional<Shard> parseShardFolderName(const std::string& name) {
  const std::string prefix = "shard-", mid = "-of-";
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const size_t at = name.find(mid, prefix.size());
  if (at == std::string::npos) return std::nullopt;
  const auto i = parseInt(name.substr(prefix.size(), at - prefix.size()), 0, INT_MAX);
  const auto n = parseInt(name.substr(at + mid.size()), 1, INT_MAX);
  if (!i || !n || *i >= *n) return std::nullopt;
  const Shard s{int(*i), int(*n)};
  if (shardFolderName(s) != name) return std::nullopt;  // one spelling per shard
  return s;
}

std::vector<ShardFolder> listShardFolders(const std::filesystem::path& dir) {
  std::vector<ShardFolder> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_directory(ec)) continue;
    if (auto s = parseShardFolderName(entry.path().filename().string())) out.push_back({*s, entry.path()});
  }
  std::sort(out.begin(), out.end(), [](const ShardFolder& a, const ShardFolder& b) {
    return a.shard.count != b.shard.count ? a.shard.count < b.shard.count : a.shard.index < b.shard.index;
  });
  return out;
}

Status checkShardsComplete(const std::vector<ShardFolder>& found, const std::filesystem::path& dir, int expectedCount) {
  std::set<int> counts;
  for (const ShardFolder& f : found) counts.insert(f.shard.count);
  if (counts.size() > 1) {
    std::string list;
    for (int c : counts) list += (list.empty() ? "" : ", ") + std::to_string(c);
    return Error{dir.string(), "shards", "folders of different shard counts (" + list + "): one sweep per folder"};
  }
  const int count = expectedCount > 0 ? expectedCount : counts.empty() ? 0 : *counts.begin();
  if (count == 0) return Error{dir.string(), "shards", "no shard folders (shard-III-of-NNN)"};
  if (!counts.empty() && *counts.begin() != count)
    return Error{dir.string(), "shards",
                 "folders are shards of " + std::to_string(*counts.begin()) + ", expected " + std::to_string(count)};
  std::set<int> have;
  for (const ShardFolder& f : found) have.insert(f.shard.index);
  std::string missing;
  int missingCount = 0;
  for (int i = 0; i < count; ++i)
    if (!have.count(i)) missing += (missingCount++ ? ", " : "") + std::to_string(i);
  if (missingCount)
    return Error{dir.string(), "shards",
                 std::string(missingCount == 1 ? "missing shard " : "missing shards ") + missing + " of " +
                     std::to_string(count) + " (no complete shard folder: failed or never ran)"};
  return okStatus();
}

Result<std::filesystem::path> makeTemporaryFolder(const std::filesystem::path& target) {
  const std::filesystem::path parent = target.parent_path().empty() ? "." : target.parent_path();
  const std::string stem = "." + target.filename().string() + ".tmp-";
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) return Error{parent.string(), "", "cannot create folder: " + ec.message()};
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec))
    if (entry.path().filename().string().rfind(stem, 0) == 0) std::filesystem::remove_all(entry.path(), ec);
  const std::filesystem::path tmp = parent / (stem + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp, ec);
  std::filesystem::create_directory(tmp, ec);
  if (ec) return Error{tmp.string(), "", "cannot create folder: " + ec.message()};
  return tmp;
}

Status publishFolder(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  // rename(2) cannot replace a non-empty folder: move the old one aside first, then drop it.
  const std::filesystem::path old = temporary.string() + ".old";
  if (std::filesystem::exists(target, ec)) {
    std::filesystem::rename(target, old, ec);
    if (ec) return Error{target.string(), "", "cannot replace: " + ec.message()};
  }
  std::filesystem::rename(temporary, target, ec);
  if (ec) return Error{target.string(), "", "cannot rename " + temporary.string() + ": " + ec.message()};
  std::filesystem::remove_all(old, ec);
  return okStatus();
}

}  // namespace seed

// SPDX-License-Identifier: MIT
// seedlings-cli batch: `render` and `grow` lines of a list file, run in this process through the
// same parser and entry points as typed commands (runCli), each item's output captured in its own
// folder; a summary.csv joins per-item Dice, voxels and timings. Shardable like tune.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "app/cli_commands.h"
#include "engine/studies/shard.h"

namespace seed::cli {
namespace {

namespace fs = std::filesystem;

struct BatchItem {
  int index = 0;  // 0-based among the list's items (blank and # lines are not items)
  int lineNo = 0;
  std::string line;
  std::vector<std::string> args;  // the subcommand first
};

// Shell-like words: blanks separate, '...' and "..." quote (no escapes inside '').
Result<std::vector<std::string>> splitWords(const std::string& line, const std::string& file, int lineNo) {
  std::vector<std::string> words;
  std::string word;
  bool inWord = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\r') {
      if (inWord) words.push_back(word), word.clear(), inWord = false;
    } else if (c == '\'' || c == '"') {
      const size_t end = line.find(c, i + 1);
      if (end == std::string::npos)
        return Error{file, "line " + std::to_string(lineNo), std::string("unbalanced ") + c + " quote"};
      word += line.substr(i + 1, end - i - 1);
      inWord = true;
      i = end;
    } else if (c == '\\' && i + 1 < line.size()) {
      word += line[++i];
      inWord = true;
    } else {
      word += c;
      inWord = true;
    }
  }
  if (inWord) words.push_back(word);
  return words;
}

Result<std::vector<BatchItem>> readBatchList(const std::string& file) {
  std::ifstream in(file);
  if (!in) return Error{file, "", "cannot open"};
  std::vector<BatchItem> items;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    auto words = splitWords(line, file, lineNo);
    if (!words) return words.error();
    const std::string& cmd = words->front();
    if (cmd != "render" && cmd != "grow")
      return Error{file, "line " + std::to_string(lineNo), "\"" + cmd + "\": expected render or grow"};
    if (words->size() < 2) return Error{file, "line " + std::to_string(lineNo), "no SESSION after " + cmd};
    items.push_back({int(items.size()), lineNo, line.substr(first), std::move(*words)});
  }
  if (items.empty()) return Error{file, "", "no render or grow lines"};
  return items;
}

bool hasFlag(const std::vector<std::string>& args, const std::string& flag, const std::string& alias = "") {
  for (const std::string& a : args)
    if (a == flag || a.rfind(flag + "=", 0) == 0 || (!alias.empty() && a == alias)) return true;
  return false;
}

std::string flagValue(const std::vector<std::string>& args, const std::string& flag) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == flag && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind(flag + "=", 0) == 0) return args[i].substr(flag.size() + 1);
  }
  return "";
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      out.back() += '"', ++i;
    else if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

// Runs seedlings-cli `args` in this process with stdout and stderr going to `log`.
int runCaptured(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> storage = {"seedlings-cli"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return runCli(int(storage.size()), argv.data());
  const int savedOut = ::dup(1), savedErr = ::dup(2);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
  const int code = runCli(int(storage.size()), argv.data());
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(savedOut, 1);
  ::dup2(savedErr, 2);
  ::close(savedOut);
  ::close(savedErr);
  return code;
}

constexpr const char* kSummaryHeader =
    "item,command,input,exit_code,wall_ms,voxels,dice,precision,recall,steps,grow_ms,distance_ms,composite_ms,"
    "output,line";

struct GrowTotals {
  std::string voxels, dice, precision, recall;
  long long steps = 0;
  double growMs = 0, distanceMs = 0, compositeMs = 0;
};

// The grow --csv table: the last row's voxels and scores, the per-step times summed.
std::optional<GrowTotals> readGrowCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  std::map<std::string, size_t> col;
  const std::vector<std::string> header = splitCsvLine(line);
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  GrowTotals t;
  std::vector<std::string> last;
  auto num = [&](const std::vector<std::string>& row, const char* name) {
    auto it = col.find(name);
    return it != col.end() && it->second < row.size() ? std::atof(row[it->second].c_str()) : 0.0;
  };
  while (std::getline(in, line)) {
    last = splitCsvLine(line);
    t.steps += 1;
    t.growMs += num(last, "grow_ms");
    t.distanceMs += num(last, "distance_ms");
    t.compositeMs += num(last, "composite_ms");
  }
  auto text = [&](const char* name) {
    auto it = col.find(name);
    return it != col.end() && it->second < last.size() ? last[it->second] : std::string();
  };
  t.voxels = text("voxels");
  t.dice = text("dice");
  t.precision = text("precision");
  t.recall = text("recall");
  return t;
}

// Runs `items` with their outputs under `dir` (item folders items/NNNN); writes dir/summary.csv.
// Returns the worst exit code.
int runItems(const std::vector<BatchItem>& items, const fs::path& dir, const std::string& label) {
  std::ofstream summary(dir / "summary.csv");
  summary << kSummaryHeader << "\n";
  int worst = kExitOk;
  for (const BatchItem& item : items) {
    char name[32];
    std::snprintf(name, sizeof name, "items/%04d", item.index);
    const fs::path itemDir = dir / name;
    fs::create_directories(itemDir);
    std::vector<std::string> args = item.args;
    for (std::string& a : args)  // "{dir}": this item's folder, for outputs the line names itself
      for (size_t at; (at = a.find("{dir}")) != std::string::npos;) a.replace(at, 5, itemDir.string());
    const bool grow = args[0] == "grow";
    std::string csv;
    if (grow) {
      csv = flagValue(args, "--csv");
      if (csv.empty()) args.insert(args.end(), {"--csv", (itemDir / "steps.csv").string()}), csv = args.back();
    } else if (!hasFlag(args, "--output", "-o")) {
      args.insert(args.end(), {"-o", (itemDir / "render.png").string()});
    }
    const auto t0 = std::chrono::steady_clock::now();
    const int code = runCaptured(args, itemDir / "log.txt");
    const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (code != kExitOk) worst = worst == kExitOk || worst == kExitBadInput ? code : worst;
    std::optional<GrowTotals> g;
    if (grow && code == kExitOk) g = readGrowCsv(csv);
    char times[160] = ",,,";
    if (g)
      std::snprintf(times, sizeof times, "%lld,%.3f,%.3f,%.3f", g->steps, g->growMs, g->distanceMs, g->compositeMs);
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.3f", wallMs);
    summary << item.index << "," << args[0] << "," << csvField(item.args[1]) << "," << code << "," << wall << ","
            << (g ? g->voxels : "") << "," << (g ? g->dice : "") << "," << (g ? g->precision : "") << ","
            << (g ? g->recall : "") << "," << times << "," << csvField(name) << "," << csvField(item.line) << "\n";
    std::printf("%s item %d (line %d) %s %s: exit %d, %.0f ms%s%s\n", label.c_str(), item.index, item.lineNo,
                args[0].c_str(), args[1].c_str(), code, wallMs, g && !g->dice.empty() ? ", dice " : "",
                g ? g->dice.c_str() : "");
    if (code != kExitOk) std::printf("  log: %s\n", (itemDir / "log.txt").string().c_str());
    std::fflush(stdout);
  }
  summary.close();
  if (!summary) return failWith(Error{(dir / "summary.csv").string(), "", "write failed"});
  return worst;
}

// DIR/summary.csv from the complete shard folders: every item once, in list order, each row's
// output folder made relative to DIR.
int mergeShards(const std::vector<BatchItem>& items, const BatchOptions& o) {
  const std::vector<ShardFolder> shards = listShardFolders(o.output);
  if (Status st = checkShardsComplete(shards, o.output); !st) return failWith(st.error());
  std::map<int, std::vector<std::string>> rows;
  for (const ShardFolder& f : shards) {
    std::ifstream in(f.path / "summary.csv");
    std::string line;
    if (!std::getline(in, line) || line != kSummaryHeader)
      return failWith(Error{(f.path / "summary.csv").string(), "header", "not a batch summary.csv"});
    while (std::getline(in, line)) {
      std::vector<std::string> row = splitCsvLine(line);
      if (row.size() != 15) return failWith(Error{(f.path / "summary.csv").string(), line, "expected 15 columns"});
      row[13] = (f.path.filename() / row[13]).string();
      rows[std::atoi(row[0].c_str())] = row;
    }
  }
  std::string missing, failed;
  for (const BatchItem& item : items) {
    auto it = rows.find(item.index);
    if (it == rows.end())
      missing += (missing.empty() ? "" : ", ") + std::to_string(item.index);
    else if (it->second[3] != "0")
      failed += (failed.empty() ? "" : ", ") + std::to_string(item.index);
  }
  if (!missing.empty())
    return failWith(Error{o.output, "items", "the shards hold no rows for items " + missing + " of " + o.list});
  if (rows.size() != items.size())
    return failWith(Error{o.output, "items", "the shards hold items that are not in " + o.list + " (list edited?)"});
  std::ofstream out(fs::path(o.output) / "summary.csv");
  out << kSummaryHeader << "\n";
  for (const auto& [index, row] : rows) {
    std::string line;
    for (const std::string& f : row) line += (line.empty() ? "" : ",") + csvField(f);
    out << line << "\n";
  }
  out.close();
  if (!out) return failWith(Error{o.output + "/summary.csv", "", "write failed"});
  std::printf("%zu items from %zu shards -> %s/summary.csv\n", rows.size(), shards.size(), o.output.c_str());
  if (!failed.empty()) {
    std::fprintf(stderr, "batch: items %s failed (exit codes and logs in summary.csv)\n", failed.c_str());
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

int runBatch(const BatchOptions& o) {
  Result<std::vector<BatchItem>> items = readBatchList(o.list);
  if (!items) return failWith(items.error());
  if (o.merge) {
    if (!o.shard.empty()) return failWith(Error{"--shard", o.shard, "cannot be combined with --merge"});
    return mergeShards(*items, o);
  }
  auto shard = resolveShard(o.shard, processEnvironment());
  if (!shard) return failWith(shard.error());
  if (!*shard) {
    std::error_code ec;
    fs::create_directories(o.output, ec);
    if (ec) return failWith(Error{o.output, "", "cannot create folder: " + ec.message()});
    const int code = runItems(*items, o.output, "batch");
    std::printf("%zu items -> %s/summary.csv\n", items->size(), o.output.c_str());
    return code;
  }
  // A shard: items k with k % N == i, all written into a temporary folder published whole.
  std::vector<BatchItem> mine;
  for (const BatchItem& item : *items)
    if (item.index % (*shard)->count == (*shard)->index) mine.push_back(item);
  const fs::path target = fs::path(o.output) / shardFolderName(**shard);
  auto tmp = makeTemporaryFolder(target);
  if (!tmp) return failWith(tmp.error());
  const int code = runItems(mine, *tmp, shardFolderName(**shard));
  if (Status st = publishFolder(*tmp, target); !st) return failWith(st.error());
  std::printf("%zu of %zu items -> %s/summary.csv\n", mine.size(), items->size(), target.string().c_str());
  return code;
}

}  // namespace seed::cli

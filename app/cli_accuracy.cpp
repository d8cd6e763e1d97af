// SPDX-License-Identifier: MIT
#include <cstdio>
#include <filesystem>

#include "app/cli_commands.h"
#include "engine/accuracy.h"
#include "engine/progress_bar.h"

namespace seed::cli {

int runAccuracy(const CommonOptions& o, const AccuracyCliOptions& a) {
  Result<LoadedSession> ls = openSessionOrVolume(o.input, o.sets);
  if (!ls.ok()) return failWith(ls.error());
  AccuracyOptions options;
  options.width = options.height = a.size;
  options.repeats = a.repeats;
  options.threads = ls->session.threads;
  const std::string name = a.name.empty() ? std::filesystem::path(o.input).stem().string() : a.name;
  Result<AccuracyReport> report = Error{};
  runWithProgressBar("accuracy", [&](Progress*) { report = measureAccuracy(*ls, name, options); });
  if (!report.ok()) return failWith(report.error());
  if (Status st = writeAccuracyReport(*report, a.output); !st.ok()) return failWith(st.error());
  for (const std::string& note : report->notes) std::printf("%s\n", note.c_str());
  std::printf("wrote %s/accuracy.md, accuracy.csv, error_vs_time.png, error_vs_bits.png\n", a.output.c_str());
  return kExitOk;
}

}  // namespace seed::cli

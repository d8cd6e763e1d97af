// SPDX-License-Identifier: MIT
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli_commands.h"
#include "engine/base/number_text.h"
#include "engine/base/progress_bar.h"
#include "engine/scene/dataset.h"
#include "engine/studies/accuracy.h"

namespace seed::cli {

int runAccuracy(const CommonOptions& o, const AccuracyCliOptions& a) {
  Result<LoadedSession> ls = openInput(o);
  if (!ls.ok()) return failWith(ls.error());
  if (a.apply && ls->sessionFile.empty())
    return failWith(Error{o.input, "--apply", "needs a session .json to write the choices into"});
  AccuracyOptions options;
  options.width = options.height = a.size;
  options.repeats = a.repeats;
  options.threads = ls->session.threads;
  const std::string name = a.name.empty() ? std::filesystem::path(o.input).stem().string() : a.name;
  Result<AccuracyReport> report = Error{};
  runWithProgressBar("accuracy", [&](Progress* progress) {
    options.progress = progress;
    report = measureAccuracy(*ls, name, options);
  });
  if (!report.ok()) return failWith(report.error());
  if (Status st = writeAccuracyReport(*report, a.output); !st.ok()) return failWith(st.error());
  for (const std::string& note : report->notes) std::printf("%s\n", note.c_str());
  if (a.apply) {
    // Re-read the file without --set overrides so that only the two chosen fields change.
    Result<Session> saved = loadSession(ls->sessionFile);
    if (!saved.ok()) return failWith(saved.error());
    const Sampling before = saved->sampling;
    if (!report->paretoStep.empty()) saved->sampling.stepVoxels = std::stof(report->paretoStep);
    if (!report->paretoEarlyTermination.empty())
      saved->sampling.earlyTermination = std::stof(report->paretoEarlyTermination);
    if (Status st = saveSession(*saved, ls->sessionFile); !st.ok()) return failWith(st.error());
    std::printf("applied to %s: step %s -> %s voxels, early termination %s -> %s (%s)\n",
                ls->sessionFile.string().c_str(), numberText(before.stepVoxels).c_str(),
                numberText(saved->sampling.stepVoxels).c_str(), numberText(before.earlyTermination).c_str(),
                numberText(saved->sampling.earlyTermination).c_str(),
                before == saved->sampling ? "unchanged" : "changed");
  }
  std::printf("wrote %s/accuracy.md, accuracy.csv, error_vs_time.png, error_vs_bits.png\n", a.output.c_str());
  return kExitOk;
}

}  // namespace seed::cli

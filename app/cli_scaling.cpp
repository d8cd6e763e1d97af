// SPDX-License-Identifier: MIT
#include <cstdio>

#include "app/cli_commands.h"
#include "engine/base/progress_bar.h"
#include "engine/studies/scaling.h"

namespace seed::cli {

int runScaling(const std::string& output, bool quick, bool large, int threads) {
  ScalingOptions o;
  o.threads = threads;
  if (quick) {  // seconds, for tests and smoke runs
    o.imageSizes = {32, 64, 128};
    o.volumeSizes = {24, 32, 48};
    o.seedlingSizes = {100, 200, 400};
    o.imageSize = 64;
    o.volumeSize = 32;
    o.repeats = 1;
  }
  if (large) o.volumeSizes.push_back(1024);  // a 2 GiB uint16 phantom (about 7 GiB while it is made)
  Result<ScalingReport> report = Error{};
  runWithProgressBar("scaling", [&](Progress* progress) {
    o.progress = progress;
    report = measureScaling(o);
  });
  if (!report.ok()) return failWith(report.error());
  if (Status st = writeScalingReport(*report, output); !st.ok()) return failWith(st.error());
  for (const std::string& f : report->fits) std::printf("%s\n", f.c_str());
  std::printf("wrote %s/scaling.md, scaling.csv, scaling_{image,volume,seedling}.png\n", output.c_str());
  return kExitOk;
}

}  // namespace seed::cli

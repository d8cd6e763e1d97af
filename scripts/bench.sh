#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs the benchmarks behind docs/benchmarks.md into out/bench/ (JSON per session). Medians and
# same-run ratios only; run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD_DIR:-build}/app/seedlings-cli
mkdir -p out/bench
{ nproc; lscpu | grep -E 'Model name|MHz' | head -2; } > out/bench/machine.txt
for s in phantom ch2 brainsmall; do
  # The peer comparison (issue 2) at fixed steps, early termination at 0.99 as when it was quoted.
  for step in 1 0.5; do
    "$bin" bench "assets/sessions/$s.json" --json --repeats ${REPEATS:-15} \
      --set /sampling/stepVoxels=$step --set /sampling/earlyTermination=0.99 > "out/bench/${s}_step${step}.json"
    echo "out/bench/${s}_step${step}.json"
  done
  # The session as shipped: its Pareto-chosen step and early termination (docs/accuracy.md).
  "$bin" bench "assets/sessions/$s.json" --json --repeats ${REPEATS:-15} > "out/bench/${s}_shipped.json"
  echo "out/bench/${s}_shipped.json"
done
if "$bin" bench-grow --help >/dev/null 2>&1; then
  "$bin" bench-grow assets/sessions/phantom.json --json > out/bench/phantom_grow.json
  echo out/bench/phantom_grow.json
  "$bin" bench-grow assets/sessions/phantom.json --json --set /sampling/stepVoxels=1 > out/bench/phantom_grow_step1.json
  echo out/bench/phantom_grow_step1.json
fi

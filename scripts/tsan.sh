#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ThreadSanitizer over the code that runs threads: configures ${TSAN_BUILD_DIR:-build-tsan} with
# -DSEEDLINGS_TSAN=ON (RelWithDebInfo at -O1), builds only the engine tests, the CLI and its tests
# and the workbench, then runs (see docs/robustness.md for the selection and its timing):
#   - engine_tests of everything that takes a thread count (parallelFor, sampler, cache build,
#     distance channels, growth, player, isosurface, tuning jobs, accuracy, the scene), without
#     the timing reports and the biggest floods;
#   - app_tests: the CLI grow tests (CliGrow*: growth, recording, --jobs, the two-writer race)
#     and the out-of-memory runs;
#   - gui_workbench: the Xvfb workbench test (worker thread, growth, recording, isosurface).
# Any report is an error (halt_on_error); tests/tsan.supp names what is not ours. Extra
# arguments go to every ctest run (e.g. -R Growth).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${TSAN_BUILD_DIR:-build-tsan}
start=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DSEEDLINGS_TSAN=ON >/dev/null
fi
# Also during the build: gtest_discover_tests runs the instrumented test binaries.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/tsan.supp"
targets=(engine_tests app_tests seedlings-cli)
grep -q '^seedlings:' <(ninja -C "$build" -t targets 2>/dev/null) && targets+=(seedlings)
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target "${targets[@]}"
built=$(date +%s)
status=0
# Timing reports and the biggest floods (5-12 min each under TSan, no thread the others lack)
# are left out: the selection takes about 15 test-minutes on an idle 2-core machine.
(cd "$build" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" -L unit \
  -R '^(AtomicFile|ParallelFor|Sampler|SampleCache|CachePreview|RayValuesSimd|SimdTargets|ShadingLut|HalfFloat|Sizes/SampleCacheViews|Compositor|Growth|Isosurface|Tuning|Accuracy|Priority|Session|VolumeIo|Scene|CliGrow|CliMemory|CliWrites)' \
  -E '(Timing|Timed|GrowthBench|CachePreviewBench|AllEligible256Cubed|TuneShards|IncrementalSeedlingDistancesMatchFromScratch)' \
  "$@") || status=$?
# The workbench test itself (not through ctest, whose 300 s timeout is for Release), its waits
# stretched 8x; exit 77 means no Xvfb here.
gui=0
# Absolute paths: the test runs them from its own temporary folder.
SEEDLINGS="$(realpath "$build/app/seedlings")" SEEDLINGS_CLI="$(realpath "$build/app/seedlings-cli")" GUI_TIME_SCALE=8 \
  bash scripts/gui_test.sh || gui=$?
if [ "$gui" = 77 ]; then
  echo "tsan: gui_workbench skipped (no Xvfb)"
elif [ "$gui" != 0 ]; then
  echo "tsan: gui_workbench failed ($gui)"
  status=1
fi
end=$(date +%s)
echo "tsan: build $((built - start)) s, tests $((end - built)) s, exit $status"
exit $status

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ThreadSanitizer over the code that runs threads: configures ${TSAN_BUILD_DIR:-build-tsan} with
# -DSEEDLINGS_TSAN=ON (RelWithDebInfo at -O1), builds only the engine tests, the CLI and its tests
# and the workbench, then runs (see docs/robustness.md for the selection and its timing):
#   - engine_tests: all of them (parallelFor, sampler, cache build, distance channels, growth,
#     player, isosurface, tuning jobs, accuracy: everything that takes a thread count);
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
(cd "$build" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" -L unit \
  -R '^(AtomicFile|ParallelFor|Sampler|SampleCache|Compositor|Growth|Isosurface|Tuning|Accuracy|Scaling|Priority|Session|VolumeIo|CliGrow|CliMemory|CliWrites)' \
  "$@") || status=$?
(cd "$build" && ctest --output-on-failure -L gui "$@") || status=$?
end=$(date +%s)
echo "tsan: build $((built - start)) s, tests $((end - built)) s, exit $status"
exit $status

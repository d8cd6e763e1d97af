#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole ctest suite under ASan + UBSan: configures ${ASAN_BUILD_DIR:-build-asan} with
# -DSEEDLINGS_SANITIZE=ON (RelWithDebInfo at -O1), builds, runs ctest. Extra arguments go to
# ctest (e.g. -R VolumeIo). The cluster test (a Slurm run of the Release sweep) is left out; its
# shard logic runs here through app_tests. Leaks are errors except those suppressed in tests/fuzz/lsan.supp
# (ITK/teem frames only) and in the gui-labelled test (see below). Exits non-zero on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --test
root=$(pwd)
build=${ASAN_BUILD_DIR:-build-asan}
start=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DSEEDLINGS_SANITIZE=ON >/dev/null
fi
# Also during the build: gtest_discover_tests runs the instrumented test binaries.
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
export LSAN_OPTIONS=suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cmake --build "$build" -j "${JOBS:-$(nproc)}"
built=$(date +%s)
status=0
(cd "$build" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" -LE 'gui|cluster' "$@") || status=$?
# The Xvfb workbench test: ASan and UBSan stay on, leak checking is off. Mesa's GL driver is
# dlclose'd at exit and leaves unattributable "<unknown module>" leaks (112 bytes) that no
# suppression can name without also hiding ours. The monkey tests are left out: they assert
# frame times (no frame over 1 s), which ASan's 3-5x slowdown makes meaningless; the Release
# suite runs them.
ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0} GUI_TIME_SCALE=${GUI_TIME_SCALE:-4} \
  bash -c 'cd "$0" && ctest --output-on-failure -L gui -E gui_monkey "${@}"' "$build" "$@" || status=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, exit $status"
exit $status

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets (clang, ${FUZZ_BUILD_DIR:-build-fuzz}) and runs each for SECONDS
# (default 20) on its seed corpus (tests/fuzz/corpus/T) and past crashes (tests/fuzz/regressions/T).
# New interesting inputs go to BUILD/work/T, crashes to BUILD/crashes/. Exits non-zero on a crash.
#   scripts/fuzz.sh [SECONDS]    fuzz every target
#   scripts/fuzz.sh --seeds      regenerate tests/fuzz/corpus with the engine's writers
#   scripts/fuzz.sh --minutes N  a long run: N minutes shared by all targets, crashes do not stop
#                                it (-fork=1 -ignore_crashes=1); each crash is filed under
#                                tests/fuzz/regressions/T/ with a one-line summary appended to
#                                tests/fuzz/regressions/SUMMARY.md, to be fixed and kept as a test
# FUZZ_TARGETS="volume raw" limits the targets; FUZZ_JOBS=N forks N processes per target.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --fuzz
root=$(pwd)
build=${FUZZ_BUILD_DIR:-build-fuzz}
targets=(${FUZZ_TARGETS:-volume raw session gui_script tf_preset nifti_family})
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSEEDLINGS_FUZZ=ON >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target fuzz_make_seeds "${targets[@]/#/fuzz_}"
bin=$build/tests/fuzz
if [ "${1:-}" = "--seeds" ]; then
  rm -rf tests/fuzz/corpus
  exec "$bin/fuzz_make_seeds" tests/fuzz/corpus assets/sessions/*.json
fi
long=0
if [ "${1:-}" = "--minutes" ]; then
  long=1
  seconds=$(( ${2:?--minutes N} * 60 / ${#targets[@]} ))
else
  seconds=${1:-20}
fi
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export LSAN_OPTIONS=suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
mkdir -p "$build/crashes" "$build/logs"
failed=()
for t in "${targets[@]}"; do
  work=$build/work/$t
  # Reproducible mode (FUZZ_SEED set): start from the committed corpora only, not from inputs
  # earlier runs saved.
  [ -n "${FUZZ_SEED:-}" ] && work=$build/work-seed$FUZZ_SEED/$t && rm -rf "$work"
  mkdir -p "$work"
  log=$build/logs/$t.log
  dirs=("$work" "tests/fuzz/corpus/$t")
  [ -d "tests/fuzz/regressions/$t" ] && dirs+=("tests/fuzz/regressions/$t")
  before=$(ls "$build/crashes" | wc -l)
  status=0
  jobs=()
  [ "${FUZZ_JOBS:-1}" -gt 1 ] && jobs=(-fork="$FUZZ_JOBS")
  # CI sets FUZZ_SEED and FUZZ_RUNS: a fixed seed and a fixed number of runs make the run
  # reproducible (the same binary explores the same inputs), so CI cannot go red by chance.
  [ -n "${FUZZ_SEED:-}" ] && jobs+=(-seed="$FUZZ_SEED")
  [ -n "${FUZZ_RUNS:-}" ] && jobs+=(-runs="$FUZZ_RUNS")
  [ "$long" = 1 ] && jobs=(-fork="${FUZZ_JOBS:-1}" -ignore_crashes=1)
  # fuzz_volume reads through ITK in a child process; libFuzzer's malloc hook lives on in the
  # child and would report GDCM's contained allocations (up to 4 GiB: 32-bit DICOM lengths) as
  # crashes of ours. Our own code stays under the 64 MiB read budget; -rss_limit_mb still
  # watches this process.
  malloc_limit=512
  [ "$t" = volume ] && malloc_limit=4200
  "$bin/fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=1536 \
    -malloc_limit_mb="$malloc_limit" "${jobs[@]}" -artifact_prefix="$build/crashes/$t-" \
    -print_final_stats=1 "${dirs[@]}" >"$log" 2>&1 || status=$?
  # Fork mode (--minutes) prints no final stats: take the last "#N: cov: ..." progress line.
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  [ -z "$runs" ] && runs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#' || true)
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || true)
  echo "fuzz $t: ${seconds} s, ${runs:-?} runs, ${cov:-no coverage line}, exit $status"
  if [ "$status" -ne 0 ] || [ "$(ls "$build/crashes" | wc -l)" -ne "$before" ]; then
    failed+=("$t")
    grep -E -A12 'ERROR: |runtime error|SUMMARY|Test unit written' "$log" | head -60 || tail -40 "$log"
  fi
  if [ "$long" = 1 ]; then
    # File every new crash input of this target, named by its hash, with the first line that
    # says what went wrong (sanitizer summary, abort message or timeout).
    summary=$(grep -a -m1 -E 'SUMMARY: |ERROR: libFuzzer|runtime error|Assertion|terminate called|abort' "$log" \
      | cut -c1-200 || true)
    mkdir -p "tests/fuzz/regressions/$t"
    for crash in "$build"/crashes/"$t"-*; do
      [ -f "$crash" ] || continue
      name=$(sha1sum "$crash" | cut -c1-12)
      dest=tests/fuzz/regressions/$t/found-$name
      [ -f "$dest" ] && continue
      cp "$crash" "$dest"
      echo "- \`$t/found-$name\` ($(date -u +%F), $(basename "$crash" | cut -d- -f2)): ${summary:-see $log}" \
        >> tests/fuzz/regressions/SUMMARY.md
      echo "fuzz: filed $dest"
    done
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: crashes in ${failed[*]}; inputs in $build/crashes/ (logs in $build/logs/)"
  ls -l "$build/crashes"
  exit 1
fi
echo "fuzz: no crashes"

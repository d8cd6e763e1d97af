#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A tune sweep as Slurm jobs (docs/cluster.md):
#   scripts/slurm-tune.sh SPEC.json -o DIR --shards N [--cli PATH] [--jobs J] [sbatch options...]
# submits three jobs and prints their ids ("array ID", "retry ID", "merge ID"):
#   array  --array=0-(N-1): each task runs `seedlings-cli tune SPEC -o DIR/shards`, which takes its
#          shard from SLURM_ARRAY_TASK_ID/COUNT and publishes DIR/shards/shard-III-of-NNN whole;
#   retry  --array=0-(N-1), afterany:array: a task whose shard folder is missing runs it once more
#          (the others exit at once);
#   merge  afterok:array, or afterany:retry when some shard failed (an afterok merge alone would
#          never start after a failure, so nothing would say what is missing): runs
#          `tune SPEC --merge DIR/shards -o DIR` (results.csv, best_session.json, the plot), which
#          exits non-zero naming the missing shards; it never writes a partial results.csv.
# sbatch options (--partition, --time, --account, --hold, ...) go to all three jobs; --jobs J
# (default 1) is the threads per shard and its --cpus-per-task. Logs: DIR/logs/.
# SEEDLINGS_TUNE_FAIL_FIRST="i j": shards i and j fail on their first attempt (a test hook for
# the retry path; see tests/cluster/slurm_tune_test.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

die() { echo "slurm-tune: $*" >&2; exit 2; }

# Internal: the job steps, as the submitted jobs run them.
if [ "${1:-}" = "--stage" ]; then
  stage=$2 cli=$3 spec=$4 dir=$5 jobs=$6
  case "$stage" in
    shard | retry)
      i=$SLURM_ARRAY_TASK_ID n=$SLURM_ARRAY_TASK_COUNT
      folder=$(printf '%s/shards/shard-%03d-of-%03d' "$dir" "$i" "$n")
      if [ "$stage" = retry ]; then
        if [ -d "$folder" ]; then echo "shard $i of $n: complete, no retry"; exit 0; fi
        echo "shard $i of $n: missing after the first attempt; retrying on $(hostname)"
      else
        for f in ${SEEDLINGS_TUNE_FAIL_FIRST:-}; do
          if [ "$f" = "$i" ]; then echo "shard $i of $n: failing on purpose (SEEDLINGS_TUNE_FAIL_FIRST)" >&2; exit 1; fi
        done
      fi
      exec "$cli" tune "$spec" -o "$dir/shards" --jobs "$jobs"
      ;;
    merge)
      exec "$cli" tune "$spec" --merge "$dir/shards" -o "$dir"
      ;;
    *) die "unknown stage $stage" ;;
  esac
fi

spec="" dir="" shards="" jobs=1 cli=${SEEDLINGS_CLI:-$here/../build/app/seedlings-cli}
sbatch_opts=()
while [ $# -gt 0 ]; do
  case "$1" in
    -o | --output) dir=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --cli) cli=$2; shift 2 ;;
    -h | --help) sed -n '3,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) sbatch_opts+=("$1"); shift ;;
    *)
      if [ -z "$spec" ]; then spec=$1; else sbatch_opts+=("$1"); fi
      shift
      ;;
  esac
done
[ -n "$spec" ] && [ -n "$dir" ] && [ -n "$shards" ] || die "usage: slurm-tune.sh SPEC.json -o DIR --shards N [sbatch options]"
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards: expected a positive integer, got '$shards'"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs: expected a positive integer, got '$jobs'"
[ -f "$spec" ] || die "$spec: no such file"
[ -x "$cli" ] || die "$cli: not an executable (build first, or pass --cli / SEEDLINGS_CLI)"
command -v sbatch >/dev/null || die "sbatch not found (is this a Slurm login node?)"
# Paths as every node sees them (a shared file system is assumed, as for the binary).
spec=$(realpath "$spec") cli=$(realpath "$cli") self=$(realpath "$0")
mkdir -p "$dir" && dir=$(realpath "$dir")
for old in shards results.csv; do
  [ -e "$dir/$old" ] && die "$dir already holds a sweep ($dir/$old); choose a new -o or remove it"
done
mkdir -p "$dir/shards" "$dir/logs"

submit() {  # NAME sbatch-args... -> job id
  local name=$1; shift
  sbatch --parsable --job-name="seedlings-tune-$name" --chdir="$dir" "$@" | cut -d';' -f1
}
step() { printf '%q ' bash "$self" --stage "$1" "$cli" "$spec" "$dir" "$jobs"; }
last=$((shards - 1))
array=$(submit shard --array="0-$last" --cpus-per-task="$jobs" --output="$dir/logs/shard-%a.out" \
  "${sbatch_opts[@]}" --wrap="$(step shard)")
retry=$(submit retry --array="0-$last" --cpus-per-task="$jobs" --output="$dir/logs/retry-%a.out" \
  --dependency="afterany:$array" "${sbatch_opts[@]}" --wrap="$(step retry)")
merge=$(submit merge --output="$dir/logs/merge.out" --dependency="afterok:$array?afterany:$retry" \
  "${sbatch_opts[@]}" --wrap="$(step merge)")
echo "array $array"
echo "retry $retry"
echo "merge $merge"

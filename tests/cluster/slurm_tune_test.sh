#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The cluster test (ctest label `cluster`): a real single-node Slurm on localhost
# (scripts/slurm-local.sh), scripts/slurm-tune.sh on it, checked against an unsharded run.
#   1. the phantom sweep (assets/tune/phantom_sweep.json) in 4 shards, shard 1 failing its first
#      attempt: the retry job reruns it, the merge job succeeds, and results.csv, curves.csv and
#      best_session.json equal the unsharded run byte for byte (row order included);
#   2. a small sweep in 4 shards, shard 2 cancelled (scancel) in both the array and the retry job:
#      the merge job fails and its log names the missing shard; no results.csv is written.
# Usage: slurm_tune_test.sh SEEDLINGS_CLI. Exit 77 (ctest skip) only when Slurm cannot run
# here, with the reason; the daemons are stopped on every exit.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cli=$(realpath "${1:?usage: slurm_tune_test.sh SEEDLINGS_CLI}")
work=$(mktemp -d /tmp/seedlings-cluster-test.XXXXXX)
cluster=$work/cluster
trap '"$root/scripts/slurm-local.sh" stop "$cluster"; rm -rf "$work"' EXIT
start=$SECONDS
say() { echo "[cluster-test $((SECONDS - start)) s] $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

status=0
"$root/scripts/slurm-local.sh" start "$cluster" || status=$?
if [ $status -eq 77 ]; then
  echo "SKIP: Slurm cannot run on this machine (reason above)" >&2
  exit 77
fi
[ $status -eq 0 ] || fail "slurm-local.sh start exited $status"
export SLURM_CONF=$cluster/slurm.conf
export SEEDLINGS_CLI=$cli

# Waits for a job to leave the queue (at most $2 s); prints its final state.
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
wait_job() {
  local id=$1 limit=$2 t0=$SECONDS state
  while :; do
    state=$(job_state "$id")
    case "$state" in COMPLETED | FAILED | CANCELLED | TIMEOUT | OUT_OF_MEMORY | NODE_FAIL) echo "$state"; return ;; esac
    [ $((SECONDS - t0)) -lt "$limit" ] || { squeue >&2; echo "TIMEOUT_WAITING"; return; }
    sleep 1
  done
}
job_id() { sed -n "s/^$1 \([0-9]*\)$/\1/p" "$2"; }

# 1. The phantom sweep: unsharded, then 4 Slurm shards with one retried.
say "unsharded phantom sweep"
"$cli" tune "$root/assets/tune/phantom_sweep.json" -o "$work/ref" --jobs 2 >"$work/ref.log" 2>&1 ||
  { cat "$work/ref.log"; fail "unsharded tune failed"; }
say "slurm-tune.sh --shards 4 (shard 1 fails its first attempt)"
SEEDLINGS_TUNE_FAIL_FIRST=1 "$root/scripts/slurm-tune.sh" "$root/assets/tune/phantom_sweep.json" \
  -o "$work/sweep" --shards 4 >"$work/submit.txt"
cat "$work/submit.txt"
for stage in array retry merge; do [ -n "$(job_id $stage "$work/submit.txt")" ] || fail "no $stage job id printed"; done
state=$(wait_job "$(job_id merge "$work/submit.txt")" 400)
say "merge job: $state"
[ "$state" = COMPLETED ] || { tail -n 20 "$work"/sweep/logs/*.out; fail "merge job $state"; }
grep -q "failing on purpose" "$work/sweep/logs/shard-1.out" || fail "shard 1 did not fail its first attempt"
grep -q "retrying" "$work/sweep/logs/retry-1.out" || fail "shard 1 was not retried"
grep -q "complete, no retry" "$work/sweep/logs/retry-0.out" || fail "shard 0 was retried though complete"
for f in results.csv curves.csv best_session.json summary.json; do
  cmp "$work/ref/$f" "$work/sweep/$f" || fail "$f of the Slurm run differs from the unsharded run"
done
rows=$(($(wc -l <"$work/sweep/results.csv") - 1))
[ "$rows" -eq 2688 ] || fail "expected 672 configurations x 4 datasets = 2688 rows, got $rows"
[ -s "$work/sweep/dice_vs_voxels.png" ] || fail "no plot"
say "results.csv ($rows rows), curves.csv, best_session.json equal the unsharded run byte for byte"

# 2. A shard killed in both attempts: the merge must fail and name it.
cat >"$work/small.json" <<'EOF'
{"base": {"growth": {"maxVoxels": 3000}},
 "grid": {"weights": [[1, 0, 0], [0.5, 0, 0.5]], "material": [[600, 2000]], "eligibility": [0.2, 0.3, 0.4, 0.5]},
 "checkpointEvery": 500,
 "datasets": [{"name": "train", "phantom": {"size": 40, "seed": 1}},
              {"name": "test", "role": "test", "phantom": {"size": 40, "seed": 2}}]}
EOF
say "slurm-tune.sh --shards 4 --hold; scancel shard 2 and its retry; release"
"$root/scripts/slurm-tune.sh" "$work/small.json" -o "$work/killed" --shards 4 --hold >"$work/submit2.txt"
array=$(job_id array "$work/submit2.txt") retry=$(job_id retry "$work/submit2.txt") merge=$(job_id merge "$work/submit2.txt")
scancel "${array}_2" "${retry}_2"
scontrol release "$array" "$retry" "$merge"
state=$(wait_job "$merge" 200)
say "merge job: $state"
[ "$state" = FAILED ] || { cat "$work/killed/logs/merge.out"; fail "merge job $state, expected FAILED"; }
grep -q "missing shard 2 of 4" "$work/killed/logs/merge.out" ||
  { cat "$work/killed/logs/merge.out"; fail "the merge log does not name the missing shard"; }
[ ! -e "$work/killed/results.csv" ] || fail "a partial results.csv was written"
grep "missing" "$work/killed/logs/merge.out"
say "ok"

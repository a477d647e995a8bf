#!/usr/bin/env bash
# End-to-end test of scripts/slurm/ against a real single-node Slurm on localhost: a 4-task array of
# a tiny experiment and its dependent merge job give the files the unsharded local run gives; a task
# resubmitted alone (--array 2) after its unit was lost completes the sweep again.
#   tests/scripts/slurm_test.sh GMAPONET SOURCE_DIR
# Needs root and Slurm (scripts/setup.sh installs slurm-wlm and munge); exits 77 (skipped) when not
# root. Bounded: every wait has a deadline; the daemons are stopped by their PIDs on any exit.
set -euo pipefail

exe=$1
src=$2
if [[ $(id -u) -ne 0 ]]; then
  echo "slurm_test: SKIPPED: a local slurmd must run as root"
  exit 77
fi
for tool in munged slurmctld slurmd sbatch scontrol; do
  command -v "$tool" >/dev/null || { echo "slurm_test: $tool missing: run scripts/setup.sh" >&2; exit 1; }
done

tmp=$(mktemp -d /tmp/gmaponet-slurm-test-XXXXXX)
cleanup() {
  "$src/scripts/slurm/local_cluster.sh" stop "$tmp/cluster" || true
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "slurm_test: FAILED: $*" >&2
  for f in "$tmp"/slurm/slurm/*.out "$tmp/cluster/log/slurmctld.log"; do
    [[ -f $f ]] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
  exit 1
}

study=(experiment --env procedural --size 8x8x3 --density 0.1 --moving 1 --algos grpo,apf --episodes 16
  --eval-episodes 2 --seeds 1-2)
"$exe" "${study[@]}" --out "$tmp/local" >/dev/null 2>&1 || fail "the local run failed"
[[ $("$exe" "${study[@]}" --list-units | wc -l) -eq 4 ]] || fail "expected 4 units"

eval "$("$src/scripts/slurm/local_cluster.sh" start "$tmp/cluster")"
export SLURM_CONF

# Waits (at most 90 s) until job $1 has ended; prints its final state.
wait_job() {
  local state=""
  for _ in $(seq 900); do
    state=$(scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2)
    case "$state" in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) echo "$state"; return ;; esac
    sleep 0.1
  done
  echo "TIMEOUT(waited 90 s, state '$state')"
}

check_equal() {
  local f
  for f in results.csv results.md claims.md; do
    cmp -s "$tmp/local/$f" "$tmp/slurm/$f" || fail "$f of the Slurm sweep differs from the local run's"
  done
  diff -q <(sed 's/,[^,]*$//' "$tmp/local/runs.csv") <(sed 's/,[^,]*$//' "$tmp/slurm/runs.csv") >/dev/null ||
    fail "runs.csv (without wall_s) differs"
}

submitted=$("$src/scripts/slurm/submit.sh" --shards 4 --out "$tmp/slurm" --gmaponet "$exe" -- "${study[@]}") ||
  fail "submit.sh failed"
echo "$submitted"
array_job=$(sed -n 's/^array job: \([0-9]*\).*/\1/p' <<<"$submitted")
merge_job=$(sed -n 's/^merge job: \([0-9]*\).*/\1/p' <<<"$submitted")
[[ -n $array_job && -n $merge_job ]] || fail "submit.sh did not print the job ids"
state=$(wait_job "$merge_job")
[[ $state == COMPLETED ]] || fail "merge job $merge_job ended $state"
# The outputs, not only the states: every unit ran in its own task, as shard I/4.
shards=$(cat "$tmp"/slurm/runs/*/run.json | grep -o '"shard": "[0-9]*/4"' | sort | tr '\n' ' ')
[[ $shards == '"shard": "0/4" "shard": "1/4" "shard": "2/4" "shard": "3/4" ' ]] || fail "unit shards: $shards"
[[ $(ls "$tmp"/slurm/slurm/"${array_job}"_*.out | wc -l) -eq 4 ]] || fail "expected 4 task logs"
check_equal
echo "slurm_test: 4-task array + merge equal the local run"

# A lost unit: resubmit its task alone; the merge job then completes the sweep again.
rm -rf "$tmp/slurm/runs/procedural-8x8x3-density-0.1-moving-1.paper.apf.s1" "$tmp/slurm/results.csv"
resubmitted=$("$src/scripts/slurm/submit.sh" --shards 4 --array 2 --out "$tmp/slurm" --gmaponet "$exe" -- "${study[@]}") ||
  fail "resubmission failed"
merge_job=$(sed -n 's/^merge job: \([0-9]*\).*/\1/p' <<<"$resubmitted")
state=$(wait_job "$merge_job")
[[ $state == COMPLETED ]] || fail "merge job $merge_job after the resubmission ended $state"
check_equal
echo "slurm_test: resubmitted task 2 alone; the sweep is whole again"

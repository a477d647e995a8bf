#!/usr/bin/env bash
# The README's "Scaling out" measurements: one sweep of 8 training units unsharded, as 2 shards under
# GNU parallel and as a 4-task array on a throw-away local Slurm (3 alternating rounds, wall and CPU
# seconds, load average); 16 one-unit APF tasks under Slurm vs parallel; a task cancelled mid-run and
# resubmitted alone. Needs root (local_cluster.sh). When other jobs load the machine, run it ahead of
# them (nice -n -10) or niced behind them (nice -n 10), and record which with the results.
#   GMAPONET=build/cli/gmaponet scripts/slurm/measure.sh build/shard-measure
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
G=$(cd "$(dirname "${GMAPONET:-$src/build/cli/gmaponet}")" && pwd)/$(basename "${GMAPONET:-gmaponet}")
M=${1:?usage: measure.sh OUT_DIR}
rm -rf "$M"; mkdir -p "$M"
S=(experiment --env paper-2d --algos grpo,ppo --ne 100 --seeds 1-4 --eval-episodes 5)
TIMEFORMAT='%R %U %S'
eval "$("$src/scripts/slurm/local_cluster.sh" start "$M/cluster")"; export SLURM_CONF
trap '"$src/scripts/slurm/local_cluster.sh" stop "$M/cluster"' EXIT
wait_job() {
  for _ in $(seq 6000); do
    s=$(scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2)
    case $s in COMPLETED | FAILED | CANCELLED | TIMEOUT) echo "$s"; return ;; esac
    sleep 0.1
  done
  echo TIMEOUT
}
submit() { "$src/scripts/slurm/submit.sh" --gmaponet "$G" "$@"; }
job_of() { sed -n "s/^$1 job: \([0-9]*\).*/\1/p"; }
for r in 1 2 3; do
  l=$(cut -d' ' -f1 /proc/loadavg)
  a=$({ time "$G" "${S[@]}" --out "$M/u$r" >/dev/null 2>&1; } 2>&1)
  b=$({ time "$src/scripts/parallel/run_shards.sh" --shards 2 --jobs 2 --out "$M/p$r" --gmaponet "$G" -- "${S[@]}" >/dev/null 2>&1; } 2>&1)
  t0=$(date +%s.%N)
  st=$(wait_job "$(submit --shards 4 --out "$M/s$r" -- "${S[@]}" | job_of merge)")
  c=$(echo "$(date +%s.%N) - $t0" | bc)
  cmp -s "$M/u$r/results.csv" "$M/p$r/results.csv" && cmp -s "$M/u$r/results.csv" "$M/s$r/results.csv" && same=yes || same=no
  echo "round $r load1=$l unsharded(wall user sys)=$a parallel2=$b slurm4_wall=$c merge=$st identical=$same"
done
scontrol show job -o | grep -o "JobId=[0-9]* \|ArrayTaskId=[0-9]*\|StartTime=[^ ]*\|EndTime=[^ ]*" | paste -sd' ' |
  sed 's/JobId=/\nJobId=/g' | tail -n 6
# The same sweep with 5x longer units (NE 500): process start-up (about 1.5 CPU s per process, LibTorch)
# no longer dominates the units.
B=(experiment --env paper-2d --algos grpo,ppo --ne 500 --seeds 1-4 --eval-episodes 5)
for r in 1 2; do
  l=$(cut -d' ' -f1 /proc/loadavg)
  a=$({ time "$G" "${B[@]}" --out "$M/bu$r" >/dev/null 2>&1; } 2>&1)
  b=$({ time "$src/scripts/parallel/run_shards.sh" --shards 2 --jobs 2 --out "$M/bp$r" --gmaponet "$G" -- "${B[@]}" >/dev/null 2>&1; } 2>&1)
  cmp -s "$M/bu$r/results.csv" "$M/bp$r/results.csv" && same=yes || same=no
  echo "ne500 round $r load1=$l unsharded(wall user sys)=$a parallel2=$b identical=$same"
done
A=(experiment --env paper-2d --algos apf --seeds 1-16 --eval-episodes 1)
for r in 1 2; do
  p=$({ time "$src/scripts/parallel/run_shards.sh" --shards 16 --jobs 2 --out "$M/ap$r" --gmaponet "$G" -- "${A[@]}" >/dev/null 2>&1; } 2>&1)
  t0=$(date +%s.%N)
  st=$(wait_job "$(submit --shards 16 --out "$M/as$r" -- "${A[@]}" | job_of merge)")
  echo "apf16 round $r load1=$(cut -d' ' -f1 /proc/loadavg) parallel2(wall user sys)=$p slurm_wall=$(echo "$(date +%s.%N) - $t0" | bc) merge=$st"
done
# Killed and resubmitted.
K=(experiment --env paper-2d --algos ppo --ne 300 --seeds 1-2 --eval-episodes 5 --resume-every 25)
out=$(submit --shards 2 --out "$M/kill" -- "${K[@]}")
aj=$(job_of array <<<"$out")
mj=$(job_of merge <<<"$out")
part="$M/kill/runs/.paper-2d.paper.ppo.s2.partial"
for _ in $(seq 3000); do [[ -f $part/resume.pt ]] && break; sleep 0.1; done
sleep 0.5  # cancel soon after the first resume state: a quiet machine finishes the unit in seconds
scancel "${aj}_1"
echo "cancelled task 1; its staging folder holds: $(ls "$part" | tr '\n' ' ')"
echo "first merge job: $(wait_job "$mj")"
t1=$(date +%s.%N)
st=$(wait_job "$(submit --shards 2 --array 1 --out "$M/kill" -- "${K[@]}" | job_of merge)")
echo "resubmitted task 1 + merge: $(echo "$(date +%s.%N) - $t1" | bc) s, merge $st"
grep -ho '"resumed":{[^}]*}' "$M"/kill/slurm/*.out || true
"$G" "${K[@]}" --out "$M/kill-ref" >/dev/null 2>&1
for f in results.csv results.md; do
  cmp -s "$M/kill-ref/$f" "$M/kill/$f" && echo "killed + resubmitted: $f identical to the uninterrupted run"
done

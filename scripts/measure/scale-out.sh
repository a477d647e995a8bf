#!/usr/bin/env bash
# The table of docs/results/scale-out.md: one sweep of 8 training units unsharded, as 2 shards under
# GNU parallel and as a 4-task array on a throw-away local Slurm (3 alternating rounds at NE 100, 2
# at NE 500; wall and CPU seconds, load average); 16 one-unit APF tasks under Slurm and parallel; a
# Slurm task cancelled mid-run and resubmitted alone (OUT_DIR/scale-out.log). The Slurm parts need
# root (scripts/slurm/local_cluster.sh) and are left out without it. On a loaded machine run it
# ahead of the other jobs (nice -n -10) or behind them (nice -n 10); docs/results/scale-out.md says
# which. QUICK=1: one round of a 4-unit sweep at NE 20, unsharded and 2 shards, no Slurm.
#
#   GMAPONET=build/cli/gmaponet scripts/measure/scale-out.sh [--quick] OUT_DIR
#
# Writes OUT_DIR/scale-out.{csv,md} (and raw/rounds.csv); see scripts/measure/lib.sh for GMAPONET.
# Wall time is the point of sharding, so the table gives wall seconds beside CPU seconds.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init scale-out "$@"
src=$measure_root
G=$gmaponet
M=$raw
L="$out/scale-out.log"
: >"$L"
TIMEFORMAT='%R %U %S'
slurm=0
if ((!quick)) && [[ $(id -u) == 0 ]] && command -v slurmctld >/dev/null && command -v munged >/dev/null; then
  slurm=1
fi
((slurm)) || echo "scale-out: no Slurm rows (needs root, slurmctld and munged; or QUICK=1)" | tee -a "$L" >&2
echo "sweep,kind,round,load1,wall_s,cpu_s,identical" >"$M/rounds.csv"
row() {  # sweep kind round load "wall user sys" identical
  read -r w u s <<<"$5"
  local cpu=""
  [[ -n ${u:-} ]] && cpu=$(echo "$u + $s" | bc)
  echo "$1,$2,$3,$4,$w,$cpu,$6" >>"$M/rounds.csv"
}
timed() { { time "$@" >/dev/null 2>>"$M/stderr.log"; } 2>&1; }

if ((slurm)); then
  eval "$("$src/scripts/slurm/local_cluster.sh" start "$M/cluster")"
  export SLURM_CONF
  trap '"$src/scripts/slurm/local_cluster.sh" stop "$M/cluster"' EXIT
fi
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
same() { cmp -s "$1/results.csv" "$2/results.csv" && echo yes || echo no; }

sweep() {  # NAME ROUNDS SLURM(0/1) experiment-options...
  local name=$1 rounds=$2 with_slurm=$3 r l a b c st d
  shift 3
  d="$M/${name//[^a-z0-9]/}"  # ne100, ne500: every round starts from empty folders (no unit reused)
  for ((r = 1; r <= rounds; r++)); do
    rm -rf "$d-u$r" "$d-p$r" "$d-s$r"
    l=$(cut -d' ' -f1 /proc/loadavg)
    a=$(timed "$G" "$@" --out "$d-u$r")
    row "$name" unsharded "$r" "$l" "$a" ""
    b=$(timed "$src/scripts/parallel/run_shards.sh" --shards 2 --jobs 2 --out "$d-p$r" --gmaponet "$G" -- "$@")
    row "$name" parallel2 "$r" "$l" "$b" "$(same "$d-u$r" "$d-p$r")"
    if ((with_slurm && slurm)); then
      local t0
      t0=$(date +%s.%N)
      st=$(wait_job "$(submit --shards 4 --out "$d-s$r" -- "$@" | job_of merge)")
      c=$(echo "$(date +%s.%N) - $t0" | bc)
      row "$name" slurm4 "$r" "$l" "$c" "$(same "$d-u$r" "$d-s$r")"
      echo "$name round $r: slurm merge $st" >>"$L"
    fi
    echo "$name round $r load1=$l unsharded(wall user sys)=$a parallel2=$b" >>"$L"
  done
}

if ((quick)); then
  sweep "--ne 20" 1 0 experiment --env paper-2d --algos grpo --ne 20 --seeds 1-2 --eval-episodes 2
else
  sweep "--ne 100" 3 1 experiment --env paper-2d --algos grpo,ppo --ne 100 --seeds 1-4 --eval-episodes 5
  # The same sweep with 5x longer units (NE 500): process start-up (about 1.5 CPU s per process,
  # LibTorch) no longer dominates the units.
  sweep "--ne 500" 2 0 experiment --env paper-2d --algos grpo,ppo --ne 500 --seeds 1-4 --eval-episodes 5
fi
table scale-out "$M/rounds.csv"

if ((slurm)); then
  scontrol show job -o | grep -o "JobId=[0-9]* \|ArrayTaskId=[0-9]*\|StartTime=[^ ]*\|EndTime=[^ ]*" | paste -sd' ' |
    sed 's/JobId=/\nJobId=/g' | tail -n 6 >>"$L"
  A=(experiment --env paper-2d --algos apf --seeds 1-16 --eval-episodes 1)
  rm -rf "$M"/ap? "$M"/as? "$M/kill" "$M/kill-ref"
  for r in 1 2; do
    p=$(timed "$src/scripts/parallel/run_shards.sh" --shards 16 --jobs 2 --out "$M/ap$r" --gmaponet "$G" -- "${A[@]}")
    t0=$(date +%s.%N)
    st=$(wait_job "$(submit --shards 16 --out "$M/as$r" -- "${A[@]}" | job_of merge)")
    echo "apf16 round $r load1=$(cut -d' ' -f1 /proc/loadavg) parallel2(wall user sys)=$p slurm_wall=$(echo "$(date +%s.%N) - $t0" | bc) merge=$st" >>"$L"
  done
  # Killed and resubmitted.
  K=(experiment --env paper-2d --algos ppo --ne 300 --seeds 1-2 --eval-episodes 5 --resume-every 25)
  o=$(submit --shards 2 --out "$M/kill" -- "${K[@]}")
  aj=$(job_of array <<<"$o")
  mj=$(job_of merge <<<"$o")
  part="$M/kill/runs/.paper-2d.paper.ppo.s2.partial"
  for _ in $(seq 3000); do [[ -f $part/resume.pt ]] && break; sleep 0.1; done
  sleep 0.5 # cancel soon after the first resume state: a quiet machine finishes the unit in seconds
  scancel "${aj}_1"
  echo "cancelled task 1; its staging folder holds: $(ls "$part" | tr '\n' ' ')" >>"$L"
  echo "first merge job: $(wait_job "$mj")" >>"$L"
  t1=$(date +%s.%N)
  st=$(wait_job "$(submit --shards 2 --array 1 --out "$M/kill" -- "${K[@]}" | job_of merge)")
  echo "resubmitted task 1 + merge: $(echo "$(date +%s.%N) - $t1" | bc) s, merge $st" >>"$L"
  grep -ho '"resumed":{[^}]*}' "$M"/kill/slurm/*.out >>"$L" || true
  "$G" "${K[@]}" --out "$M/kill-ref" >/dev/null 2>&1
  for f in results.csv results.md; do
    cmp -s "$M/kill-ref/$f" "$M/kill/$f" && echo "killed + resubmitted: $f identical to the uninterrupted run" >>"$L"
  done
fi
cat "$L" >&2

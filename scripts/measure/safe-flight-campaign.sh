#!/usr/bin/env bash
# The campaign of docs/results/safe-flight.md: the closed-loop planners as they flew before (the
# cv prediction, no safety layer) and with the default safe prediction and safety layer, with and
# without each part, over the traffic families: 32x32x8 and 64x64x10 procedural maps (density 0.2),
# 60 and 120 movers, deviation 0, 0.5 and 1, 20 % silent, a per-step budget of 2 ms thread CPU;
# then the safety family (32x32x8, 60 movers, deviation 1) at budgets of 1 and 5 ms and without
# one; then the paired comparisons (scripts/fly_compare.py: exact sign tests on the same episodes,
# per family and pooled). QUICK=1 flies 16x16x6 with 10 movers, 2 episodes.
#
#   scripts/measure/safe-flight-campaign.sh [--quick] OUT_DIR [EPISODES]
#
# EPISODES (default 100) per family; map seeds 1000.., traffic seeds 1.. (common random numbers).
# SIZES (default 32x32x8,64x64x10), MOVERS (60,120), DEVIATIONS (0,0.5,1), PLANNERS
# (sipp,gmaponet,astar_replan), PREDICTIONS (cv,safe), SHIELDS (on,off) and BUDGETS (1,5,0: the
# extra budgets of the safety family, ms; 0 is none) choose the runs. Writes
# OUT_DIR/safety-campaign.{csv,md}, OUT_DIR/safety-budgets.{csv,md}, OUT_DIR/paired-campaign.md and
# each run's folder (flights.csv, summary.json); a run whose summary.json exists is skipped. The
# full campaign takes about an hour on 2 cores. See scripts/measure/lib.sh for GMAPONET and RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
MEASURE_MORE_ARGS=1 measure_init safe-flight-campaign "$@"
cd "$measure_root"
episodes=${measure_args[0]:-100}
sizes=${SIZES:-32x32x8,64x64x10}
movers=${MOVERS:-60,120}
deviations=${DEVIATIONS:-0,0.5,1}
planners=${PLANNERS:-sipp,gmaponet,astar_replan}
predictions=${PREDICTIONS:-cv,safe}
shields=${SHIELDS:-on,off}
budgets=${BUDGETS:-1,5,0}
if ((quick)); then
  sizes=16x16x6 movers=10 deviations=1 episodes=2 budgets=0
fi

fly() {  # DIR BUDGET fly-options...: one gmaponet fly run (fly_run), skipped when DIR/summary.json exists
  local dir=$1 budget=$2
  shift 2
  fly_run "$dir" --no-paths --count "$episodes" --noncooperative 0.2 --time-per-step-ms "$budget" "$@"
}

# Every family at 2 ms: one run per map size, its families the movers × deviations.
inputs=()
compare=()
for size in ${sizes//,/ }; do
  dir="$out/$size"
  fly "$dir" 2 --procedural "$size" --moving "$movers" --deviation "$deviations" --planners "$planners" \
    --prediction "$predictions" --shield "$shields"
  inputs+=("$dir/summary.csv")
  compare+=("$dir")
done
table safety-campaign "${inputs[@]}"

# The safety family at the other budgets, with the default prediction and safety layer.
size=${sizes%%,*}
m=${movers%%,*}
budget_inputs=()
for b in ${budgets//,/ }; do
  dir="$out/$size-m$m-d1-budget$b"
  fly "$dir" "$b" --procedural "$size" --moving "$m" --deviation 1 --planners "$planners" --prediction safe \
    --shield on
  label="budget $b ms"
  [[ $b == 0 ]] && label="no budget"
  budget_inputs+=("$label=$dir/summary.csv")
done
table safety-budgets "${budget_inputs[@]}"

# Paired on the same episodes, per map size (its families, and pooled over them): the safe,
# shielded SIPP (or the first configuration) against every other configuration of the campaign.
# The labels are the campaign's: <planner>[/<prediction>][/shield|/noshield] when those vary.
labels=()
n_pred=$(tr ',' '\n' <<<"$predictions" | wc -l)
n_shield=$(tr ',' '\n' <<<"$shields" | wc -l)
for p in ${planners//,/ }; do
  for pr in ${predictions//,/ }; do
    for sh in ${shields//,/ }; do
      label=$p
      ((n_pred > 1)) && label+="/$pr"
      ((n_shield > 1)) && label+=$([[ $sh == on ]] && echo /shield || echo /noshield)
      labels+=("$label")
    done
  done
done
first=${labels[0]}
for l in "${labels[@]}"; do
  [[ $l == sipp/safe/shield ]] && first=$l
done
: >"$out/paired-campaign.md"
for dir in "${compare[@]}"; do
  args=("$first=$dir:$first")
  for l in "${labels[@]}"; do
    [[ $l == "$first" ]] || args+=("$l=$dir:$l")
  done
  {
    echo "### $(basename "$dir")"
    echo
    /usr/bin/python3 scripts/fly_compare.py --markdown "${args[@]}"
    echo
  } >>"$out/paired-campaign.md"
done
echo "safe-flight-campaign: wrote $out/paired-campaign.md" >&2

#!/usr/bin/env bash
# The tables of docs/results/closed-loop.md: every planner of `gmaponet fly` on procedural maps
# against stochastic traffic, one `gmaponet fly` run per family (each a few minutes), the per-step
# budget runs and the 64x64x10 runs; then one table per family (scripts/fly_table.py), the paired
# comparison of the policy against replanning A* (scripts/fly_compare.py) and the figure of success
# and p99 decision time against traffic. Decision times are thread CPU time (gmaponet fly measures
# them so). QUICK=1 flies one 16x16x6 family (10 movers, deviation 1) of 2 episodes.
#
#   scripts/measure/closed-loop.sh [--quick] OUT_DIR [EPISODES] [extra gmaponet fly options...]
#
# OUT_DIR/sweep/<size>-m<movers>-d<level>/ holds each family's flights.csv, summary.csv, paths.csv and
# summary.json; a family whose summary.json exists is skipped, so an interrupted sweep resumes.
# EPISODES (default 20) per family; map seeds 1000..1000+EPISODES-1 (not used in training), traffic
# seeds 1..EPISODES, the same in every family (common random numbers). SIZES (default "16x16x6
# 32x32x8"), MOVERS (default "0 10 20 40 60" on 16x16x6, "0 20 40 60" on larger maps) and LEVELS
# (default "0 1") choose the families; BUDGETS (default "5 2") the per-step budgets in ms flown on
# 32x32x8 with 40 and 60 movers, 40 episodes (OUT_DIR/budget-<B>ms/); LARGE=0 leaves out the 64x64x10
# runs (OUT_DIR/64x64x10-*/). Writes OUT_DIR/families.{csv,md}, OUT_DIR/paired.md and OUT_DIR/fly.png;
# see scripts/measure/lib.sh for GMAPONET and RUNNER (the sweep behind the page ran with
# RUNNER="nice -n 10").
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
MEASURE_MORE_ARGS=1 measure_init closed-loop "$@"
cd "$measure_root"
episodes=${measure_args[0]:-20}
fly_extra=("${measure_args[@]:1}")
policy=models/gmaponet-3d
all=gmaponet,gmaponet_shield,astar_replan,astar_static,apf,rrtstar
grid=gmaponet,gmaponet_shield,astar_replan,astar_static

if ((quick)); then
  SIZES=16x16x6 MOVERS=10 LEVELS=1 BUDGETS="" LARGE=0 episodes=2
fi
read -r -a sizes <<<"${SIZES:-16x16x6 32x32x8}"
read -r -a levels <<<"${LEVELS:-0 1}"
read -r -a budgets <<<"${BUDGETS-5 2}"

fly() {  # DIR fly-options...: one gmaponet fly run (fly_run), skipped when DIR/summary.json exists
  local dir=$1
  shift
  fly_run "$dir" --policy "$policy" "$@" "${fly_extra[@]}"
}

summaries=()
mkdir -p "$out/sweep"
for size in "${sizes[@]}"; do
  movers=${MOVERS:-}
  if [[ -z $movers ]]; then
    movers="0 20 40 60"
    [[ $size == 16x16x6 ]] && movers="0 10 20 40 60"
  fi
  for m in $movers; do
    for level in "${levels[@]}"; do
      dir="$out/sweep/$size-m$m-d$level"
      fly "$dir" --procedural "$size" --moving "$m" --count "$episodes" --deviation "$level" --planners "$all"
      summaries+=("$dir/summary.csv")
    done
  done
done
for b in "${budgets[@]}"; do
  dir="$out/budget-${b}ms"
  fly "$dir" --procedural 32x32x8 --moving 40,60 --count 40 --deviation 1 --planners "$grid" --time-per-step-ms "$b"
  summaries+=("$dir/summary.csv")
done
if [[ ${LARGE:-1} == 1 ]]; then
  fly "$out/64x64x10-d0.5" --procedural 64x64x10 --moving 20,60 --count 10 --deviation 0.5 --planners "$all"
  fly "$out/64x64x10-m60-d1" --procedural 64x64x10 --moving 60 --count 30 --deviation 1 --planners "$grid"
  fly "$out/64x64x10-m60-d1-5ms" --procedural 64x64x10 --moving 60 --count 30 --deviation 1 --planners "$grid" \
    --time-per-step-ms 5
  summaries+=("$out/64x64x10-d0.5/summary.csv" "$out/64x64x10-m60-d1/summary.csv" "$out/64x64x10-m60-d1-5ms/summary.csv")
fi
table families "${summaries[@]}"

# Paired on the same episodes: the policy (bare and shielded) against replanning A*, every sweep family.
/usr/bin/python3 scripts/fly_compare.py --markdown "astar_replan=$out/sweep:astar_replan" \
  "gmaponet_shield=$out/sweep:gmaponet_shield" "gmaponet=$out/sweep:gmaponet" >"$out/paired.md"
echo "closed-loop: wrote $out/paired.md" >&2
if ((!quick)); then
  /usr/bin/python3 scripts/plot.py fly "$out"/sweep/*/summary.csv --out "$out/fly.png"
fi

#!/usr/bin/env bash
# The tables of docs/results/continuous-flight.md: closed-loop flights of `gmaponet fly` judged in
# continuous time (the flown trajectory's box against the movers' realised tracks, exactly) beside
# the grid's judgement, on the family of the safety targets (32x32x8, 60 movers, deviation 1, 20 %
# silent, a per-step budget of 2 ms thread CPU): SIPP and replanning A* with the `safe` prediction and
# the safety layer, and SIPP, replanning A* and static A* with the `cv` prediction and no safety
# layer (more collisions to compare). QUICK=1 flies 16x16x6 with 10 movers, 2 episodes.
#
#   scripts/measure/continuous-flight.sh [--quick] OUT_DIR [EPISODES] [extra gmaponet fly options...]
#
# EPISODES (default 100) per family; map seeds 1000.., traffic seeds 1.. (common random numbers, the
# episodes of scripts/measure/safe-flight.sh). BUDGET (default 2, ms) is the per-step budget. Writes
# OUT_DIR/continuous-judgement.{csv,md}, OUT_DIR/continuous-contacts.{csv,md} and each run's folder
# (flights.csv with the continuous columns, summary.csv, summary.json); a run whose summary.json
# exists is skipped. See scripts/measure/lib.sh for GMAPONET and RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
MEASURE_MORE_ARGS=1 measure_init continuous-flight "$@"
cd "$measure_root"
episodes=${measure_args[0]:-100}
fly_extra=("${measure_args[@]:1}")
budget=${BUDGET:-2}
size=32x32x8 movers=60
if ((quick)); then
  size=16x16x6 movers=10 episodes=2
fi

fly() {  # DIR fly-options...: one gmaponet fly run (fly_run), skipped when DIR/summary.json exists
  local dir=$1
  shift
  fly_run "$dir" --no-paths --procedural "$size" --moving "$movers" --count "$episodes" \
    --time-per-step-ms "$budget" --deviation 1 --noncooperative 0.2 "$@" "${fly_extra[@]}"
}

safe="$out/$size-m$movers-d1-silent0.2-safe-shield"
cv="$out/$size-m$movers-d1-silent0.2-cv-noshield"
fly "$safe" --planners sipp,astar_replan --prediction safe --shield on
fly "$cv" --planners sipp,astar_replan,astar_static --prediction cv --shield off
table continuous-judgement "safe, shield=$safe" "cv, no shield=$cv"
table continuous-contacts "safe, shield=$safe" "cv, no shield=$cv"

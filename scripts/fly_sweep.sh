#!/usr/bin/env bash
# The closed-loop family sweep of the README: every planner of `gmaponet fly` on procedural maps of
# three sizes, traffic 0-60 movers and deviation levels 0, 0.5, 1, one `gmaponet fly` run per family
# (each a few minutes), then the figure of success and p99 decision time against traffic.
#
#   scripts/fly_sweep.sh OUT_DIR [EPISODES] [extra gmaponet fly options...]
#
# OUT_DIR/<size>-m<movers>-d<level>/ holds each family's flights.csv, summary.csv, paths.csv and
# summary.json; OUT_DIR/fly.png the figure. A family whose summary.json exists is skipped, so an
# interrupted sweep resumes. RUNNER prefixes every run (e.g. RUNNER="nice -n 10"); GMAPONET names the
# executable (default build/cli/gmaponet). Map seeds 1000..1000+EPISODES-1 (not used in training),
# traffic seeds 1..EPISODES, the same in every family (common random numbers). SIZES, MOVERS and
# LEVELS (space-separated) replace the default grid of families, e.g. SIZES=16x16x6 MOVERS="0 20".
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: scripts/fly_sweep.sh OUT_DIR [EPISODES] [gmaponet fly options...]}"
episodes="${2:-40}"
shift $(( $# >= 2 ? 2 : 1 ))
exe="${GMAPONET:-$here/build/cli/gmaponet}"
read -r -a runner <<<"${RUNNER:-}"
mkdir -p "$out"
read -r -a sizes <<<"${SIZES:-16x16x6 32x32x8 64x64x10}"
read -r -a traffic <<<"${MOVERS:-0 10 20 40 60}"
read -r -a levels <<<"${LEVELS:-0 0.5 1}"
for size in "${sizes[@]}"; do
  for movers in "${traffic[@]}"; do
    for level in "${levels[@]}"; do
      dir="$out/$size-m$movers-d$level"
      [[ -f "$dir/summary.json" ]] && continue
      echo "fly: $size, $movers movers, deviation $level" >&2
      "${runner[@]}" "$exe" fly --procedural "$size" --density 0.2 --moving "$movers" --map-seed 1000 \
        --count "$episodes" --seed 1 --deviation "$level" \
        --planners gmaponet,gmaponet_shield,astar_replan,astar_static,apf,rrtstar \
        --policy "$here/models/gmaponet-3d" --out "$dir" "$@" >/dev/null
    done
  done
done
/usr/bin/python3 "$here/scripts/plot.py" fly "$out"/*/summary.csv --out "$out/fly.png"

#!/usr/bin/env bash
# The tables of docs/results/python.md: the environment's step from Python against the C++ step
# (median over 10^5 steps, three rounds); plan() from Python against `gmaponet plan`'s planner time
# on paper-flight (astar and gmaponet: warm, 6 alternating rounds of 10 plans in one process each;
# and in fresh processes, 21 runs each); the same episodes from Python and from the C++
# trainer (3 seeds x 4 episodes per environment, byte for byte); and what the module's
# position-independent build costs the planners (bench_astar of this build against one configured
# with -DGMAPONET_BUILD_PYTHON=OFF, den312d, 10 alternating rounds); then the page itself, with its
# provenance (commit, machine, date, load). A few minutes in full. QUICK=1: 2000 steps, one round,
# astar with 2 runs, one seed with 2 episodes, the build comparison only when NOPIC_BENCH_DIR is
# set (one round); writes the tables only (not the page).
#
#   NOPIC_BENCH_DIR=build-nopic/bench scripts/measure/python.sh [--quick] OUT_DIR
#
# PYTHON_MODULE_DIR: the folder holding the built package gmaponet/ (default: python/ beside the
# executable's folder, e.g. build/python). NOPIC_BENCH_DIR: the bench/ folder of a build configured
# with -DGMAPONET_BUILD_PYTHON=OFF and bench_astar built (required in full mode). Writes
# OUT_DIR/{env-step,plan-time-warm,plan-time,trainer-equivalence,pic-cost}.{csv,md}; see scripts/measure/lib.sh for
# GMAPONET, BENCH_DIR and RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init python "$@"
cd "$measure_root"
module_dir=${PYTHON_MODULE_DIR:-$(dirname "$(dirname "$gmaponet")")/python}
if [[ ! -f $module_dir/gmaponet/__init__.py ]]; then
  echo "python: no built module in $module_dir (build the _gmaponet target, or set PYTHON_MODULE_DIR)" >&2
  exit 77
fi
steps=100000 rounds=3 runs=21 planners=astar,gmaponet page=docs/results/python.md seeds=3 episodes=4 pic_rounds=10
warm_rounds=6 warm_repeat=10
((quick)) && steps=2000 rounds=1 runs=2 planners=astar page="" seeds=1 episodes=2 pic_rounds=1 warm_rounds=1 warm_repeat=2

provenance="$raw/provenance.md"
{
  commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  git diff --quiet HEAD -- 2>/dev/null || commit="$commit (with uncommitted changes)"
  cpu=$(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo)
  mem=$(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo)
  os=$(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME" || uname -s)
  echo "Commit \`$commit\`, $(date -u +%Y-%m-%d) ($(date -u +%H:%M) UTC). Machine: $os, $(nproc) cores ($cpu),"
  echo "> $mem RAM, Release build, $(/usr/bin/python3 --version 2>&1), NumPy $(/usr/bin/python3 -c 'import numpy; print(numpy.__version__)')."
  echo "> Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min); one measuring process${RUNNER:+ under \`$RUNNER\`}."
} >"$provenance"

# The position-independent build (this one, with the module) against one without it: bench_astar
# of each, alternating which runs first, each reporting Google Benchmark's CPU time per iteration.
# pic_built BENCH_DIR: the GMAPONET_BUILD_PYTHON value of the build holding BENCH_DIR.
pic_built() {
  sed -n 's/^GMAPONET_BUILD_PYTHON:BOOL=//p' "$(dirname "$1")/CMakeCache.txt" 2>/dev/null
}
if [[ -n ${NOPIC_BENCH_DIR:-} ]]; then
  nopic_dir="$(cd "$NOPIC_BENCH_DIR" && pwd)"
  pic_exe=$(bench_exe bench_astar)
  nopic_exe="$nopic_dir/bench_astar"
  [[ -x $nopic_exe ]] || { echo "python: $nopic_exe is not built (cmake --build <that build> --target bench_astar)" >&2; exit 2; }
  [[ $(pic_built "$bench_dir") == ON ]] || { echo "python: $bench_dir is not a build with the module" >&2; exit 2; }
  [[ $(pic_built "$nopic_dir") == OFF ]] ||
    { echo "python: NOPIC_BENCH_DIR $nopic_dir is not a build with -DGMAPONET_BUILD_PYTHON=OFF" >&2; exit 2; }
  # den312d only: A1's 3D sample takes a minute per run.
  filter=(--benchmark_filter=den312d)
  for ((r = 1; r <= pic_rounds; r++)); do
    order=(nopic pic)
    ((r % 2 == 0)) && order=(pic nopic)
    for build in "${order[@]}"; do
      exe=$pic_exe
      [[ $build == nopic ]] && exe=$nopic_exe
      cpu_run "$raw/pic-$build-$r.json" "$exe" --benchmark_format=json "${filter[@]}"
    done
  done
else
  ((quick)) || { echo "python: set NOPIC_BENCH_DIR (the bench/ folder of a build without the module)" >&2; exit 2; }
  pic_rounds=0
fi

export PYTHONPATH="$module_dir"
cpu_run "$raw/python_measure.txt" /usr/bin/python3 scripts/measure/python_measure.py \
  --out "$out" --gmaponet "$gmaponet" --steps "$steps" --rounds "$rounds" --plan-runs "$runs" \
  --planners "$planners" --warm-rounds "$warm_rounds" --warm-repeat "$warm_repeat" --equivalence-seeds "$seeds" --equivalence-episodes "$episodes" \
  --pic-rounds "$pic_rounds" --raw "$raw" --page "$page" --provenance "$provenance"
echo "python: tables written to $out (CPU ${cpu_s} s)" >&2

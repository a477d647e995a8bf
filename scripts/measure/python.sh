#!/usr/bin/env bash
# The tables of docs/results/python.md: the environment's step from Python against the C++ step
# (median over 10^5 steps, three rounds), and plan() from Python against `gmaponet plan`'s planner
# time on paper-flight (astar and gmaponet, 15 runs each); then the page itself, with its
# provenance (commit, machine, date, load). About two minutes in full. QUICK=1: 2000 steps, one
# round, astar with 2 runs; writes the tables only (not the page).
#
#   scripts/measure/python.sh [--quick] OUT_DIR
#
# PYTHON_MODULE_DIR: the folder holding the built package gmaponet/ (default: python/ beside the
# executable's folder, e.g. build/python). Writes OUT_DIR/{env-step,plan-time}.{csv,md}; see
# scripts/measure/lib.sh for GMAPONET and RUNNER.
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
steps=100000 rounds=3 runs=15 planners=astar,gmaponet page=docs/results/python.md
((quick)) && steps=2000 rounds=1 runs=2 planners=astar page=""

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

export PYTHONPATH="$module_dir"
cpu_run "$raw/python_measure.txt" /usr/bin/python3 scripts/measure/python_measure.py \
  --out "$out" --gmaponet "$gmaponet" --steps "$steps" --rounds "$rounds" --plan-runs "$runs" \
  --planners "$planners" --page "$page" --provenance "$provenance"
echo "python: tables env-step and plan-time written to $out (CPU ${cpu_s} s)" >&2

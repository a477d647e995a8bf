#!/usr/bin/env bash
# README command (a): install what is missing, build in Release, then run the main job on the
# embedded default — the whole pipeline on the built-in paper-flight scenario:
#   shipped G-MAPONet policy (models/gmaponet-3d) -> coarse waypoints
#   -> Ipopt trajectory stage (eq 32 under eqs 33-36, clearance, turn and acceleration limits)
#   -> validator -> every export (CSV, JSON, QGC WPL 110, QGroundControl .plan, GeoJSON).
# Output goes to out/paper-flight/; a short summary is printed.
#
#   scripts/run.sh [extra `gmaponet plan` options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"${here}/scripts/setup.sh"
"${here}/build/cli/gmaponet" plan --builtin paper-flight --planner gmaponet --policy "${here}/models/gmaponet-3d" \
  --smooth ipopt --export all --out "${here}/out/paper-flight" "$@"

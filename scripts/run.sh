#!/usr/bin/env bash
# README command (a): install what is missing, build in Release, then run the main job on the
# embedded default scenario and print a short summary. Output goes to out/paper-flight/.
#
#   scripts/run.sh [extra `gmaponet plan` options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"${here}/scripts/setup.sh"
out="${here}/out/paper-flight"
"${here}/build/cli/gmaponet" plan --builtin paper-flight --planner astar --out "${out}" "$@"

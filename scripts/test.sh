#!/usr/bin/env bash
# README command (b): install what is missing, build in Release, run the whole test suite.
#
#   scripts/test.sh [extra ctest options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"${here}/scripts/setup.sh"
cd "${here}/build"
ctest --output-on-failure --parallel "$(nproc 2>/dev/null || echo 2)" --timeout 1200 "$@"

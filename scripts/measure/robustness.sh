#!/usr/bin/env bash
# The table of docs/results/robustness.md: the fuzzing campaign, 10^6 executions per libFuzzer target
# (clang-14, ASan + UBSan) from its seed and regression corpora, one target at a time through
# fuzz/run.sh; executions, wall seconds (fuzz/run.sh's clock) and CPU seconds (user + sys, in the
# CSV), corpus, coverage, peak RSS, findings. About 15 minutes; QUICK=1 runs 2000 executions of two
# targets. The fuzzers are built into FUZZ_BUILD (default build-fuzz/) unless they are there already;
# with QUICK=1 nothing is built, and the script exits 77 (skipped) when they are missing.
#
#   scripts/measure/robustness.sh [--quick] OUT_DIR
#
# RUNS (default 1000000) executions per target. Writes OUT_DIR/fuzz-campaign.{csv,md}; see
# scripts/measure/lib.sh for RUNNER (the campaign behind the page ran with RUNNER="nice -n 19").
# It needs no gmaponet build (scripts/sanitize.sh runs its quick mode after the fuzz smoke).
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
MEASURE_NO_GMAPONET=1 measure_init robustness "$@"
cd "$measure_root"
build=${FUZZ_BUILD:-$measure_root/build-fuzz}
runs=${RUNS:-1000000}
targets=(movingai_map movingai_scen movingai_3dmap movingai_3dscen octomap_bt scenario_json delivery_json trajectory_json
  cvrplib_vrp cvrplib_sol solomon cli_options)
((quick)) && runs=2000 targets=(movingai_map cvrplib_sol)
missing=0
for t in "${targets[@]}"; do [[ -x $build/fuzz/${t}_fuzzer ]] || missing=1; done
if ((missing)); then
  if ((quick)); then
    echo "robustness: no fuzzers in $build (build them with fuzz/run.sh, or set FUZZ_BUILD): skipped" >&2
    exit 77
  fi
  cpu_run "$raw/build.txt" fuzz/run.sh --build "$build" --runs 1 --out "$raw/build-check" "${targets[@]}"
fi
echo "target,cpu_s" >"$raw/cpu.csv"
for t in "${targets[@]}"; do
  OK_CODES="0 1" cpu_run "$raw/$t.txt" fuzz/run.sh --no-build --build "$build" --runs "$runs" --out "$raw/$t" "$t"
  echo "$t,$cpu_s" >>"$raw/cpu.csv"
  ((rc == 0)) || echo "robustness: $t found something (exit $rc): see $raw/$t/" >&2
done
{
  head -n 1 "$raw/${targets[0]}/summary.csv"
  for t in "${targets[@]}"; do tail -n +2 "$raw/$t/summary.csv"; done
} >"$raw/summary.csv"
table fuzz-campaign "$raw/summary.csv" "$raw/cpu.csv"

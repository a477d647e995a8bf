#!/usr/bin/env bash
# The hostile-input part of CI (fuzz/README.md):
#  1. a separate AddressSanitizer + UndefinedBehaviorSanitizer build (gcc) of the parsers' libraries
#     (core, logistics), their unit tests and the fuzz replays; runs the parser tests and replays every
#     seed and regression corpus under the sanitizers;
#  2. when clang-14 is installed, a short libFuzzer smoke of every target (fuzz/run.sh, 20 s each),
#     then the fuzzing-campaign script of docs/results/robustness.md in quick mode.
#
#   scripts/sanitize.sh [--no-smoke] [--smoke-seconds N]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
smoke=1
seconds=20
while (($#)); do
  case "$1" in
    --no-smoke) smoke=0; shift ;;
    --smoke-seconds) seconds="$2"; shift 2 ;;
    *) echo "usage: scripts/sanitize.sh [--no-smoke] [--smoke-seconds N]" >&2; exit 2 ;;
  esac
done
jobs="$(nproc 2>/dev/null || echo 2)"
build="${here}/build-asan"

t0=$(date +%s)
cmake -S "${here}" -B "${build}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGMAPONET_PARSERS_ONLY=ON -DGMAPONET_SANITIZE=ON \
  >/dev/null
cmake --build "${build}" --parallel "${jobs}" >/dev/null
t1=$(date +%s)
# Parser and input-limit tests, the validator property test, the CVRPLIB reader, every corpus replay.
# detect_leaks: the replays must not leak either.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "${build}" --output-on-failure --parallel "${jobs}" --timeout 600 \
  -R 'MovingAi|Octomap|ScenarioJson|InputLimits|FlightExports|FlightTrack|ValidatorFault|Cvrplib\.Malformed|PublishedSolution|FuzzReplay'
t2=$(date +%s)
echo "sanitize: asan+ubsan build $((t1 - t0)) s, tests $((t2 - t1)) s"

if ((smoke)); then
  if command -v clang++-14 >/dev/null; then
    "${here}/fuzz/run.sh" --time "${seconds}" --out "${here}/build-fuzz/runs/smoke"
    t3=$(date +%s)
    echo "sanitize: fuzz smoke (build + ${seconds} s per target) $((t3 - t2)) s"
    # The campaign table's script (docs/results/robustness.md) in quick mode, on the fuzzers just built.
    QUICK=1 FUZZ_BUILD="${here}/build-fuzz" "${here}/scripts/measure/robustness.sh" "${here}/build-fuzz/runs/measure"
  else
    echo "sanitize: clang++-14 not installed, fuzz smoke skipped"
  fi
fi

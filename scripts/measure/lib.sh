# shellcheck shell=bash
# Sourced by the measurement scripts of scripts/measure/ (one per page of docs/results/): the
# arguments they all take, the executables, quick mode, CPU-time measurement and the tables.
#
#   scripts/measure/AREA.sh [--quick] OUT_DIR
#
# OUT_DIR receives TABLE.csv and TABLE.md for every table of docs/results/AREA.md and the raw outputs
# under OUT_DIR/raw/ (raw/commands.log lists every command run, raw/stderr.log their messages).
# --quick (or QUICK=1): a tiny seeded version of every table, seconds instead of hours, for the
# smoke tests; its numbers are not the pages' numbers.
# GMAPONET: the gmaponet executable (default build/cli/gmaponet). BENCH_DIR: the folder of the
# Google Benchmark executables (default: bench/ beside the executable's folder, e.g. build/bench).
# RUNNER: a prefix for every measured command (e.g. RUNNER="nice -n 10").
# Timings the scripts take themselves are CPU time (user + sys of the command and its children,
# bash's `time`); timings a tool reports are that tool's, under the column name it gives.
set -euo pipefail

measure_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

# measure_init NAME "$@": sets quick, out (absolute), gmaponet, bench_dir, runner, raw, and
# measure_args (the arguments after OUT_DIR, for the scripts that take more; the others refuse them).
measure_init() {
  measure_name=$1
  shift
  quick=${QUICK:-0}
  out=""
  measure_args=()
  while (($#)); do
    if [[ -n $out ]]; then
      measure_args=("$@")
      break
    fi
    case "$1" in
      --quick) quick=1 ;;
      -h | --help)
        sed -n '2,/^set -euo pipefail/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
        exit 0
        ;;
      -*)
        echo "$measure_name: unknown option $1 (usage: scripts/measure/$measure_name.sh [--quick] OUT_DIR)" >&2
        exit 2
        ;;
      *) out=$1 ;;
    esac
    shift
  done
  if [[ $quick != 0 && $quick != 1 ]]; then
    echo "$measure_name: QUICK must be 0 or 1, got '$quick'" >&2
    exit 2
  fi
  if [[ -z $out ]]; then
    echo "usage: scripts/measure/$measure_name.sh [--quick] OUT_DIR" >&2
    exit 2
  fi
  if ((${#measure_args[@]})) && [[ ${MEASURE_MORE_ARGS:-0} != 1 ]]; then
    echo "$measure_name: one output folder, got '$out' and '${measure_args[0]}'" >&2
    exit 2
  fi
  gmaponet=${GMAPONET:-$measure_root/build/cli/gmaponet}
  if [[ ${MEASURE_NO_GMAPONET:-0} != 1 ]]; then  # robustness.sh runs the fuzzers only
    if [[ ! -x $gmaponet ]]; then
      echo "$measure_name: $gmaponet is not an executable (build it, or set GMAPONET)" >&2
      exit 2
    fi
    gmaponet="$(cd "$(dirname "$gmaponet")" && pwd)/$(basename "$gmaponet")"
  fi
  bench_dir=${BENCH_DIR:-$(dirname "$(dirname "$gmaponet")")/bench}
  read -r -a runner <<<"${RUNNER:-}"
  mkdir -p "$out/raw"
  out="$(cd "$out" && pwd)"
  raw="$out/raw"
  : >"$raw/commands.log"
  : >"$raw/stderr.log"
}

# bench_exe NAME: the path of a Google Benchmark executable (exit 2 when it is not built).
bench_exe() {
  local exe="$bench_dir/$1"
  if [[ ! -x $exe ]]; then
    echo "$measure_name: $exe is not built (cmake --build build --target $1, or set BENCH_DIR)" >&2
    exit 2
  fi
  echo "$exe"
}

# cpu_run STDOUT_FILE CMD...: runs CMD (prefixed by RUNNER) with its stdout in STDOUT_FILE and its
# stderr appended to raw/stderr.log; sets cpu_s to the user + sys CPU seconds of CMD and its children,
# and rc to its exit code. Exits the script when the exit code is not one of OK_CODES (default "0";
# e.g. OK_CODES="0 1" for a command that exits 1 when no flight or leg succeeds).
cpu_run() {
  local stdout=$1 t TIMEFORMAT='%3U %3S'
  shift
  printf '%q ' "$@" >>"$raw/commands.log"
  echo >>"$raw/commands.log"
  rc=0
  t=$({ time "${runner[@]}" "$@" >"$stdout" 2>>"$raw/stderr.log"; } 2>&1) || rc=$?
  # shellcheck disable=SC2034  # cpu_s and rc are the callers'
  cpu_s=$(awk '{ printf "%.3f", $1 + $2 }' <<<"${t##*$'\n'}")
  if [[ " ${OK_CODES:-0} " != *" $rc "* ]]; then
    echo "$measure_name: exit $rc from: $*" >&2
    tail -n 20 "$raw/stderr.log" >&2
    exit 1
  fi
}

# fly_run DIR FLY-OPTIONS...: one `gmaponet fly` run on the procedural maps of the flight pages
# (density 0.2, map seeds 1000.., traffic seeds 1..: common random numbers) into DIR, skipped when
# DIR/summary.json exists. Exit 1 (no flight of the run arrived, which its table shows) is accepted.
fly_run() {
  local dir=$1
  shift
  [[ -f $dir/summary.json ]] && return 0
  echo "$measure_name: $*" >&2
  OK_CODES="0 1" cpu_run "$dir.out" "$gmaponet" fly --density 0.2 --map-seed 1000 --seed 1 "$@" --out "$dir"
}

# table NAME INPUTS...: OUT/NAME.csv and OUT/NAME.md from the raw outputs (scripts/measure/tables.py).
table() {
  local name=$1
  shift
  /usr/bin/python3 "$measure_root/scripts/measure/tables.py" "$name" "$out" "$@"
  echo "$measure_name: table $name written to $out" >&2
}

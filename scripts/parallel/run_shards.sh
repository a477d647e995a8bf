#!/usr/bin/env bash
# Runs a gmaponet sweep as N shards with GNU parallel — on this machine (-j J) or over ssh hosts
# (--sshloginfile FILE) — then merges them.
#
#   scripts/parallel/run_shards.sh --shards N --out DIR [--jobs J] [--sshloginfile FILE] [--gmaponet PATH] \
#       -- COMMAND OPTIONS...
#
#   scripts/parallel/run_shards.sh --shards 4 --jobs 2 --out study -- experiment --preset table1 --seeds 1-10
#   scripts/parallel/run_shards.sh --shards 32 --sshloginfile hosts --out "$SCRATCH"/study -- experiment ...
#
# Over ssh, every host must see gmaponet and DIR at the same absolute paths (a shared filesystem such
# as the cluster's $SCRATCH; shards stage their units under hidden names and rename them into place).
# Without one, give each host its own DIR and merge the copies afterwards:
# `gmaponet merge DIR host1/DIR host2/DIR`.
# parallel's job log is DIR/parallel.log, each shard's output DIR/parallel/1/<I>/; rerun the failed shards with the same command plus
# --retry-failed (finished units are kept, a killed training run resumes from its saved state).
set -euo pipefail

die() { echo "run_shards: $*" >&2; exit 2; }

shards="" out="" jobs="" hosts="" exe="${GMAPONET:-}" retry=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) shards=${2:-}; shift 2 ;;
    --out) out=${2:-}; shift 2 ;;
    --jobs) jobs=${2:-}; shift 2 ;;
    --sshloginfile) hosts=${2:-}; shift 2 ;;
    --gmaponet) exe=${2:-}; shift 2 ;;
    --retry-failed) retry=(--retry-failed); shift ;;
    --) shift; break ;;
    *) die "unknown option '$1'" ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "--shards: expected a whole number >= 1, got '$shards'"
[[ -n $out ]] || die "--out: the sweep folder is required"
[[ $# -gt 0 ]] || die "no gmaponet command after --"
[[ $1 == experiment || $1 == bench ]] || die "the command must be experiment or bench, got '$1'"
for a in "$@"; do
  case "$a" in --shard|--shard=*|--out|--out=*|--out-dir|--out-dir=*) die "drop $a: run_shards.sh sets it" ;; esac
done
command -v parallel >/dev/null || die "GNU parallel not found (scripts/setup.sh installs it)"
if [[ -z $exe ]]; then exe=$(command -v gmaponet || true); fi
[[ -n $exe && -x $exe ]] || die "gmaponet not found: put it on PATH or pass --gmaponet PATH"
exe=$(cd "$(dirname "$exe")" && pwd)/$(basename "$exe")
"$exe" "$@" --list-units >/dev/null || die "gmaponet rejected the command (message above)"
mkdir -p "$out"
out=$(cd "$out" && pwd)
out_option=--out
[[ $1 == bench ]] && out_option=--out-dir

where=(-j "${jobs:-$(nproc)}")
[[ -n $hosts ]] && where=(--sshloginfile "$hosts" -j "${jobs:-1}")
# One shard per job, each on one thread (-q: the command's words are passed as they are); each
# shard's output goes to DIR/parallel/1/<I>/stdout and stderr.
status=0
parallel -q "${where[@]}" --joblog "$out/parallel.log" "${retry[@]}" --results "$out/parallel" \
  env OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$exe" "$@" --shard {}/"$shards" "$out_option" "$out" \
  ::: $(seq 0 $((shards - 1))) >/dev/null || status=$?
if [[ $status -ne 0 ]]; then
  echo "run_shards: $status shard(s) failed (see $out/parallel.log); rerun with --retry-failed" >&2
  exit 1
fi
"$exe" merge "$out"

#!/usr/bin/env bash
# Submits a gmaponet sweep to Slurm as a job array of N shards and a merge job that runs when every
# task succeeded; prints the two job ids.
#
#   scripts/slurm/submit.sh --shards N --out DIR [--array LIST] [--gmaponet PATH] -- COMMAND OPTIONS...
#
#   scripts/slurm/submit.sh --shards 16 --out "$SCRATCH"/study -- experiment --preset table1,table2 --seeds 1-10
#   scripts/slurm/submit.sh --shards 8 --out "$SCRATCH"/b -- bench --scen data/... --planners astar,rrtstar
#
# DIR must be on a filesystem every node sees, such as the cluster's $SCRATCH (shards write their unit
# folders there; units are staged under hidden names and renamed into place, so a shared POSIX
# filesystem such as NFS or Lustre is enough). Task logs: DIR/slurm/<job>_<task>.out. Cluster options (partition, account,
# time limit, ...) come from sbatch's own environment variables: SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ...
#
# Rerunning failed tasks: submit the same command with --array 3,7 (the shard indices that failed;
# the merge job's error names them). Finished units are kept; a unit killed mid-training resumes from
# its last saved state. The new merge job waits for those tasks only.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
die() { echo "submit: $*" >&2; exit 2; }

shards="" out="" array="" exe="${GMAPONET:-}"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) shards=${2:-}; shift 2 ;;
    --out) out=${2:-}; shift 2 ;;
    --array) array=${2:-}; shift 2 ;;
    --gmaponet) exe=${2:-}; shift 2 ;;
    --) shift; break ;;
    *) die "unknown option '$1' (usage: submit.sh --shards N --out DIR [--array LIST] [--gmaponet PATH] -- COMMAND ...)" ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "--shards: expected a whole number >= 1, got '$shards'"
[[ -n $out ]] || die "--out: the sweep folder is required"
[[ $# -gt 0 ]] || die "no gmaponet command after --"
[[ $1 == experiment || $1 == bench ]] || die "the command must be experiment or bench, got '$1'"
for a in "$@"; do
  case "$a" in --shard|--shard=*|--out|--out=*|--out-dir|--out-dir=*) die "drop $a: submit.sh sets it" ;; esac
done
[[ -n $array ]] || array="0-$((shards - 1))"
[[ $array =~ ^[0-9,-]+$ ]] || die "--array: expected task ids like 0-7 or 3,7, got '$array'"
if [[ -z $exe ]]; then exe=$(command -v gmaponet || true); fi
[[ -n $exe && -x $exe ]] || die "gmaponet not found: put it on PATH or pass --gmaponet PATH"
exe=$(cd "$(dirname "$exe")" && pwd)/$(basename "$exe")
command -v sbatch >/dev/null || die "sbatch not found"

# Bad options fail here, before anything is queued.
"$exe" "$@" --list-units >/dev/null || die "gmaponet rejected the command (message above)"

mkdir -p "$out/slurm"
out=$(cd "$out" && pwd)
export GMAPONET="$exe"
array_job=$(sbatch --parsable --export=ALL --array="$array" --output="$out/slurm/%A_%a.out" \
  "$here/array.sbatch" "$shards" "$out" "$@")
array_job=${array_job%%;*}
merge_job=$(sbatch --parsable --export=ALL --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$out/slurm/merge-%j.out" "$here/merge.sbatch" "$out")
merge_job=${merge_job%%;*}
echo "array job: $array_job (tasks $array of $shards shards)"
echo "merge job: $merge_job (after every task succeeded; writes $out's reports)"

#!/usr/bin/env bash
# One shard of a gmaponet sweep per array task (submitted by scripts/slurm/submit.sh).
#   sbatch --array=0-(N-1) array.sbatch N OUT gmaponet-command-and-options...
# Task I runs `gmaponet ... --shard I/N` into OUT (a folder every node sees). N is passed, not read
# from $SLURM_ARRAY_TASK_COUNT: a resubmission of failed tasks (--array=3,7) has a task count of 2
# but must keep the sweep's shard count.
#SBATCH --job-name=gmaponet-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
shards=$1
out=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?run this through sbatch --array}"
# One CPU per task: LibTorch, OpenMP and OpenBLAS on one thread (gmaponet sets LibTorch's itself).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
# The output option of the command: experiment writes into --out DIR, bench into --out-dir DIR.
out_option=--out
[[ $1 == bench ]] && out_option=--out-dir
echo "gmaponet shard ${SLURM_ARRAY_TASK_ID}/${shards} on $(hostname) (job ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID})"
exec "${GMAPONET:-gmaponet}" "$@" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" "$out_option" "$out"

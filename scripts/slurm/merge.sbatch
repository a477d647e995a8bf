#!/usr/bin/env bash
# The merge of a sharded sweep, submitted by scripts/slurm/submit.sh with
# --dependency=afterok:<array job>: writes OUT's reports from its unit folders. It fails (exit 2,
# naming them) when units are missing, so a task that failed or never ran cannot go unnoticed.
#   sbatch --dependency=afterok:JOB merge.sbatch OUT
#SBATCH --job-name=gmaponet-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
exec "${GMAPONET:-gmaponet}" merge "$1"

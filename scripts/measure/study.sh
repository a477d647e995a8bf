#!/usr/bin/env bash
# The tables of docs/results/study.md: the paper's Tables 1-3 and Figures 9-10 as a study, seed by
# seed in both observation modes (21 units per seed and mode: trainings to NE 500 with evaluations of
# their 100/300/500 checkpoints, or APF), aggregated over the seeds, then both modes side by side
# (scripts/study_tables.py) with both claims summaries. About 1.6 CPU hours for 10 seeds; QUICK=1
# runs Table 3 with seed 1 at NE 10 in both modes.
#
#   scripts/measure/study.sh [--quick] OUT_DIR
#
# SEEDS (default 10) is the number of seeds. Finished units in OUT_DIR/raw/<mode>/ are reused, so an
# interrupted run resumes. Writes OUT_DIR/study-tables.md and OUT_DIR/study.csv (both modes'
# results.csv), and with more than one seed OUT_DIR/study-power.md (scripts/study_power.py); see
# scripts/measure/lib.sh for GMAPONET and RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init study "$@"
cd "$measure_root"
# glibc keeps LibTorch's large buffers instead of returning them to the kernel on every free
# (2.6x less CPU per unit, identical rows).
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=268435456:glibc.malloc.trim_threshold=268435456

presets=table1,table2,table3,fig9,fig10 seeds=${SEEDS:-10} extra=()
((quick)) && presets=table3 seeds=1 extra=(--ne 10 --eval-episodes 2)
for mode in paper full; do
  for ((s = 1; s <= seeds; s++)); do
    cpu_run "$raw/$mode-seed$s.json" "$gmaponet" experiment --preset "$presets" --seeds "$s" --observation "$mode" \
      "${extra[@]}" --out "$raw/$mode"
    echo "$mode seed $s: $cpu_s CPU s" >>"$raw/cpu.log"
  done
  # Aggregate over every seed (reuses every unit: nothing is trained again).
  if ((seeds > 1)); then
    cpu_run "$raw/$mode-all.json" "$gmaponet" experiment --preset "$presets" --seeds "1-$seeds" --observation "$mode" \
      "${extra[@]}" --out "$raw/$mode"
  fi
done
table study "$raw/paper" "$raw/full"
# Size, equivalence and power of the single-comparison claims from both claims summaries (a quick run
# has one seed: no interval, nothing to size).
if ((seeds > 1)); then
  /usr/bin/python3 "$measure_root/scripts/study_power.py" "$raw/paper/claims.md" "$raw/full/claims.md" \
    >"$out/study-power.md"
  echo "study: table study-power written to $out" >&2
fi

#!/usr/bin/env bash
# The tables of docs/results/trajectory.md: solve time against waypoints (Ipopt exact / L-BFGS,
# NLopt SLSQP, lazy vs up-front mover rows), NLopt that scales, the built-in scenarios through
# `gmaponet plan --smooth ipopt|nlopt`, Ipopt before / after the relaxed start (5 repetitions) and
# the Ipopt option sweep. CPU time of each solve (Google Benchmark's cpu_time). QUICK=1 runs every
# table at 10 waypoints, one repetition, the first option set only.
#
#   scripts/measure/trajectory.sh [--quick] OUT_DIR
#
# Writes OUT_DIR/{smoother-sizes,nlopt-scaling,builtin-smoothing,ipopt-levers,ipopt-quiet,
# ipopt-options}.{csv,md}; see scripts/measure/lib.sh for GMAPONET, BENCH_DIR, RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init trajectory "$@"
cd "$measure_root"
smoother=$(bench_exe bench_smoother)

sizes=10,50,100,500 nlopt_sizes=10,20,30,50,100,500 reps=5
((quick)) && sizes=10 nlopt_sizes=10 reps=1
arg() { tr ',' '|' <<<"$1"; }

# Solve time against waypoints.
cpu_run "$raw/sizes.json" "$smoother" --benchmark_format=json \
  --benchmark_filter="^BM_(Ipopt|IpoptAllRows|IpoptLbfgs|NloptWith/slsqp|NloptAllRowsWith/slsqp)/($(arg "$sizes"))(/|$)"
table smoother-sizes "$raw/sizes.json" "$sizes"

# NLopt that scales: AUGLAG_SPARSE against Ipopt and NLopt's dense algorithms (SLSQP to 50
# waypoints, MMA / CCSAQ / LD_AUGLAG at 10 and 50: beyond, each costs minutes).
small=10,50
((quick)) && small=10
cpu_run "$raw/nlopt.json" "$smoother" --benchmark_format=json \
  --benchmark_filter="^BM_(Ipopt|NloptWith/auglag_sparse)/($(arg "$nlopt_sizes"))(/|$)|^BM_NloptWith/slsqp/($(arg "${nlopt_sizes%,100,500}"))(/|$)|^BM_NloptWith/(auglag|ccsaq|mma)/($(arg "$small"))(/|$)"
table nlopt-scaling "$raw/nlopt.json" "$nlopt_sizes"

# The built-in scenarios: the exact A* path smoothed by Ipopt and by NLopt's default.
specs=()
scenarios=(paper-3d paper-flight)
((quick)) && scenarios=(paper-3d)
for s in "${scenarios[@]}"; do
  for solver in ipopt nlopt; do
    cpu_run "$raw/plan-$s-$solver.txt" "$gmaponet" plan --builtin "$s" --planner astar --smooth "$solver" \
      --export all --out "$raw/plan-$s-$solver"
  done
  specs+=("$s=$raw/plan-$s-ipopt/summary.json,$raw/plan-$s-nlopt/summary.json")
done
table builtin-smoothing "${specs[@]}"

# Ipopt before and after the relaxed start, each lever alone; medians of 5 repetitions.
cpu_run "$raw/levers.json" "$smoother" --benchmark_format=json --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only="$( ((reps > 1)) && echo true || echo false)" \
  --benchmark_filter="^BM_Ipopt(Before|CoarseStart|RefineOnce)?/($(arg "$sizes"))(/|$)"
table ipopt-levers "$raw/levers.json" "$sizes"

# The Ipopt option sweep from the coarse start (BM_IpoptBefore), one bench_smoother run per option set.
option_sets=(
  "ours (monotone μ, tol 1e-6)|"
  "mu_init 1e-2|mu_init=1e-2"
  "mu_init 1e-3|mu_init=1e-3"
  "mu_init 1e-4|mu_init=1e-4"
  "mu_strategy adaptive|mu_strategy=adaptive"
  "mu_init 1e-3 + bound_push = bound_frac = 1e-4|mu_init=1e-3 bound_push=1e-4 bound_frac=1e-4"
  "mu_init 1e-4 + bound_push = bound_frac = 1e-5|mu_init=1e-4 bound_push=1e-5 bound_frac=1e-5"
  "tol 1e-5|tol=1e-5"
  "MUMPS pivot order AMD|mumps_pivot_order=0"
  "MUMPS pivot order AMF|mumps_pivot_order=2"
  "MUMPS pivot order QAMD|mumps_pivot_order=6"
  "mumps_scaling 0|mumps_scaling=0"
  "mumps_permuting_scaling 0|mumps_permuting_scaling=0"
  "nlp_scaling_method none|nlp_scaling_method=none"
  "max_soc 0|max_soc=0"
  "ours (monotone μ, tol 1e-6), again|")
((quick)) && option_sets=("${option_sets[0]}")
at=50
((quick)) && at=10
results=()
i=0
for set in "${option_sets[@]}"; do
  label=${set%%|*} options=${set#*|}
  flags=()
  for o in $options; do flags+=("--ipopt_option=$o"); done
  cpu_run "$raw/options-$i.json" "$smoother" "${flags[@]}" --benchmark_format=json \
    --benchmark_filter="^BM_IpoptBefore/($(arg "$sizes"))(/|$)"
  results+=("$label=$raw/options-$i.json")
  i=$((i + 1))
done
table ipopt-options "$sizes" "$at" "${results[@]}"

#!/usr/bin/env bash
# The tables of docs/results/planners.md: A* speed (bench_astar), JPS against A* (bench_jps), the
# benchmark planners on the built-in scenarios and A1.3dmap, the RRT* family before / after its levers
# (bench_ompl), the shipped policy on unseen maps (eval), against the benchmark planners (bench), the
# safety shield, and decision times (bench_rl). Hours in full; QUICK=1 runs a seeded miniature of each
# table.
#
#   scripts/measure/planners.sh [--quick] OUT_DIR
#
# Writes OUT_DIR/{astar-speed,jps-speed,peers,planners-builtin,ompl-levers,policy-eval,
# policy-vs-planners,shield,decision-speed}.{csv,md} (peers only where a peer is installed); see scripts/measure/lib.sh for GMAPONET, BENCH_DIR, RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init planners "$@"
cd "$measure_root"
policy=models/gmaponet-3d
astar_bench=$(bench_exe bench_astar)
ompl_bench=$(bench_exe bench_ompl)
rl_bench=$(bench_exe bench_rl)

# A* speed: every den312d problem 20 times, 100 seeded A1 problems once.
filter=.
((quick)) && filter=den312d
cpu_run "$raw/astar.json" "$astar_bench" --benchmark_filter="$filter" --benchmark_format=json
table astar-speed "$raw/astar.json"

# Jump point search against A*: every problem of the 2D Moving AI maps data/ holds among den312d,
# lak303d, brc202d and arena; thread CPU time, alternating rounds, every length checked equal.
jps_bench=$(bench_exe bench_jps)
rounds=10
((quick)) && rounds=1
scens=()
for m in den312d lak303d brc202d arena; do
  if [[ -f data/movingai/2d/$m.map.scen ]]; then scens+=(--scen "data/movingai/2d/$m.map.scen"); fi
done
cpu_run "$raw/jps.txt" "$jps_bench" "${scens[@]}" --rounds "$rounds" --out "$raw/jps.csv" \
  --problems-out "$raw/jps-problems.csv"
table jps-speed "$raw/jps.csv"

# The peers on the same problems (bench/peers/peers.sh: PathFinding.js from npm, networkx from
# Debian; each left out with a message where absent, and no table without any): OUT/peers.md. Quick
# mode: one round on arena, and no npm install (PathFinding.js only where it is installed already).
peer_rounds=5 install=1
((quick)) && peer_rounds=1 install=0 scens=(--scen data/movingai/2d/arena.map.scen)
peer_scens=()
for ((i = 1; i < ${#scens[@]}; i += 2)); do peer_scens+=("${scens[i]}"); done
cpu_run "$raw/peers.txt" env BENCH_JPS="$jps_bench" PEERS_DIR="$(dirname "$bench_dir")/peers" PEERS_INSTALL=$install \
  bash bench/peers/peers.sh --rounds "$peer_rounds" "$raw/peers" "${peer_scens[@]}"
if [[ -f $raw/peers/peers.md ]]; then
  cp "$raw/peers/peers.md" "$raw/peers/peers.csv" "$out/"
  echo "$measure_name: table peers written to $out" >&2
fi

# Benchmark planners on the built-ins and A1 (10 seeded runs each; 20 A1 problems).
problems=20 repeats=10 budget=()
((quick)) && problems=1 repeats=1 budget=(--time-budget-ms 50)
cpu_run "$raw/builtin.json" "$gmaponet" bench --builtin paper-3d,paper-flight \
  --scen data/movingai/3d/A1.3dmap.3dscen --max-problems "$problems" --repeat "$repeats" \
  --planners astar,rrtstar,informed_rrtstar,bitstar,apf "${budget[@]}" --out "$raw/builtin-rows.csv"
table planners-builtin "$raw/builtin.json" "$problems" "$repeats"

# The RRT* family before and after the sampling-region and tree-root levers.
problems=100 budget=()
((quick)) && problems=2 budget=(--time-budget-ms 50)
maps=(A1.3dmap Simple.3dmap)
((quick)) && maps=(Simple.3dmap)
ompl=()
for m in "${maps[@]}"; do
  cpu_run "$raw/ompl-$m.txt" "$ompl_bench" --scen "data/movingai/3d/$m.3dscen" --max-problems "$problems" \
    --planners rrtstar,informed_rrtstar,bitstar "${budget[@]}" \
    --config after=region=query --config before=region=map,root=start
  ompl+=("$raw/ompl-$m.txt")
done
table ompl-levers "${ompl[@]}"

# The shipped policy on unseen maps: 200 episodes per family, 1000 for the two tighter rows.
evals=()
eval_row() {  # LABEL FILE eval-options...
  local label=$1 file=$2
  shift 2
  cpu_run "$raw/$file" "$gmaponet" eval --policy "$policy" "$@"
  evals+=("$label=$raw/$file")
}
n=200 big=1000
((quick)) && n=5 big=10
eval_row "16×16×6, 6 movers (the training family, unseen seeds)" eval-16-m6.json \
  --env procedural --size 16x16x6 --density 0.2 --moving 6 --episodes "$n" --seed 1
eval_row "paper-3d (fixed map, \`--env paper-3d --episodes 1\`)" eval-paper-3d.json --env paper-3d --episodes 1
if ((!quick)); then
  eval_row "16×16×6, no movers" eval-16-m0.json --env procedural --size 16x16x6 --density 0.2 --moving 0 \
    --episodes "$n" --seed 1
  eval_row "32×32×8, 8 movers (larger than any training map)" eval-32-m8.json --env procedural --size 32x32x8 \
    --density 0.2 --moving 8 --episodes "$n" --seed 1
  eval_row "32×32×8, 16 movers" eval-32-m16.json --env procedural --size 32x32x8 --density 0.2 --moving 16 \
    --episodes "$n" --seed 1
  eval_row "32×32×8, 8 movers, $big episodes (\`--episodes $big --seed 7\`)" eval-32-m8-big.json --env procedural \
    --size 32x32x8 --density 0.2 --moving 8 --episodes "$big" --seed 7
fi
eval_row "16×16×6, 6 movers, $big episodes (\`--episodes $big --seed 7\`)" eval-16-m6-big.json --env procedural \
  --size 16x16x6 --density 0.2 --moving 6 --episodes "$big" --seed 7
table policy-eval "${evals[@]}"

# The safety shield on the same maps, 6 and 16 movers (the 6-mover bare run is the row above).
shields=()
for m in 6 16; do
  ((quick)) && ((m == 16)) && continue
  if ((m != 6)); then
    cpu_run "$raw/eval-16-m$m-big.json" "$gmaponet" eval --policy "$policy" --env procedural --size 16x16x6 \
      --density 0.2 --moving "$m" --episodes "$big" --seed 7
  fi
  cpu_run "$raw/eval-16-m$m-big-shield.json" "$gmaponet" eval --policy "$policy" --env procedural --size 16x16x6 \
    --density 0.2 --moving "$m" --episodes "$big" --seed 7 --shield
  label="$m movers (the training family)"
  ((m == 16)) && label="$m movers (denser than training)"
  shields+=("$label=$raw/eval-16-m$m-big.json,$raw/eval-16-m$m-big-shield.json")
done
table shield "${shields[@]}"

# The policy against the benchmark planners on 100 unseen maps per family (map seeds 1000-1099).
count=100 budget_ms=500
((quick)) && count=2 budget_ms=50
for fam in 16x16x6:6 32x32x8:8; do
  size=${fam%:*} movers=${fam#*:}
  cpu_run "$raw/bench-$size.json" "$gmaponet" bench --procedural "$size" --count "$count" --density 0.2 \
    --moving "$movers" --map-seed 1000 --planners astar,gmaponet,gmaponet_shield,rrtstar,informed_rrtstar,bitstar,apf \
    --policy "$policy" --time-budget-ms "$budget_ms" --out "$raw/bench-$size-rows.csv"
done
table policy-vs-planners "$raw/bench-16x16x6.json" "$raw/bench-32x32x8.json" "16×16×6, 6 movers" "32×32×8, 8 movers"

# Decision times: training throughput and per-decision latency of every algorithm.
filter=.
((quick)) && filter='/0/0/'
cpu_run "$raw/rl.json" "$rl_bench" --benchmark_filter="$filter" --benchmark_format=json
table decision-speed "$raw/rl.json"

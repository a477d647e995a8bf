#!/usr/bin/env bash
# The tables of docs/results/delivery.md: `gmaponet solve` end to end on A-n32-k5 placed on
# paper-flight (HGS and construction routers, smoothed and flown as planned), the deadline instance
# (lateness weight 0 / 10, 3 / 5 UAVs: MTCR on the flown sorties) and fleet deconfliction (none,
# delay, reroute, auto). CPU s = user + sys of each solve command. QUICK=1 runs P-n16-k8 end to end
# (flown as planned), the deadline instance as shipped (weight 10, 3 UAVs) and P-n16-k8 with 3 UAVs
# undeconflicted and `auto`.
#
#   scripts/measure/delivery.sh [--quick] OUT_DIR
#
# Writes OUT_DIR/{end-to-end,deadlines,fleet}.{csv,md}; see scripts/measure/lib.sh for GMAPONET, RUNNER.
set -euo pipefail
# shellcheck source=scripts/measure/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
measure_init delivery "$@"
cd "$measure_root"

solve() {  # NAME solve-options...: DIR raw/NAME, CPU seconds in raw/NAME.cpu
  local name=$1
  shift
  # exit 1: a leg failed or a drop missed its window; the report says which, and the table shows it.
  OK_CODES="0 1" cpu_run "$raw/$name.txt" "$gmaponet" solve "$@" --out "$raw/$name"
  echo "$cpu_s" >"$raw/$name.cpu"
}

# End to end.
inst=A-n32-k5 fleet_n=3
((quick)) && inst=P-n16-k8
rows=()
for run in hgs:ipopt construction:ipopt hgs:none; do
  router=${run%:*} smooth=${run#*:}
  ((quick)) && [[ $run != hgs:none ]] && continue
  solve "e2e-$router-$smooth" --cvrp "data/vrp/cvrp/$inst.vrp" --builtin paper-flight --fleet "$fleet_n" \
    --capacity-kg 3 --router "$router" --smooth "$smooth"
  rows+=("$inst, $fleet_n UAVs|$router|$smooth=$raw/e2e-$router-$smooth/delivery.json,$raw/e2e-$router-$smooth.cpu")
done
table end-to-end "${rows[@]}"

# Deadlines and MTCR: the instance as shipped (lateness weight 10), with weight 0, with 5 UAVs.
base=data/vrp/delivery/A-n32-k5-deadlines.json
rows=()
for w in 0 10; do
  for uavs in 3 5; do
    ((quick)) && ((uavs == 5 || w == 0)) && continue
    file="$raw/deadlines-w$w-u$uavs.json"
    /usr/bin/python3 - "$base" "$file" "$w" "$uavs" <<'EOF'
import json, sys
src, dst, weight, uavs = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
d = json.load(open(src))
d["lateness_weight"] = weight
d["fleet"]["count"] = uavs
json.dump(d, open(dst, "w"), indent=1)
EOF
    solve "deadlines-w$w-u$uavs" --instance "$file"
    rows+=("A-n32-k5, 10 deadlines of 150 s|$w|$uavs=$raw/deadlines-w$w-u$uavs/delivery.json,$raw/deadlines-w$w-u$uavs.cpu")
  done
done
table deadlines "${rows[@]}"

# Fleet deconfliction.
runs=("A-n32-k5:3:none" "A-n32-k5:3:delay" "A-n32-k5:3:reroute" "A-n32-k5:3:auto" "A-n32-k5:6:none" "A-n32-k5:6:auto"
  "P-n16-k8:8:none" "P-n16-k8:8:delay" "P-n16-k8:8:auto")
((quick)) && runs=("P-n16-k8:3:none" "P-n16-k8:3:auto")
rows=()
for r in "${runs[@]}"; do
  IFS=: read -r i n mode <<<"$r"
  solve "fleet-$i-$n-$mode" --cvrp "data/vrp/cvrp/$i.vrp" --builtin paper-flight --fleet "$n" --capacity-kg 3 \
    --deconflict "$mode" --export all
  label="$i, $n"
  [[ $i == P-n16-k8 && $n == 8 && $mode == none ]] && label="$i, $n (denser: 8 sorties at once)"
  rows+=("$label|$mode=$raw/fleet-$i-$n-$mode/delivery.json")
done
table fleet "${rows[@]}"

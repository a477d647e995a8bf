#!/usr/bin/env bash
# scripts/plot.py draws every figure from CSV files of the shapes gmaponet writes, and rejects a
# missing file or column with exit 2, one message naming it, and no figure left behind.
set -euo pipefail
plot="$1/scripts/plot.py"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

mkdir -p "$tmp/run-a" "$tmp/run-b" "$tmp/flight"
for run in run-a run-b; do
  {
    echo "episode,return,success,collision,steps,policy_loss,value_loss,kl,rollback"
    for i in $(seq 1 40); do echo "$i,0.$((i % 10)),$((i % 3 == 0 ? 1 : 0)),0,12,0.1,0.2,0.001,0"; done
  } >"$tmp/$run/episodes.csv"
done
cat >"$tmp/rows.csv" <<'CSV'
planner,map,problem,run,start,goal,optimal_length,optimum_source,status,solved,valid,length,length_ratio,time_ms,min_clearance_m,iterations,tree_size,expansions
astar,m,0,0,0 0 0,5 5 3,10,astar,success,1,1,10,1.0,2.5,5,,,48
apf,m,0,0,0 0 0,5 5 3,10,astar,success,1,1,9.5,0.95,0.2,4,100,,
apf,m,0,1,0 0 0,5 5 3,10,astar,no_path,0,0,0,0,0.3,0,120,,
CSV
cat >"$tmp/flight/path.csv" <<'CSV'
index,x_m,y_m,z_m,t_s
0,0,0,10,0
1,100,50,20,12
CSV
cat >"$tmp/flight/trajectory.csv" <<'CSV'
t_s,x_m,y_m,z_m,lat_deg,lon_deg,alt_m,speed_mps
0,0,0,10,32,118,20,10
5,50,25,15,32.0004,118.0005,25,11
12,100,50,20,32.0009,118.0010,30,11
CSV

/usr/bin/python3 "$plot" training "$tmp/run-a" "$tmp/run-b" --window 5 --out "$tmp/training.png"
/usr/bin/python3 "$plot" bench "$tmp/rows.csv" --out "$tmp/bench.png"
/usr/bin/python3 "$plot" trajectory "$tmp/flight" --out "$tmp/trajectory.png"
for f in training bench trajectory; do
  [[ -s "$tmp/$f.png" ]] || { echo "FAIL: $f.png not written"; exit 1; }
  [[ "$(head -c 4 "$tmp/$f.png" | od -An -tx1 | tr -d ' ')" == "89504e47" ]] || { echo "FAIL: $f.png is not a PNG"; exit 1; }
done

expect_bad() {  # expect_bad TEXT_IN_MESSAGE ARGS...
  local want="$1"
  shift
  set +e
  /usr/bin/python3 "$plot" "$@" --out "$tmp/bad.png" 2>"$tmp/err"
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || { echo "FAIL: exit $rc for $*"; exit 1; }
  grep -q -- "$want" "$tmp/err" || { echo "FAIL: message '$(cat "$tmp/err")' lacks '$want'"; exit 1; }
  [[ $(wc -l <"$tmp/err") -eq 1 ]] || { echo "FAIL: more than one line on stderr for $*"; exit 1; }
  [[ ! -e "$tmp/bad.png" && ! -e "$tmp/bad.png.tmp.png" ]] || { echo "FAIL: a figure was left behind for $*"; exit 1; }
}
expect_bad "$tmp/missing.csv: file not found" bench "$tmp/missing.csv"
cut -d, -f1-12 "$tmp/rows.csv" >"$tmp/short.csv"
expect_bad "missing column 'length_ratio'" bench "$tmp/short.csv"
sed 's/^5,50/5,fifty/' "$tmp/flight/trajectory.csv" >"$tmp/t.csv" && mkdir -p "$tmp/badflight" && mv "$tmp/t.csv" "$tmp/badflight/trajectory.csv"
expect_bad "column 'x_m' has a non-number 'fifty'" trajectory "$tmp/badflight"
echo "plot.py: all figures drawn, bad input rejected"

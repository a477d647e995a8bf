#!/usr/bin/env bash
# The peers' length check (bench/peers/compare.py): equal lengths pass, a planted mismatch, a
# problem our A* did not answer and a failed peer search fail it (exit 1, naming tool, map and
# line), a malformed round is refused (exit 2); and bench/peers/peers.sh without any peer says so
# and exits 0 without a table.
#
#   tests/scripts/peers_test.sh SOURCE_DIR BENCH_JPS
set -euo pipefail
src=$1 bench_jps=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
compare=("/usr/bin/python3" "$src/bench/peers/compare.py")
fail() { echo "FAIL: $*"; exit 1; }

cat >"$tmp/ours.csv" <<'CSV'
map,line,start_x,start_y,goal_x,goal_y,optimal,astar_length,jps_length,astar_min_us,jps_min_us
arena.map,2,1,11,1,12,1,1.000000000,1.000000000,2.0,1.0
arena.map,3,1,11,4,18,8.24264,8.242640687,8.242640687,6.0,1.5
CSV
cat >"$tmp/pf.csv" <<'CSV'
tool,map,line,length,cpu_us
pathfinding_jps,arena.map,2,1.000000000,9.0
pathfinding_jps,arena.map,3,8.242640687,20.0
CSV
"${compare[@]}" "$tmp/out" "$tmp/ours.csv" "$tmp/pf.csv" 2>"$tmp/err" || fail "equal lengths: exit $?: $(cat "$tmp/err")"
grep -q '^| arena | 2 | 4 | 1.25 | 14.5 | 11.6× | 0 |$' "$tmp/out/peers.md" || fail "equal lengths: table $(cat "$tmp/out/peers.md")"

expect_mismatch() {  # LABEL NEEDLE FILES...
  local label=$1 needle=$2 rc=0
  shift 2
  "${compare[@]}" "$tmp/out" "$@" 2>"$tmp/err" || rc=$?
  ((rc == 1)) || fail "$label: exit $rc, expected 1"
  grep -qF "$needle" "$tmp/err" || fail "$label: no '$needle' in: $(cat "$tmp/err")"
}
sed 's/^pathfinding_jps,arena.map,3,8.242640687/pathfinding_jps,arena.map,3,8.242650687/' "$tmp/pf.csv" >"$tmp/bad.csv"
expect_mismatch "planted mismatch" "pathfinding_jps arena.map line 3: length 8.242650687" "$tmp/ours.csv" "$tmp/bad.csv"
grep -q '| 1 |$' "$tmp/out/peers.md" || fail "planted mismatch: not counted in $(cat "$tmp/out/peers.md")"
printf 'tool,map,line,length,cpu_us\nnetworkx_astar,arena.map,9,3.0,100\n' >"$tmp/extra.csv"
expect_mismatch "problem without our answer" "networkx_astar arena.map line 9" "$tmp/ours.csv" "$tmp/extra.csv"
printf 'tool,map,line,length,cpu_us\nnetworkx_astar,arena.map,2,-1,100\n' >"$tmp/failed.csv"
expect_mismatch "failed peer search" "networkx_astar arena.map line 2: length -1" "$tmp/ours.csv" "$tmp/failed.csv"
printf 'tool,map,line,length,cpu_us\nnetworkx_astar,arena.map,two,1.0,100\n' >"$tmp/malformed.csv"
rc=0
"${compare[@]}" "$tmp/out" "$tmp/ours.csv" "$tmp/malformed.csv" 2>"$tmp/err" || rc=$?
((rc == 2)) && grep -qF "malformed.csv" "$tmp/err" || fail "malformed round: exit $rc: $(cat "$tmp/err")"

rc=0
NODE=/nonexistent/node NPM=/nonexistent/npm PEERS_PYTHON=/nonexistent/python3 BENCH_JPS=$bench_jps \
  bash "$src/bench/peers/peers.sh" --rounds 1 "$tmp/none" "$src/data/movingai/2d/arena.map.scen" 2>"$tmp/err" || rc=$?
((rc == 0)) || fail "no peer: exit $rc: $(cat "$tmp/err")"
grep -q "no peer available; skipped" "$tmp/err" || fail "no peer: message $(cat "$tmp/err")"
[[ ! -e $tmp/none/peers.md ]] || fail "no peer: a table was written"
echo "peers check: pass, planted mismatches fail, no peer skips"

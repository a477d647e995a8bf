#!/usr/bin/env bash
# Peers on the same Moving AI problems as our A* and JPS: PathFinding.js (npm `pathfinding`: its A*
# and jump point search) and networkx (Debian python3-networkx: its A*), all in Moving AI's octile
# setting (8-connected, no corner cutting). Rounds alternate the tools (round r starts with tool r
# of the list); per tool and problem the fastest round counts and a map's cell is the median over
# its problems. Every length must equal our A*'s (bench/peers/compare.py): a mismatch exits 1.
#
#   bench/peers/peers.sh [--rounds N] OUT_DIR SCEN...
#
# Writes OUT_DIR/peers.{md,csv} and the rounds under OUT_DIR/raw/. CPU time throughout: ours from
# bench_jps (thread CPU time), PathFinding.js process.cpuUsage, networkx time.process_time_ns; each
# timed over INNER answers of a problem in a row (PathFinding.js and ours 10, networkx 1).
# BENCH_JPS: bench_jps (default build/bench/bench_jps). PEERS_DIR: where npm installs PathFinding.js
# (default build/peers, inside the build tree; `npm install pathfinding@0.4.18` once, then reused).
# PEERS_INSTALL=0: never run npm (PathFinding.js only where it is installed already). NODE, NPM,
# PEERS_PYTHON: the programs (default node, npm, /usr/bin/python3). A peer whose program or package
# is absent is left out with a message; with none at all the script says so and exits 0.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
rounds=5
if [[ ${1:-} == --rounds ]]; then
  rounds=${2:-}
  shift 2 || true
fi
if ! [[ $rounds =~ ^[1-9][0-9]*$ ]]; then
  echo "peers.sh: --rounds must be a positive integer, got '$rounds'" >&2
  exit 2
fi
if (($# < 2)); then
  echo "usage: bench/peers/peers.sh [--rounds N] OUT_DIR SCEN..." >&2
  exit 2
fi
out=$1
shift
scens=()
for s in "$@"; do
  [[ -f $s ]] || { echo "peers.sh: $s: no such scenario file" >&2; exit 2; }
  scens+=("$(cd "$(dirname "$s")" && pwd)/$(basename "$s")")
done
bench_jps=${BENCH_JPS:-$root/build/bench/bench_jps}
[[ -x $bench_jps ]] || { echo "peers.sh: $bench_jps is not built (cmake --build build --target bench_jps, or set BENCH_JPS)" >&2; exit 2; }
peers_dir=${PEERS_DIR:-$root/build/peers}
node=${NODE:-node} npm=${NPM:-npm} python=${PEERS_PYTHON:-/usr/bin/python3}

tools=(ours)
if command -v "$node" >/dev/null && command -v "$npm" >/dev/null; then
  if [[ ! -f $peers_dir/node_modules/pathfinding/package.json && ${PEERS_INSTALL:-1} != 0 ]]; then
    mkdir -p "$peers_dir"
    echo "peers.sh: installing PathFinding.js into $peers_dir" >&2
    "$npm" install --no-audit --no-fund --prefix "$peers_dir" pathfinding@0.4.18 >&2 ||
      echo "peers.sh: npm could not install pathfinding; PathFinding.js left out" >&2
  fi
  if [[ -f $peers_dir/node_modules/pathfinding/package.json ]]; then
    tools+=(pathfinding)
  else
    echo "peers.sh: PathFinding.js is not installed in $peers_dir; left out" >&2
  fi
else
  echo "peers.sh: no $node / $npm; PathFinding.js left out" >&2
fi
if command -v "$python" >/dev/null && "$python" -c 'import networkx' 2>/dev/null; then
  tools+=(networkx)
else
  echo "peers.sh: $python has no networkx (Debian: python3-networkx); networkx left out" >&2
fi
if ((${#tools[@]} == 1)); then
  echo "peers.sh: no peer available; skipped (nothing to compare)" >&2
  exit 0
fi

mkdir -p "$out/raw"
files=()
for ((r = 0; r < rounds; r++)); do
  for ((k = 0; k < ${#tools[@]}; k++)); do
    tool=${tools[(r + k) % ${#tools[@]}]}
    f="$out/raw/$tool-r$r.csv"
    case $tool in
      ours)
        args=()
        for s in "${scens[@]}"; do args+=(--scen "$s"); done
        "$bench_jps" "${args[@]}" --rounds 1 --inner 10 --problems-out "$f" >/dev/null ;;
      pathfinding) "$node" "$here/pathfinding_run.js" "$peers_dir/node_modules" 10 "${scens[@]}" >"$f" ;;
      networkx) "$python" "$here/networkx_run.py" 1 "${scens[@]}" >"$f" ;;
    esac
    files+=("$f")
  done
done
/usr/bin/python3 "$here/compare.py" "$out" "${files[@]}"

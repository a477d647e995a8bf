#!/usr/bin/env bash
# scripts/parallel/run_shards.sh: 3 shards of a tiny APF study under GNU parallel (-j 2) and the
# merge give the files the unsharded run gives; bad usage exits 2.
#   tests/scripts/parallel_test.sh GMAPONET SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d /tmp/gmaponet-parallel-test-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "parallel_test: FAILED: $*" >&2; exit 1; }
command -v parallel >/dev/null || fail "GNU parallel missing: run scripts/setup.sh"

study=(experiment --env procedural --size 8x8x3 --density 0.1 --moving 1 --algos apf --eval-episodes 3 --seeds 1-5)
"$exe" "${study[@]}" --out "$tmp/local" >/dev/null 2>&1 || fail "the local run failed"
"$src/scripts/parallel/run_shards.sh" --shards 3 --jobs 2 --out "$tmp/par" --gmaponet "$exe" -- "${study[@]}" \
  >"$tmp/merge.json" || fail "run_shards.sh failed"
for f in results.csv results.md claims.md; do cmp -s "$tmp/local/$f" "$tmp/par/$f" || fail "$f differs"; done
[[ $(ls "$tmp/par/runs" | wc -l) -eq 5 ]] || fail "expected 5 unit folders"
[[ $(cat "$tmp"/par/parallel/1/*/stdout | grep -o '"shard":"[0-2]/3"' | sort -u | wc -l) -eq 3 ]] ||
  fail "expected the three shards' summaries"
set +e
"$src/scripts/parallel/run_shards.sh" --shards 0 --out "$tmp/x" --gmaponet "$exe" -- "${study[@]}" 2>/dev/null
[[ $? -eq 2 ]] || fail "--shards 0 must exit 2"
"$src/scripts/parallel/run_shards.sh" --shards 2 --out "$tmp/x" --gmaponet "$exe" -- "${study[@]}" --shard 0/2 2>/dev/null
[[ $? -eq 2 ]] || fail "an own --shard must exit 2"
echo "parallel_test: 3 shards under GNU parallel + merge equal the local run"

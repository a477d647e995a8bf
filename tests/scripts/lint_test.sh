#!/usr/bin/env bash
# scripts/lint_docs.sh and scripts/lint_sizes.sh on a throw-away git repository: every planted hit
# is reported as file:line with exit 1, product uses of the same words and paths are not, the
# allow-list allows only justified entries that match, and a source file over the limit fails the
# size lint while a test file of the same length does not.
#
#   tests/scripts/lint_test.sh SOURCE_DIR
set -euo pipefail
src="$1"
lint="$src/scripts/lint_docs.sh"
sizes="$src/scripts/lint_sizes.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

repo="$tmp/repo"
mkdir -p "$repo"/{core,docs,scripts,tests,data/maps,fuzz/corpus/x}
git -C "$repo" init -q

# Product uses: none of these may be reported.
cat >"$repo/core/clean.cpp" <<'EOF'
// Helpers shared by the planners; a helper function per move. Stale costs lead to detours.
// A session of the simulator (allowed below).
// The issue of a new plan; item 3; leads and lead-ins.
static const char* kStats = "/usr/bin/ompl_benchmark_statistics";
static const char* kSelf = "/proc/self/exe";
std::string out = dir + "/tmp/x";
std::string golden = GMAPONET_SOURCE_DIR "/home/golden.txt";
// CVRPLIB solutions: "Route #1: 3 4 5" per route, then "Cost N"; colour #0000ff; 3 of 12 items.
EOF
cat >"$repo/scripts/clean.sh" <<'EOF'
tmp=$(mktemp -d /tmp/gmaponet-test-XXXXXX)
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cut -d' ' -f1 /proc/loadavg >/dev/null; echo "$#" "${#x[@]}"
EOF
cat >"$repo/docs/page.md" <<'EOF'
See [the overview](../README.md), [the code](../core/clean.cpp) and [a section](../README.md#build).
EOF
echo "# Title" >"$repo/README.md"
# Third-party data and fuzz inputs are not prose.
echo "/home/u/benchmark.map session 12 #3" >"$repo/data/maps/a.map"
echo "../../../etc/passwd issue 7" >"$repo/fuzz/corpus/x/traversal"

# One planted hit per line (file:line expected below).
cat >"$repo/docs/bad.md" <<'EOF'
Measured in /work/runs/study/out.csv.
Copy of [the data](../../shared/data/).
A link to [nothing](../missing.md).
The CSV is at /tmp/run123/out.csv and ~/runs/a.csv.
EOF
cat >"$repo/core/bad.cpp" <<'EOF'
// Copied from ../shared/data.
// Property test (issue 15, item 6).
// See #12 and PR 4.
// Measured this session beside another engineer's jobs.
// On the shared 2-core machine the numbers are noisy.
// Per the lead's review finding.
// Home is /home/someone/x and /root/x; a mount at /mnt/disk/x.
EOF
cat >"$repo/scripts/bad.sh" <<'EOF'
out="/scratch/me/study"
EOF
expected="core/bad.cpp:1 core/bad.cpp:2 core/bad.cpp:3 core/bad.cpp:4 core/bad.cpp:5 core/bad.cpp:6 core/bad.cpp:7
docs/bad.md:1 docs/bad.md:2 docs/bad.md:3 docs/bad.md:4 scripts/bad.sh:1"

# The one product use of a flagged word, allowed with its reason.
cat >"$repo/scripts/lint_docs.allow" <<'EOF'
# A simulator session is a product concept here.
core/clean.cpp | A session of the simulator
EOF
git -C "$repo" add -A

set +e
out=$("$lint" "$repo" 2>"$tmp/err")
rc=$?
set -e
((rc == 1)) || fail "lint_docs exit $rc on planted hits, expected 1: $out $(cat "$tmp/err")"
got=$(echo "$out" | cut -d: -f1,2 | sort -u | tr '\n' ' ' | sed 's/ $//')
want=$(tr -s ' ' '\n' <<<"$expected" | sort -u | tr '\n' ' ' | sed 's/ $//')
[[ "$got" == "$want" ]] || fail "lint_docs reported
$out
expected exactly the lines: $want"
for reason in "outside path" "outside relative path" "relative path names no tracked file" "issue number" \
  "process word"; do
  grep -q ": $reason" <<<"$out" || fail "no hit with reason '$reason': $out"
done
# Every hit of a line is reported (core/bad.cpp:7 holds three outside paths).
[[ $(grep -c '^core/bad.cpp:7: outside path' <<<"$out") -eq 3 ]] || fail "core/bad.cpp:7: $out"

# Without the planted files: clean, exit 0, nothing on stdout.
git -C "$repo" rm -q --cached docs/bad.md core/bad.cpp scripts/bad.sh
out=$("$lint" "$repo" 2>/dev/null) || fail "lint_docs fails on the clean files: $out"
[[ -z "$out" ]] || fail "lint_docs printed on the clean files: $out"

# An allow-list entry without its reason, and one that allows nothing, are hits themselves.
cat >"$repo/scripts/lint_docs.allow" <<'EOF'
core/clean.cpp | A session of the simulator

# Stale: matches no hit.
core/clean.cpp | no such text
EOF
set +e
out=$("$lint" "$repo" 2>/dev/null)
rc=$?
set -e
((rc == 1)) || fail "lint_docs exit $rc on a bad allow-list, expected 1"
grep -q '^scripts/lint_docs.allow:1: allow-list entry without a comment' <<<"$out" || fail "unjustified entry: $out"
grep -q '^scripts/lint_docs.allow:4: allow-list entry allows no hit' <<<"$out" || fail "stale entry: $out"

# Not a git checkout: skipped (77).
mkdir "$tmp/plain"
set +e
"$lint" "$tmp/plain" >/dev/null 2>&1
rc=$?
set -e
((rc == 77)) || fail "lint_docs exit $rc outside a git checkout, expected 77"

# Sizes: 600 lines pass, 601 fail in a product folder, a long test is not checked.
seq 600 | sed 's|^|// |' >"$repo/core/at_limit.cpp"
seq 601 | sed 's|^|// |' >"$repo/tests/long_test.cpp"
git -C "$repo" add core/at_limit.cpp tests/long_test.cpp
"$sizes" "$repo" >/dev/null 2>&1 || fail "lint_sizes fails on a 600-line file"
seq 601 | sed 's|^|# |' >"$repo/scripts/long.sh"
git -C "$repo" add scripts/long.sh
set +e
out=$("$sizes" "$repo" 2>/dev/null)
rc=$?
set -e
((rc == 1)) || fail "lint_sizes exit $rc on a 601-line script, expected 1"
[[ "$out" == "scripts/long.sh: 601 lines (limit 600)" ]] || fail "lint_sizes reported: $out"
echo "lint_docs and lint_sizes: planted hits reported, product uses and tests left alone"

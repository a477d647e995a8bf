#!/usr/bin/env bash
# No source file over 600 lines: fails when a tracked C++, Python or shell file of the product
# (.cpp .hpp .h .py .sh, and their .in templates) is longer, printing "file: N lines (limit 600)" for
# each. Tests (tests/) and data (data/) are not product sources and are not checked. A file that
# grows past the limit is split by responsibility, not by line count.
#
#   scripts/lint_sizes.sh [ROOT] [--max N]     ROOT: a git checkout (default: this repository)
#
# Exit status: 0 every file within the limit; 1 some file over it; 2 usage; 77 ROOT is not a git
# checkout.
set -euo pipefail

root="" max=600
while (($#)); do
  case "$1" in
    --max) max=${2:-}; shift 2 ;;
    -*) echo "usage: scripts/lint_sizes.sh [ROOT] [--max N]" >&2; exit 2 ;;
    *) [[ -z "$root" ]] || { echo "usage: scripts/lint_sizes.sh [ROOT] [--max N]" >&2; exit 2; }; root=$1; shift ;;
  esac
done
[[ "$max" =~ ^[0-9]+$ ]] || { echo "lint_sizes: --max takes a number of lines" >&2; exit 2; }
root="${root:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
if ! command -v git >/dev/null || ! git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "lint_sizes: $root is not a git checkout; nothing to check" >&2
  exit 77
fi
root="$(git -C "$root" rev-parse --show-toplevel)"

over=0 checked=0
while IFS= read -r -d '' f; do
  [[ "$f" =~ \.(cpp|hpp|h|py|sh)(\.in)?$ ]] || continue
  [[ "$f" == tests/* || "$f" == data/* ]] && continue
  [[ -f "$root/$f" ]] || continue
  checked=$((checked + 1))
  n=$(wc -l <"$root/$f")
  if ((n > max)); then
    echo "$f: $n lines (limit $max)"
    over=$((over + 1))
  fi
done < <(git -C "$root" ls-files -z)
echo "lint_sizes: $over of $checked source files over $max lines" >&2
((over == 0))

#!/usr/bin/env bash
# Writes docs/cli.md, the command-line reference, from the program's own option definitions
# (`gmaponet --help-markdown`), so that the page cannot drift from the code.
#
#   scripts/gen_cli_docs.sh [GMAPONET]            regenerate docs/cli.md (default GMAPONET: build/cli/gmaponet)
#   scripts/gen_cli_docs.sh --check [GMAPONET]    exit 1 when docs/cli.md differs from the program's output
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
check=0
if [[ "${1:-}" == "--check" ]]; then
  check=1
  shift
fi
exe="${1:-${here}/build/cli/gmaponet}"
page="${here}/docs/cli.md"
if [[ ! -x "$exe" ]]; then
  echo "gen_cli_docs: no executable at $exe (build first: cmake --build build --target gmaponet)" >&2
  exit 2
fi
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
"$exe" --help-markdown >"$tmp"
if ((check)); then
  if ! diff -u "$page" "$tmp" >&2; then
    echo "gen_cli_docs: docs/cli.md differs from \`gmaponet --help-markdown\` (diff above: - the page, + the program)." >&2
    echo "gen_cli_docs: regenerate it with scripts/gen_cli_docs.sh (after building) and commit the page." >&2
    exit 1
  fi
  echo "gen_cli_docs: docs/cli.md matches the program"
else
  cp "$tmp" "$page"
  echo "gen_cli_docs: wrote docs/cli.md ($(wc -l <"$page") lines)"
fi

#!/usr/bin/env bash
# Prints the command and today's output of every README.md example that shows one (a ```sh block of
# one `build/loopdyn ...` command followed by a ```text block). tests/cli/cli_test.cpp
# (Readme.ExamplesShowTodaysOutput) checks that the README's text blocks are that output; after an
# intended change of an output, paste the new one (keep the README's "  ..." elisions where it
# shortens a long output, and leave out timings).
# Usage: bash scripts/readme_examples.sh       (builds build/loopdyn first when it is missing)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [[ ! -x build/loopdyn ]]; then
  # shellcheck source=common.sh source-path=SCRIPTDIR
  source scripts/common.sh
  loopdyn_install_dependencies
  loopdyn_build loopdyn_cli
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
awk '
  state == 3 && $0 == "" { next }
  state == 3 && $0 == "```text" { print cmd }
  state == 2 && $0 == "```" { state = 3; next }
  state == 1 && /^build\/loopdyn / { cmd = $0; state = 2; next }
  { state = ($0 == "```sh") ? 1 : 0 }
' README.md |
  while IFS= read -r cmd; do
    printf '$ %s\n' "$cmd"
    # an --out directory goes to a temporary one (nothing is written into the tree)
    cmd="$(sed -E "s#--out [^ ]+#--out $out/x#" <<<"$cmd")"
    bash -c "$cmd" || echo "(exit $?)"
    echo
  done

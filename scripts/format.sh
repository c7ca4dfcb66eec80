#!/usr/bin/env bash
# Formats the tracked C++ sources (git ls-files: *.cpp, *.hpp, *.h) with clang-format and the
# repository's .clang-format (written for clang-format 14, Debian 12's `clang-format` package:
# apt-get install -y clang-format; another version may format some lines differently).
# Usage: bash scripts/format.sh            format the files in place
#        bash scripts/format.sh --check    change nothing; list the files that need formatting and
#                                          exit 1 if there are any (clang-format --dry-run --Werror)
# CLANG_FORMAT=/path/to/clang-format selects the binary (default: clang-format on the PATH).
set -euo pipefail

usage() {
  echo "usage: bash scripts/format.sh [--check]" >&2
  exit 2
}
check=0
case "${1:-}" in
  "") ;;
  --check) check=1 ;;
  -h | --help)
    sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
  *) usage ;;
esac
(($# <= 1)) || usage

cd "$(dirname "${BASH_SOURCE[0]}")/.."
clang_format="${CLANG_FORMAT:-clang-format}"
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "error: $clang_format not found; on Debian 12: apt-get install -y clang-format (version 14)" >&2
  exit 2
fi
version="$("$clang_format" --version)"
if [[ ! "$version" =~ version\ 14\. ]]; then
  echo "warning: .clang-format was tuned for clang-format 14; this is: $version" >&2
fi

mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h')
if ((${#files[@]} == 0)); then
  echo "error: no tracked C++ files found (run inside the git checkout)" >&2
  exit 2
fi

if ((check == 0)); then
  "$clang_format" -i --style=file "${files[@]}"
  echo "formatted ${#files[@]} files"
  exit 0
fi

unformatted=()
for f in "${files[@]}"; do
  if ! out="$("$clang_format" --dry-run --Werror --style=file "$f" 2>&1)"; then
    if [[ "$out" != *"-Wclang-format-violations"* ]]; then
      # not a formatting difference (e.g. a broken .clang-format): say what clang-format said
      echo "error: $clang_format failed on $f:" >&2
      echo "$out" >&2
      exit 2
    fi
    unformatted+=("$f")
  fi
done
if ((${#unformatted[@]} > 0)); then
  echo "${#unformatted[@]} of ${#files[@]} files need formatting (bash scripts/format.sh formats them):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "all ${#files[@]} files are formatted"

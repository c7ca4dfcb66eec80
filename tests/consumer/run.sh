#!/bin/sh
# Installs the build tree's loopdyn into a temporary prefix, then configures, builds and runs the
# consumer project against it (conventions: the installed package works for a user's project).
# Usage: run.sh CMAKE BUILD_DIR SOURCE_DIR
set -eu
cmake="$1" build="$2" src="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$cmake" --install "$build" --prefix "$tmp/prefix" >/dev/null
"$cmake" -S "$src/tests/consumer" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
"$cmake" --build "$tmp/build" >/dev/null
"$tmp/build/consumer" "$src/robots/kr700pa.yaml"

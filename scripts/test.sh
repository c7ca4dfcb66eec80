#!/usr/bin/env bash
# Installs missing Debian 12 packages (as root; for the tests also clang-format), builds loopdyn
# (Release) in ./build with the benchmarks (-DLOOPDYN_BUILD_BENCH=ON: compiled so that a
# benchmark that no longer builds fails here, not run; scripts/bench.sh runs them), runs the test
# suite, skipping tests labelled 'long', and checks the formatting of the C++ sources
# (scripts/format.sh --check, clang-format 14 with .clang-format).
# Usage: bash scripts/test.sh
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

LOOPDYN_PACKAGES+=(clang-format)
loopdyn_install_dependencies
loopdyn_build -DLOOPDYN_BUILD_BENCH=ON

jobs="$(nproc)"
echo "== test: ctest --test-dir $LOOPDYN_BUILD_DIR --output-on-failure -j$jobs -LE long"
# --no-tests=error: a suite that registers no tests at all is a failure, not a pass.
ctest --test-dir "$LOOPDYN_BUILD_DIR" --output-on-failure -j"$jobs" -LE long --no-tests=error

if command -v clang-format >/dev/null 2>&1; then
  echo "== format: bash scripts/format.sh --check"
  bash scripts/format.sh --check
else
  echo "== format: clang-format not installed, formatting not checked"
fi

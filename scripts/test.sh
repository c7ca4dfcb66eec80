#!/usr/bin/env bash
# Installs missing Debian 12 packages (as root), builds loopdyn (Release) in ./build with the
# benchmarks (-DLOOPDYN_BUILD_BENCH=ON: compiled so that a benchmark that no longer builds fails
# here, not run; scripts/bench.sh runs them) and runs the test suite, skipping tests labelled
# 'long'. Usage: bash scripts/test.sh
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

loopdyn_install_dependencies
loopdyn_build -DLOOPDYN_BUILD_BENCH=ON

jobs="$(nproc)"
echo "== test: ctest --test-dir $LOOPDYN_BUILD_DIR --output-on-failure -j$jobs -LE long"
# --no-tests=error: a suite that registers no tests at all is a failure, not a pass.
ctest --test-dir "$LOOPDYN_BUILD_DIR" --output-on-failure -j"$jobs" -LE long --no-tests=error

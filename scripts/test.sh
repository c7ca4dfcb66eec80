#!/usr/bin/env bash
# Installs missing Debian 12 packages (as root; for the tests also clang-format), builds loopdyn
# (Release) in ./build with the benchmarks (-DLOOPDYN_BUILD_BENCH=ON: compiled so that a
# benchmark that no longer builds fails here, not run; scripts/bench.sh runs them), runs the test
# suite, skipping tests labelled 'long', and checks the formatting of the C++ sources
# (scripts/format.sh --check, clang-format 14 with .clang-format). Then the sanitizer stage,
# scripts/sanitize.sh: a second build with clang, AddressSanitizer and UndefinedBehaviorSanitizer,
# its tests, and each libFuzzer target for 20 s (LOOPDYN_FUZZ_SECONDS). The whole script takes
# about 25 minutes on 2 cores; LOOPDYN_SKIP_SANITIZE=1 skips the second stage (a quick local run).
# Usage: bash scripts/test.sh
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# clang-format for the formatting check; octave: the generated Octave files are run in Octave
# (tests/codegen/octave_text_test.cpp), which LOOPDYN_REQUIRE_OCTAVE makes a failure when missing
# chromium: the pages loopdyn writes (view, the reports) are loaded in headless Chromium and their
# screenshots read (tests/support/browser.*); LOOPDYN_REQUIRE_BROWSER makes a missing browser a
# failure instead of a skip
LOOPDYN_PACKAGES+=(clang-format octave chromium)
export LOOPDYN_REQUIRE_OCTAVE=1 LOOPDYN_REQUIRE_BROWSER=1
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

if [[ "${LOOPDYN_SKIP_SANITIZE:-0}" == 1 ]]; then
  echo "== sanitize: skipped (LOOPDYN_SKIP_SANITIZE=1)"
else
  echo "== sanitize: bash scripts/sanitize.sh ${LOOPDYN_FUZZ_SECONDS:-20}"
  bash scripts/sanitize.sh "${LOOPDYN_FUZZ_SECONDS:-20}"
fi

#!/usr/bin/env bash
# The sanitizer and fuzzing stage of the CI (scripts/test.sh runs it after the Release tests).
# Installs clang and its runtimes (libclang-rt-14-dev: AddressSanitizer, UBSan, libFuzzer) when
# missing, builds loopdyn in ./build-sanitize with clang, Debug with the library and the tool at -O1
# (at -O0 the Eigen-heavy library runs several times slower without finding more) and the test code
# at -O0 (it only calls the library; compiles twice as fast), AddressSanitizer and
# UndefinedBehaviorSanitizer (-DLOOPDYN_SANITIZE=ON; undefined behaviour aborts the test) and the
# libFuzzer targets (-DLOOPDYN_FUZZ=ON), then
#   1. runs the sanitized test binaries (the list and why in tests/CMakeLists.txt: the loader, the
#      code generation and the whole command line), except tests labelled 'long' or 'no_sanitize'
#      and the slow suites named below, with leak detection on (tests/sanitizer/lsan.supp: CLN's
#      and GiNaC's own leaks);
#   2. runs each fuzz target (tests/fuzz) for SECONDS seconds (default 30) from its seed corpus
#      (copied to build-sanitize/fuzz-corpus/NAME, where new inputs accumulate); a crash, a
#      sanitizer report, an uncaught exception or a timeout (10 s for one input) fails the stage,
#      and the input is left in build-sanitize/fuzz-artifacts/ (replay it with
#      build-sanitize/tests/fuzz_NAME FILE).
# Usage: bash scripts/sanitize.sh [SECONDS]        (scripts/fuzz.sh runs the fuzzers longer)
set -euo pipefail

seconds="${1:-30}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
  echo "usage: bash scripts/sanitize.sh [SECONDS]   (SECONDS: time per fuzz target, default 30)" >&2
  exit 2
fi

export LOOPDYN_BUILD_DIR=build-sanitize LOOPDYN_BUILD_TYPE=Debug
# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

LOOPDYN_PACKAGES+=(clang libclang-rt-14-dev)
loopdyn_install_dependencies
loopdyn_build -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" \
  "-DCMAKE_C_FLAGS_DEBUG=-g1 -O1" -DLOOPDYN_TEST_OPT_FLAGS=-O0 -DLOOPDYN_SANITIZE=ON -DLOOPDYN_FUZZ=ON

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# CLN's start-up tables are never freed (tests/sanitizer/lsan.supp)
export LSAN_OPTIONS="suppressions=$LOOPDYN_ROOT/tests/sanitizer/lsan.supp:print_suppressions=0"
jobs="$(nproc)"
# Too slow under the sanitizers (minutes each on 2 cores), and run in the Release stage: the per-robot
# code generation suites (each program against the library at 1000 states, the exhaustive formulation
# search), the identification workflow (an SDP over thousands of samples) and the compare study with
# its HTML report (the table and its errors still run); the command-line tests
# still run every command on the shipped robots.
slow='^Robots/Codegen\.|^CodegenSearch\.|^CliIdentify\.|^IdentifyRobustness\.|^CliCompare\.JsonKeys'
echo "== sanitized tests: ctest --test-dir $LOOPDYN_BUILD_DIR -j$jobs -LE 'long|no_sanitize' -E '$slow'"
ctest --test-dir "$LOOPDYN_BUILD_DIR" --output-on-failure -j"$jobs" -LE 'long|no_sanitize' -E "$slow" --no-tests=error

bash scripts/fuzz.sh --no-build "$seconds"

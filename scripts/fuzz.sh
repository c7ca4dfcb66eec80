#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz (the description loader with its expression parser, the
# CSV and MATLAB recording readers, the command-line parser, the identification pipeline on small random
# recordings) for SECONDS seconds each (default 600), one after
# the other, from the seed corpus in tests/fuzz/corpus/NAME (plus robots/ and tests/data/ for the
# description loader). New inputs that reach new code accumulate in build-sanitize/fuzz-corpus/NAME
# (kept between runs); a failing input is written to build-sanitize/fuzz-artifacts/ and ends the
# script with exit 1: replay it with build-sanitize/tests/fuzz_NAME FILE, and add it to the seed
# corpus once fixed.
# Usage: bash scripts/fuzz.sh [--no-build] [SECONDS]
#   --no-build  use the fuzzers of build-sanitize as they are (scripts/sanitize.sh built them)
set -euo pipefail

build=1
if [[ "${1:-}" == "--no-build" ]]; then
  build=0
  shift
fi
seconds="${1:-600}"
if (($# > 1)) || ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
  echo "usage: bash scripts/fuzz.sh [--no-build] [SECONDS]   (SECONDS per target, default 600)" >&2
  exit 2
fi

export LOOPDYN_BUILD_DIR=build-sanitize LOOPDYN_BUILD_TYPE=Debug
# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

targets=(description recording mat cli identify)
if ((build)); then
  LOOPDYN_PACKAGES+=(clang libclang-rt-14-dev)
  loopdyn_install_dependencies
  loopdyn_build -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" \
    "-DCMAKE_C_FLAGS_DEBUG=-g1 -O1" -DLOOPDYN_TEST_OPT_FLAGS=-O0 -DLOOPDYN_SANITIZE=ON -DLOOPDYN_FUZZ=ON "${targets[@]/#/fuzz_}"
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# CLN's start-up tables are never freed (tests/sanitizer/lsan.supp)
export LSAN_OPTIONS="suppressions=$LOOPDYN_ROOT/tests/sanitizer/lsan.supp:print_suppressions=0"
artifacts="$LOOPDYN_BUILD_DIR/fuzz-artifacts"
mkdir -p "$artifacts"
for t in "${targets[@]}"; do
  program="$LOOPDYN_BUILD_DIR/tests/fuzz_$t"
  if [[ ! -x "$program" ]]; then
    echo "error: $program not built (run bash scripts/fuzz.sh without --no-build)" >&2
    exit 1
  fi
  corpus="$LOOPDYN_BUILD_DIR/fuzz-corpus/$t"
  mkdir -p "$corpus"
  seeds=("tests/fuzz/corpus/$t")
  if [[ "$t" == description ]]; then
    seeds+=(robots tests/data tests/data/bad)
  fi
  echo "== fuzz: $program for $seconds s (seeds: ${seeds[*]})"
  # -timeout: one input may take 10 s (a description's symbolic geometry); -rss_limit_mb: 2 GB;
  # -max_len: 4 kB (fuzz_description ignores longer inputs; the others need less). The first corpus
  # directory collects the new inputs.
  set +e
  "$program" "$corpus" "${seeds[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -artifact_prefix="$artifacts/$t-" -print_final_stats=1 2>&1 | tail -n 25
  status="${PIPESTATUS[0]}"
  set -e
  if ((status != 0)); then
    echo "error: fuzz_$t failed (exit $status); the input is in $artifacts/ (replay: $program FILE)" >&2
    exit 1
  fi
done
echo "== fuzz: ${#targets[@]} targets, $seconds s each, no failure"

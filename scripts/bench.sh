#!/usr/bin/env bash
# Installs missing Debian 12 packages (as root), builds loopdyn (Release) in ./build with the
# benchmarks on (-DLOOPDYN_BUILD_BENCH=ON, target loopdyn_benchmarks) and runs every
# build/bench/loopdyn_bench_* program in turn; each prints Google Benchmark's table, then its
# ratios. The scaling benchmark alone takes about a minute.
# Usage: bash scripts/bench.sh [FILTER]
#   FILTER  a regular expression over the benchmark names, passed to every program as
#           --benchmark_filter=FILTER (e.g. 'kr700pa' or 'InvDyn'); a program none of whose
#           benchmarks match says so and runs nothing.
set -euo pipefail

if (($# > 1)) || [[ "${1:-}" == -* ]]; then
  echo "usage: bash scripts/bench.sh [FILTER]   (FILTER: a regex, given as --benchmark_filter=FILTER)" >&2
  exit 2
fi

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

loopdyn_install_dependencies
loopdyn_build -DLOOPDYN_BUILD_BENCH=ON loopdyn_benchmarks

args=()
if (($# == 1)); then
  args=("--benchmark_filter=$1")
fi
shopt -s nullglob
programs=("$LOOPDYN_BUILD_DIR"/bench/loopdyn_bench_*)
if ((${#programs[@]} == 0)); then
  echo "error: no $LOOPDYN_BUILD_DIR/bench/loopdyn_bench_* programs after the build" >&2
  exit 1
fi
for program in "${programs[@]}"; do
  [[ -f "$program" && -x "$program" ]] || continue
  echo
  echo "== $program ${args[*]}"
  "$program" "${args[@]}"
done

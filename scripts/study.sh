#!/usr/bin/env bash
# The comparison of simplifying assumptions for both palletizers (docs/simplifications.md), from
# one command: installs missing Debian 12 packages (as root), builds loopdyn, runs
# `loopdyn compare` on the KR 700 PA type (630 kg payload, 90 % of 700 kg) and the MPL800 type
# (720 kg, 90 % of 800 kg) with 1000 Monte Carlo samples and seed 1, and writes
# out/study/<robot>.json, out/study/<robot>.txt and the HTML reports out/study/<robot>/index.html.
# Usage: bash scripts/study.sh [extra loopdyn compare options, e.g. --samples 5000]
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

loopdyn_install_dependencies
loopdyn_build loopdyn_cli

loopdyn="$LOOPDYN_BUILD_DIR/loopdyn"
out="out/study"
mkdir -p "$out"
variants="full,thin-plates,slender-rods,massless-rods,point-masses,symmetric,massless-rods+point-masses+symmetric"
study() {
  local robot="$1" payload="$2"
  shift 2
  echo "== $robot (payload $payload kg)"
  "$loopdyn" compare "robots/$robot.yaml" --variants "$variants" --payload-mass "$payload" --samples 1000 --seed 1 \
    --report "$out/$robot" "$@" | tee "$out/$robot.txt"
  "$loopdyn" compare "robots/$robot.yaml" --variants "$variants" --payload-mass "$payload" --samples 1000 --seed 1 \
    --json "$@" >"$out/$robot.json"
}
study kr700pa 630 "$@"
study mpl800 720 "$@"
echo "== written: $out/kr700pa/index.html, $out/mpl800/index.html, and the .txt / .json next to them"

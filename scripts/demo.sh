#!/usr/bin/env bash
# Installs missing Debian 12 packages (as root), builds the loopdyn command-line tool and runs
# it on the KUKA KR 700 PA type palletizer (robots/kr700pa.yaml): kinematics, dynamics, base
# parameters, the generated PLC code and the 3D view.
# Usage: bash scripts/demo.sh
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

loopdyn_install_dependencies
loopdyn_build loopdyn_cli

loopdyn="$LOOPDYN_BUILD_DIR/loopdyn"
robot="robots/kr700pa.yaml"

# Prints a header line, then runs the command (set -e stops the demo if it fails).
run() {
  local title="$1"
  shift
  echo
  echo "== $title: $*"
  "$@"
}

run "check (loops, assembly, warnings)" \
  "$loopdyn" check "$robot"
run "trajectory (passive coordinates along a palletizing-like move, trigonometric elimination)" \
  "$loopdyn" trajectory "$robot" --from 0,1.2,1.3,0 --to 1.57,0.9,1.0,1.0 --steps 8 --method te
run "kinematics (passive coordinates, rates and accelerations at one pose)" \
  "$loopdyn" kinematics "$robot" --q 0.3,1.2,1.3,0.5 --qd 0.5,0.2,-0.3,1 --qdd 0,0.1,0.2,0 --method te
run "trajectory with torques (closed-chain inverse dynamics along the same move)" \
  "$loopdyn" trajectory "$robot" --from 0,1.2,1.3,0 --to 1.57,0.9,1.0,1.0 --steps 8 --method te --torques
run "invdyn (torques, mass matrix M, Coriolis/centrifugal c and gravity g at one state)" \
  "$loopdyn" invdyn "$robot" --q 0.3,1.2,1.3,0.5 --qd 0.5,0.2,-0.3,1 --qdd 0,0.1,0.2,0 --terms
run "base-params (minimal inertial parameters: numeric rank and symbolic regrouping, file gravity)" \
  "$loopdyn" base-params "$robot"
run "base-params for a general gravity direction (counts only)" \
  "$loopdyn" base-params "$robot" --gravity general --method numeric

# Code generation: the PLC feedforward module (IEC 61131-3 Structured Text) and the same model in
# C, written to out/codegen (loopdyn regenerates its own files there and refuses to overwrite
# any other file).
gen="out/codegen"
run "codegen (feedforward, regressor, M, c, g, passive kinematics, base-parameter map as Structured Text)" \
  "$loopdyn" codegen "$robot" --lang st --out "$gen"
run "codegen (the same as C99)" \
  "$loopdyn" codegen "$robot" --lang c --out "$gen"
echo
echo "== the generated function block (head of $gen/kr700pa_feedforward.st)"
sed -n '/^FUNCTION_BLOCK/,/^VAR_TEMP/p' "$gen/kr700pa_feedforward.st"
echo "  ..."
tail -n 5 "$gen/kr700pa_feedforward.st"
if command -v cc >/dev/null 2>&1; then
  run "compile the generated C as strict C99" \
    cc -std=c99 -pedantic -Wall -Wextra -Werror -c "$gen/kr700pa_feedforward.c" -o "$gen/kr700pa_feedforward.o"
fi

# The robot in 3D along the same move: a self-contained page (three.js inlined, opens offline) and
# a static sketch, written to out/view.
run "view (3D page and SVG sketch along the move; open out/view/kr700pa.html in a browser)" \
  "$loopdyn" view "$robot" --out out/view --from 0,1.2,1.3,0 --to 1.57,0.9,1.0,1.0 --svg out/view/kr700pa.svg

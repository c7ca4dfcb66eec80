#!/usr/bin/env bash
# Regenerates the pictures of the documentation (docs/images/) with today's loopdyn and the
# installed Chromium: the 3D view of the KR 700 PA type along the move of docs/view.md
# (view_kr700pa.png: headless Chromium, software WebGL, 1200 x 800, as the tests load pages) and its
# sketch (view_kr700pa.svg). The tests check what the page shows (tests/view/view_test.cpp: the
# script ran, the loops closed, meshes and colours drawn) and that the sketch in the docs is
# today's, but not the screenshot's pixels, which change with the Chromium version. Run this after
# a change of the view and commit the pictures.
# Usage: bash scripts/screenshots.sh   (installs missing Debian packages as root, builds loopdyn)
set -euo pipefail

# shellcheck source=common.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

loopdyn_install_dependencies
loopdyn_build loopdyn_cli

chromium=""
for c in /usr/bin/chromium /usr/bin/chromium-browser /usr/bin/google-chrome; do
  if [[ -x "$c" ]]; then
    chromium="$c"
    break
  fi
done
if [[ -z "$chromium" ]]; then
  echo "error: no Chromium found: apt-get install chromium" >&2
  exit 1
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# the command of docs/view.md with --steps 40 (the sketch is loopdyn's own file: rewritten in place)
"$LOOPDYN_BUILD_DIR/loopdyn" view robots/kr700pa.yaml --out "$work" --svg docs/images/view_kr700pa.svg \
  --from 0,1.2,1.1,0 --to 1.5,0.9,1.4,1 --steps 40
"$chromium" --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --no-first-run \
  --disable-extensions --hide-scrollbars --window-size=1200,800 --virtual-time-budget=3000 \
  --user-data-dir="$work/profile" --screenshot="$work/view_kr700pa.png" "file://$work/kr700pa.html" \
  >"$work/chromium.log" 2>&1 || {
  cat "$work/chromium.log" >&2
  exit 1
}
cp "$work/view_kr700pa.png" docs/images/view_kr700pa.png
echo "wrote docs/images/view_kr700pa.png ($("$chromium" --version 2>/dev/null || echo Chromium)) and docs/images/view_kr700pa.svg"

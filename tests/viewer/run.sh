#!/usr/bin/env bash
# The 3-D replay in a real browser: writes `maglaunch view` pages of a takeoff in a gust (cart,
# UAV, wind) and of the lateral cart run (cart alone), opens each in Debian's headless
# Chromium through playwright-core (tests/viewer/check.mjs), and of a landing in a crosswind
# (approach, pads, capture, braking), and checks that the scene is drawn,
# that no console error is logged, that nothing is fetched, and that the slider and play move
# the replay; then the batch reports (report.html of a Monte Carlo and of a 2-D sweep) render
# their figures (tests/viewer/report.mjs). Installs Chromium (apt) and playwright-core (npm, pinned in package-lock.json) if
# absent; where either cannot be installed it prints SKIPPED and why, and exits 0 without
# claiming a pass. Usage: tests/viewer/run.sh [path/to/maglaunch]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-$here/../../target/release/maglaunch}"
skip() { echo "viewer test SKIPPED: $*"; exit 0; }

if [ ! -x /usr/bin/chromium ]; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    echo "installing Debian's chromium"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium >/tmp/maglaunch-viewer-apt.log 2>&1 \
      || { apt-get update -q >/dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium >/tmp/maglaunch-viewer-apt.log 2>&1; } \
      || skip "chromium could not be installed (see /tmp/maglaunch-viewer-apt.log)"
  else
    skip "no /usr/bin/chromium, and apt-get as root is not available to install it"
  fi
fi
command -v node >/dev/null || skip "no Node.js to drive the browser"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/package.json" "$here/package-lock.json" "$here/check.mjs" "$here/report.mjs" "$here/browser.mjs" "$work/"
(cd "$work" && npm ci --no-audit --no-fund --silent >/dev/null 2>&1) || skip "playwright-core could not be installed from npm"

status=0
# Each preset with the phase the HUD must name at 60 % of the run ("-": none asked).
for case in paper-gust-headwind:- paper-lateral:- landing-crosswind:captured; do
  preset="${case%%:*}" phase="${case#*:}"
  "$bin" run "$preset" --out "$work/$preset" >/dev/null
  "$bin" view "$work/$preset" --out "$work/$preset.html"
  mkdir -p "$work/shots-$preset"
  echo "== $preset"
  (cd "$work" && timeout 180 node check.mjs "$work/$preset.html" "$work/shots-$preset" "${phase#-}") || status=1
done
# The batch reports: a landing Monte Carlo (failures by kind, what separates them, the
# convergence) and a sweep over a 2-D grid (heat maps).
echo "== report.html of mc-landing-dispersions (200 runs) and of a 2-D sweep"
"$bin" mc mc-landing-dispersions --set montecarlo.runs=200 --out "$work/mc" >/dev/null
"$bin" sweep paper-takeoff-calm --grid cart.com.x_m=-0.05:0.05:6 --grid motor.thrust_profile.0.thrust_n=30:60:7 \
    --out "$work/sweep" >/dev/null
shots="${MAGLAUNCH_SHOTS:-$work/shots-reports}"
mkdir -p "$shots"
(cd "$work" && timeout 180 node report.mjs "$work/mc/report.html" "$shots/mc-report.png" \
    "Outcome" "What separates" "The inputs as drawn" "Convergence" "Key metrics") || status=1
(cd "$work" && timeout 180 node report.mjs "$work/sweep/report.html" "$shots/sweep-report.png" \
    "Outcome" "Key metrics" "Over the grid") || status=1
if [ "$status" = 0 ]; then echo "viewer test PASSED"; else echo "viewer test FAILED"; fi
exit "$status"

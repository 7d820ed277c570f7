#!/usr/bin/env bash
# Fetches the 3-D replay's JavaScript from the npm registry, once, at pinned versions, into
# crates/maglaunch-plot/assets/viewer/ (committed with their licences; `maglaunch view` embeds
# them, so building needs no npm and viewing needs no network). Run it again only to upgrade:
# change a version here, run, check `maglaunch view` in a browser and tests/viewer/run.sh.
set -euo pipefail
THREE=0.160.0   # three.js: the scene (build/three.module.min.js is self-contained at this version)
UPLOT=1.6.32    # uPlot: the linked time plots
cd "$(dirname "$0")/.."
dest=crates/maglaunch-plot/assets/viewer
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm pack --silent "three@$THREE" "uplot@$UPLOT" >/dev/null)
tar -xzf "$work/three-$THREE.tgz" -C "$work" package/build/three.module.min.js package/LICENSE
mkdir -p "$dest"
cp "$work/package/build/three.module.min.js" "$dest/three.module.min.js"
cp "$work/package/LICENSE" "$dest/LICENSE.three"
rm -rf "$work/package"
tar -xzf "$work/uplot-$UPLOT.tgz" -C "$work" package/dist/uPlot.iife.min.js package/dist/uPlot.min.css package/LICENSE
cp "$work/package/dist/uPlot.iife.min.js" "$dest/uPlot.iife.min.js"
cp "$work/package/dist/uPlot.min.css" "$dest/uPlot.min.css"
cp "$work/package/LICENSE" "$dest/LICENSE.uplot"
printf 'three %s\nuplot %s\n' "$THREE" "$UPLOT" > "$dest/VERSIONS"
( cd "$dest" && sha256sum three.module.min.js uPlot.iife.min.js uPlot.min.css > SHA256SUMS )
echo "fetched three $THREE and uplot $UPLOT into $dest"

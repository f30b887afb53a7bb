#!/usr/bin/env bash
# LinkLab's first frame against two anchors, in fresh headless Chromium, interleaved in one run:
#   three           three.js 0.187 + urdf-loader 0.13.1, bundled and minified with esbuild,
#                   drawing the Puma 560 that LinkLab opens with from a URDF of plain shapes
#                   (scripts/bench/first-frame/three/): the most common web robot viewer;
#   blank           one WebGL2 triangle (scripts/bench/first-frame/blank/): this browser's floor;
#   linklab         the site in DIST, with --disable-gpu: no WebGPU adapter, so its loader
#                   switches to the WebGL2 build (what a browser without WebGPU gets);
#   linklab-webgpu  the site in DIST with WebGPU on SwiftShader (the WebGPU build).
# Every run is a new browser with a new profile (scripts/bench/first-frame/measure.js: the first
# animation frame after the page's first draw call, from the start of the navigation). ROUNDS
# rounds (default 5), each page once a round, the order turning by one each round; prints each
# page's median and runs, the ratios, and how far each is above the floor.
#
#   bash scripts/bench/first-frame.sh DIST [ROUNDS]      (DIST: a release build, e.g. dist/)
#
# Needs /usr/bin/chromium, node, npm and python3. The first run installs three, urdf-loader and
# esbuild from npm into ${XDG_CACHE_HOME:-~/.cache}/linklab-bench/first-frame (and
# playwright-core, where tests/e2e has none yet); no browser is downloaded. Serves on 127.0.0.1
# only. A round takes some 10 s on the project's 2-core machine. Absolute times follow the
# machine's load: compare the ratios, from one run.
set -euo pipefail
caller_pwd="$PWD"
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
# shellcheck source=scripts/bench/first-frame/common.sh
. "$ROOT/scripts/bench/first-frame/common.sh"
ff_args first-frame 5 "$caller_pwd" "$@" # sets dist and rounds

ff_playwright
ff_npm three@0.187.0 urdf-loader@0.13.1 esbuild@0.28.2
site="$FF_CACHE/three-site"
rm -rf "$site"
cp -r "$FF_DIR/three" "$site"
(cd "$site" && "$FF_CACHE/node_modules/.bin/esbuild" main.js --bundle --minify --format=esm \
  --outfile=bundle.js --log-level=warning)
echo "first-frame: three.js page: bundle.js $(gzip -9c "$site/bundle.js" | wc -c) B gzip -9, $(wc -c <"$site/puma560.urdf") B of URDF"

three_url="" blank_url="" linklab_url=""
ff_serve "$site" three_url
ff_serve "$FF_DIR/blank" blank_url
ff_serve "$dist" linklab_url
pages=("three $three_url" "blank $blank_url" "linklab $linklab_url" "linklab-webgpu $linklab_url webgpu")
out="$FF_CACHE/first-frame-$(date -u +%Y%m%dT%H%M%SZ).jsonl"
: >"$out"
for ((r = 0; r < rounds; r++)); do
  echo "first-frame: round $((r + 1)) of $rounds" >&2
  for ((i = 0; i < ${#pages[@]}; i++)); do
    # shellcheck disable=SC2086 # NAME URL [webgpu]
    ff_measure ${pages[(r + i) % ${#pages[@]}]} >>"$out"
  done
done
python3 "$FF_DIR/summarize.py" "$out" linklab/three linklab/blank linklab-webgpu/three three/blank --floor blank
echo "first-frame: runs in $out"

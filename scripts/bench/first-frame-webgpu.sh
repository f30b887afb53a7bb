#!/usr/bin/env bash
# LinkLab's first frame on WebGPU (SwiftShader, headless Chromium) against the WebGPU floor of
# the same browser: a page that only gets an adapter and a device, configures its canvas and
# draws one triangle (blank-webgpu/). Interleaved rounds in one run (ROUNDS, default 7), a new
# browser and profile each time (scripts/bench/first-frame/measure.js, as first-frame.sh uses
# it), medians and their ratio. Installs playwright-core on demand where tests/e2e has none
# (scripts/bench/first-frame/common.sh); serves on 127.0.0.1 only; not part of the test suite.
#
#   bash scripts/bench/first-frame-webgpu.sh DIST [ROUNDS]
set -euo pipefail
caller_pwd="$PWD"
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
# shellcheck source=scripts/bench/first-frame/common.sh
. "$ROOT/scripts/bench/first-frame/common.sh"
ff_args first-frame-webgpu 7 "$caller_pwd" "$@" # sets dist and rounds

ff_playwright
blank_url="" linklab_url=""
ff_serve "$ROOT/scripts/bench/blank-webgpu" blank_url
ff_serve "$dist" linklab_url
out="$FF_CACHE/first-frame-webgpu-$(date -u +%Y%m%dT%H%M%SZ).jsonl"
: >"$out"
for ((r = 1; r <= rounds; r++)); do
  ff_measure blank-webgpu "$blank_url" webgpu >>"$out"
  ff_measure linklab-webgpu "$linklab_url" webgpu >>"$out"
done
python3 "$FF_DIR/summarize.py" "$out" linklab-webgpu/blank-webgpu
echo "first-frame-webgpu: runs in $out"

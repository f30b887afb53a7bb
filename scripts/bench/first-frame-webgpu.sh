#!/usr/bin/env bash
# LinkLab's first frame on WebGPU (SwiftShader, headless Chromium) against the WebGPU floor of
# the same browser: a page that only gets an adapter and a device, configures its canvas and
# draws one triangle (blank-webgpu/). Interleaved rounds in one run, medians and their ratio.
# Uses the workplace's first-frame harness (../shared/bench/first-frame/measure.js, whose npm
# packages its run.sh installs); not part of the test suite.
# usage: bash scripts/bench/first-frame-webgpu.sh DIST [ROUNDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
harness=$(cd "$here/../../../shared/bench/first-frame" && pwd)
dist=$(cd "${1:?usage: first-frame-webgpu.sh DIST [ROUNDS]}" && pwd); rounds=${2:-7}
modules=${XDG_CACHE_HOME:-$HOME/.cache}/linklab-first-frame/node_modules
[ -d "$modules/playwright-core" ] || { echo "run $harness/run.sh once first (it installs the harness's packages)" >&2; exit 1; }
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT
base=$((20000 + RANDOM % 20000))
python3 -m http.server --bind 127.0.0.1 --directory "$here/blank-webgpu" $base >/dev/null 2>&1 & pids+=($!)
python3 -m http.server --bind 127.0.0.1 --directory "$dist" $((base + 1)) >/dev/null 2>&1 & pids+=($!)
sleep 1
out=$(mktemp)
for ((r = 1; r <= rounds; r++)); do
  NODE_PATH="$modules" node "$harness/measure.js" blank-webgpu "http://127.0.0.1:$base/" webgpu >> "$out"
  NODE_PATH="$modules" node "$harness/measure.js" linklab-webgpu "http://127.0.0.1:$((base + 1))/" webgpu >> "$out"
done
python3 - "$out" <<'PY'
import json, statistics, sys
by = {}
for line in open(sys.argv[1]):
    r = json.loads(line)
    if isinstance(r.get("ms"), (int, float)):
        by.setdefault(r["name"], []).append(round(r["ms"]))
med = {n: statistics.median(v) for n, v in by.items()}
for n, v in by.items():
    print(f"{n:16s}median {med[n]:.0f} ms  runs {v}")
if len(med) == 2:
    print(f"linklab-webgpu / blank-webgpu = {med['linklab-webgpu'] / med['blank-webgpu']:.2f}")
PY
rm -f "$out"

#!/usr/bin/env bash
# The core's hot paths in WebAssembly (headless Chromium) against native, back to back on this
# machine: `linklab bench --json` on every preset, then crates/kin/tests/wasm_bench.rs (the same
# pools and operations), then `linklab bench --json` again. Prints per preset and operation the
# native median (the mean of the two native runs, which bracket the wasm run in time), the wasm
# median and their ratio. Both builds as the project builds them: native with
# .cargo/config.toml's flags, wasm with WebAssembly SIMD.
#
#   bash scripts/bench/wasm-vs-native.sh [OUT_DIR]   (OUT_DIR keeps the raw JSON lines)
set -euo pipefail
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
cd "$ROOT"
out=${1:-$(mktemp -d)}
mkdir -p "$out"

cargo build --quiet --release -p linklab-cli
cargo test --quiet --release --target wasm32-unknown-unknown -p linklab-kin --test wasm_bench --no-run
# linklab_kin::presets::PRESETS, which the wasm bench runs.
presets="puma560 stanford ur5 irb140 irb6000 panda scara planar3 redundant7"

native() {
  for p in $presets; do target/release/linklab bench --json --robot "preset:$p"; done >"$out/$1.jsonl"
}
native native-1
cargo test --release --target wasm32-unknown-unknown -p linklab-kin --test wasm_bench -- \
  --include-ignored --nocapture wasm_hot_path_medians 2>&1 | tee "$out/wasm.log" | grep '^wasm bench'
grep -o '{"wasm":true.*}' "$out/wasm.log" >"$out/wasm.jsonl"
native native-2

python3 - "$out" <<'EOF'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
def read(name):
    rows = {}
    for line in (out / name).read_text().splitlines():
        if line.startswith("{"):
            r = json.loads(line)
            rows[(r["robot"], r["op"])] = r["ns_median"]
    return rows
n1, n2, w = read("native-1.jsonl"), read("native-2.jsonl"), read("wasm.jsonl")
print(f"{'robot':<32} {'op':<15} {'native ns':>10} {'wasm ns':>10} {'wasm/native':>11}")
worst = 0.0
for (robot, op), wasm_ns in w.items():
    native_ns = 0.5 * (n1[(robot, op)] + n2[(robot, op)])
    ratio = wasm_ns / native_ns
    worst = max(worst, ratio)
    print(f"{robot:<32} {op:<15} {native_ns:>10.1f} {wasm_ns:>10.1f} {ratio:>10.2f}x")
print(f"worst ratio {worst:.2f}x; raw lines in {out}")
EOF

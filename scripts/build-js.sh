#!/usr/bin/env bash
# Builds LinkLab's JavaScript API (crates/js) into pkg/: the ES module pkg/linklab.js, its wasm
# pkg/linklab_bg.wasm, TypeScript types pkg/linklab.d.ts and a package.json. cargo builds the
# wasm (release profile, WebAssembly SIMD from .cargo/config.toml), wasm-bindgen (the one
# scripts/setup.sh installs, at Cargo.lock's version) writes the module, npm's wasm-opt shrinks it.
# README: "A JavaScript API".
#
#   LINKLAB_SKIP_SETUP=1  don't run scripts/setup.sh (scripts/test.sh has run it)
set -euo pipefail
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

if [ "${LINKLAB_SKIP_SETUP:-0}" != 1 ]; then
  bash scripts/setup.sh serve
fi

CARGO_TARGET_DIR="$SITE_TARGET_DIR" cargo build --quiet -p linklab-js --lib --release --target wasm32-unknown-unknown
WASM="$SITE_TARGET_DIR/wasm32-unknown-unknown/release/linklab_js.wasm"
rm -rf pkg
wasm-bindgen --target web --out-dir pkg --out-name linklab "$WASM"
wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
  --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd \
  pkg/linklab_bg.wasm -o pkg/linklab_bg.wasm
VERSION="$(cargo metadata --no-deps --format-version 1 --offline |
  python3 -c 'import json, sys; print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "linklab-js"))')"
cat >pkg/package.json <<JSON
{
  "name": "linklab",
  "version": "$VERSION",
  "description": "LinkLab's kinematics and dynamics core as an ES module (WebAssembly)",
  "license": "MIT OR Apache-2.0",
  "type": "module",
  "main": "linklab.js",
  "module": "linklab.js",
  "types": "linklab.d.ts",
  "files": ["linklab_bg.wasm", "linklab.js", "linklab.d.ts", "linklab_bg.wasm.d.ts"],
  "sideEffects": ["./snippets/*"]
}
JSON
gz() { gzip -9 -c "$1" | wc -c; }
echo "build-js: pkg/linklab_bg.wasm $(wc -c <pkg/linklab_bg.wasm) B raw / $(gz pkg/linklab_bg.wasm) B gzip -9, pkg/linklab.js $(wc -c <pkg/linklab.js) B raw / $(gz pkg/linklab.js) B gzip -9"

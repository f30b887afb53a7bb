#!/usr/bin/env bash
# Builds LinkLab's JavaScript API (crates/js) with wasm-pack into pkg/ (the ES module
# pkg/linklab.js, its wasm pkg/linklab_bg.wasm, TypeScript types pkg/linklab.d.ts and a
# package.json), then optimises the wasm with npm's wasm-opt (wasm-pack's own would be
# downloaded). README: "A JavaScript API".
#
#   LINKLAB_SKIP_SETUP=1  don't run scripts/setup.sh (scripts/test.sh has run it)
set -euo pipefail
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

if [ "${LINKLAB_SKIP_SETUP:-0}" != 1 ]; then
  bash scripts/setup.sh
fi

# wasm-pack uses the wasm-bindgen on PATH (scripts/setup.sh installs the one Cargo.lock pins).
wasm-pack --quiet build crates/js --release --target web --out-dir "$ROOT/pkg" --out-name linklab
wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
  --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd \
  pkg/linklab_bg.wasm -o pkg/linklab_bg.wasm
gz() { gzip -9 -c "$1" | wc -c; }
echo "build-js: pkg/linklab_bg.wasm $(wc -c <pkg/linklab_bg.wasm) B raw / $(gz pkg/linklab_bg.wasm) B gzip -9, pkg/linklab.js $(wc -c <pkg/linklab.js) B raw / $(gz pkg/linklab.js) B gzip -9"

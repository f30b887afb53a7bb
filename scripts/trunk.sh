#!/usr/bin/env bash
# Runs trunk (`build`, `serve`, … with its arguments) with the web builds' size settings, which
# need cargo flags that Trunk.toml cannot pass:
#   - the standard library rebuilt from rust-src (scripts/setup.sh adds it) with its
#     `optimize_for_size` algorithms;
#   - `-C panic=immediate-abort`: a panic traps at once, without formatting a message, so the
#     panic strings and most of core::fmt leave the wasm (about 60 KB gzip on the WebGL2 build;
#     wasm tests and native builds keep their panic messages);
#   - `-Z fmt-debug=none`: `Debug` formatting compiles to nothing (about 34 KB gzip on the WebGL2
#     build against the full `Debug`, mostly wgpu's and naga's). The app shows no `Debug` output
#     to users: its messages quote what a user typed with `linklab_kin::human::quoted`, never
#     `{:?}` (only tests, which build without this flag, use it); a rare wgpu or naga error
#     message may lose the `Debug` detail it embeds;
#   - `-Z location-detail=none`: no file/line data for panic locations (which immediate-abort
#     never prints; about 10 KB gzip on the WebGPU build);
#   - `-C target-feature=+simd128`: WebAssembly SIMD, as in .cargo/config.toml (whose rustflags
#     this variable replaces): faster, and 7 KB gzip smaller on the WebGL2 build.
# Both are unstable options; RUSTC_BOOTSTRAP=1 lets the stable toolchain (Rust 1.95, README)
# take them, for these builds only. Together with the WebGL2 build's pre-translated shaders they
# keep that build under the 800 KB budget (README.md, "Size").
set -euo pipefail
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"
export CARGO_TARGET_DIR="$SITE_TARGET_DIR"
export RUSTC_BOOTSTRAP=1
export CARGO_UNSTABLE_BUILD_STD=std,panic_abort
export CARGO_UNSTABLE_BUILD_STD_FEATURES=optimize_for_size
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-Zunstable-options -Cpanic=immediate-abort -Zfmt-debug=none -Zlocation-detail=none -Ctarget-feature=+simd128"

# Trunk runs cargo --offline (Trunk.toml): fetch first what the builds need, the workspace's
# crates and the standard library's own (its workspace ships in rust-src with a Cargo.lock).
cargo fetch --quiet
cargo fetch --quiet --target wasm32-unknown-unknown \
  --manifest-path "$(rustc --print sysroot)/lib/rustlib/src/rust/library/Cargo.toml"

exec trunk "$@"

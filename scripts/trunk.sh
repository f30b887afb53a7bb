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
case " $* " in
  *" --release "*)
    export RUSTC_BOOTSTRAP=1
    export CARGO_UNSTABLE_BUILD_STD=std,panic_abort
    export CARGO_UNSTABLE_BUILD_STD_FEATURES=optimize_for_size
    export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-Zunstable-options -Cpanic=immediate-abort -Zfmt-debug=none -Zlocation-detail=none -Ctarget-feature=+simd128"
    ;;
  *)
    # The `serve` profile (Cargo.toml): the prebuilt standard library, none of the size flags.
    export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-Ctarget-feature=+simd128"
    ;;
esac

# Trunk runs cargo --offline (Trunk.toml): fetch first what the builds need, the workspace's
# crates and (for the release builds) the standard library's own (its workspace ships in
# rust-src with a Cargo.lock).
cargo fetch --quiet
if [ -n "${CARGO_UNSTABLE_BUILD_STD:-}" ]; then
  cargo fetch --quiet --target wasm32-unknown-unknown \
    --manifest-path "$(rustc --print sysroot)/lib/rustlib/src/rust/library/Cargo.toml"
fi

# `bash scripts/trunk.sh prebuild`: only the cargo part of `trunk build` (the serve profile), for
# each of index.html's rust links with the same arguments Trunk gives cargo, so that Trunk finds
# the wasm built: scripts/setup.sh runs it beside the cargo tools' compile on a first serve.
if [ "${1:-}" = prebuild ]; then
  python3 - <<'PY' | while IFS= read -r line; do
import re, shlex
html = open("index.html", encoding="utf-8").read()
for link in re.findall(r"<link data-trunk rel=\"rust\"[^>]*>", html):
    attr = dict(re.findall(r'([\w-]+)="([^"]*)"', link))
    args = ["--manifest-path", attr["href"], "--profile", attr["data-cargo-profile-dev"], "--bin", attr["data-bin"]]
    if "data-cargo-no-default-features" in link:
        args.append("--no-default-features")
    if "data-cargo-features" in attr:
        args += ["--features", attr["data-cargo-features"]]
    print(shlex.join(args))
PY
    eval "set -- $line"
    echo "trunk.sh prebuild: cargo build --target=wasm32-unknown-unknown $*"
    cargo build --quiet --target=wasm32-unknown-unknown "$@"
  done
  exit 0
fi

exec trunk "$@"

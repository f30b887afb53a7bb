#!/usr/bin/env bash
# Install what building, serving and testing LinkLab needs. Idempotent: when all is
# present it only checks and returns in a second or two.
#
#   - the wasm32-unknown-unknown Rust target and the rust-src component (scripts/trunk.sh
#     rebuilds the standard library for the web builds)
#   - wasm-bindgen-cli (wasm-bindgen + wasm-bindgen-test-runner) at exactly the
#     wasm-bindgen version in Cargo.lock
#   - trunk at TRUNK_VERSION below (the one place it is pinned)
#   - wasm-pack at WASM_PACK_VERSION below (scripts/build-js.sh, the JavaScript API)
#   - Debian's chromium + chromium-driver and Mesa's lavapipe Vulkan driver (apt)
#   - tests/e2e npm packages: binaryen (wasm-opt 132), terser (the JS glue), playwright-core, pngjs
#
# Nothing is downloaded from outside crates.io, Debian's apt mirrors and the npm
# registry. Needs root (or sudo) only when the apt packages are missing.
set -euo pipefail

# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

# Trunk 0.22 needs a newer rustc than the machines have (1.95).
TRUNK_VERSION="0.21.14"
WASM_PACK_VERSION="0.15.1"

say() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }
have() { command -v "$1" >/dev/null 2>&1; }

have cargo || die "cargo not found (install Rust with rustup first)"
have rustup || die "rustup not found (needed for the wasm32 target)"

# --- Rust wasm target ---------------------------------------------------------
if rustup target list --installed | grep -qx 'wasm32-unknown-unknown'; then
  say "wasm32-unknown-unknown target: ok"
else
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi
if rustup component list --installed | grep -qx 'rust-src'; then
  say "rust-src component: ok"
else
  say "adding the rust-src component"
  rustup component add rust-src
fi

# --- wasm-bindgen-cli, pinned to Cargo.lock ----------------------------------
[ -f Cargo.lock ] || die "Cargo.lock missing: the wasm-bindgen version is read from it"
WB_VERSION="$(awk '
  /^\[\[package\]\]/ { in_wb = 0 }
  /^name = "wasm-bindgen"$/ { in_wb = 1; next }
  in_wb && /^version = / { gsub(/"/, "", $3); print $3; exit }
' Cargo.lock)"
[ -n "$WB_VERSION" ] || die "no wasm-bindgen package in Cargo.lock"

tool_version() { # prints the version a tool reports, or nothing
  "$1" --version 2>/dev/null | awk '{ print $2; exit }' || true
}
wb_have="$(tool_version wasm-bindgen)"
wbt_have="$(tool_version wasm-bindgen-test-runner)"
if [ "$wb_have" = "$WB_VERSION" ] && [ "$wbt_have" = "$WB_VERSION" ]; then
  say "wasm-bindgen-cli $WB_VERSION: ok"
else
  say "installing wasm-bindgen-cli $WB_VERSION (have: ${wb_have:-none}; takes a few minutes)"
  cargo install --force "wasm-bindgen-cli@$WB_VERSION"
fi

# --- trunk ------------------------------------------------------------------
trunk_installing() { # another `cargo install ... trunk` (e.g. started by hand) running?
  have pgrep && pgrep -f 'cargo install.*trunk' >/dev/null 2>&1
}
# Wait at most this long (s) for someone else's install before installing here anyway.
TRUNK_WAIT_S="${LINKLAB_TRUNK_WAIT_S:-900}"
if [ "$(tool_version trunk)" != "$TRUNK_VERSION" ] && trunk_installing; then
  say "a cargo install of trunk is already running; waiting for it (at most ${TRUNK_WAIT_S} s)"
  waited=0
  while trunk_installing && [ "$waited" -lt "$TRUNK_WAIT_S" ]; do
    sleep 10
    waited=$((waited + 10))
  done
  if trunk_installing; then say "still running after ${TRUNK_WAIT_S} s; installing trunk here"; fi
fi
if [ "$(tool_version trunk)" = "$TRUNK_VERSION" ]; then
  say "trunk $TRUNK_VERSION: ok"
else
  say "installing trunk $TRUNK_VERSION (takes ~8 minutes)"
  cargo install --locked "trunk@$TRUNK_VERSION"
fi

# --- wasm-pack (the JavaScript API's build) -------------------------------------
if [ "$(tool_version wasm-pack)" = "$WASM_PACK_VERSION" ]; then
  say "wasm-pack $WASM_PACK_VERSION: ok"
else
  say "installing wasm-pack $WASM_PACK_VERSION (takes ~3 minutes)"
  cargo install --locked "wasm-pack@$WASM_PACK_VERSION"
fi

# --- Debian packages: chromium, chromedriver, lavapipe -------------------------
lavapipe_icd() { compgen -G '/usr/share/vulkan/icd.d/lvp_icd.*.json' >/dev/null; }
if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] && lavapipe_icd; then
  say "chromium, chromedriver, lavapipe: ok"
else
  have apt-get || die "chromium/chromedriver/lavapipe missing and no apt-get to install them"
  SUDO=()
  if [ "$(id -u)" -ne 0 ]; then
    have sudo || die "need root or sudo to apt-get install chromium chromium-driver mesa-vulkan-drivers libvulkan1"
    SUDO=(sudo)
  fi
  say "installing chromium chromium-driver mesa-vulkan-drivers libvulkan1 (apt)"
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
    chromium chromium-driver mesa-vulkan-drivers libvulkan1
  if ! { [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] && lavapipe_icd; }; then
    die "apt-get finished but chromium/chromedriver/lavapipe are still missing"
  fi
fi

# --- npm packages for e2e + wasm-opt ------------------------------------------
have node || die "node not found (Node.js 20+ is needed for the e2e tests and wasm-opt)"
have npm || die "npm not found"
STAMP="$E2E_DIR/node_modules/.linklab-setup-stamp"
want_stamp="$(cat "$E2E_DIR/package.json" "$E2E_DIR/package-lock.json" 2>/dev/null | sha256sum | awk '{ print $1 }')"
if [ -d "$E2E_DIR/node_modules" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want_stamp" ]; then
  say "npm packages in $E2E_DIR: ok"
else
  if [ -f "$E2E_DIR/package-lock.json" ]; then
    say "npm ci in $E2E_DIR"
    (cd "$E2E_DIR" && npm ci --no-audit --no-fund --loglevel=error)
  else
    say "npm install in $E2E_DIR (no package-lock.json)"
    (cd "$E2E_DIR" && npm install --no-audit --no-fund --loglevel=error)
    want_stamp="$(cat "$E2E_DIR/package.json" "$E2E_DIR/package-lock.json" 2>/dev/null | sha256sum | awk '{ print $1 }')"
  fi
  printf '%s\n' "$want_stamp" >"$STAMP"
fi
WASM_OPT="$E2E_DIR/node_modules/.bin/wasm-opt"
[ -x "$E2E_DIR/node_modules/.bin/terser" ] || die "terser missing after npm install"
[ -x "$WASM_OPT" ] || die "$WASM_OPT missing after npm install"
say "wasm-opt: $("$WASM_OPT" --version 2>/dev/null | head -n1)"
say "done (scripts that build put $E2E_DIR/node_modules/.bin first on PATH for trunk's wasm-opt)"

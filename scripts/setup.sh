#!/usr/bin/env bash
# Installs what LinkLab needs and is missing, and nothing else. Idempotent: with everything
# present it only checks, in a second or two.
#
#   bash scripts/setup.sh serve   what building and serving the site needs:
#                                   - the wasm32-unknown-unknown target and rust-src (the web builds
#                                     rebuild the standard library: scripts/trunk.sh)
#                                   - wasm-bindgen-cli at the wasm-bindgen version in Cargo.lock
#                                   - trunk at TRUNK_VERSION below (the one place it is pinned)
#                                   - tests/e2e's npm packages (binaryen's wasm-opt 132, terser for
#                                     the JS glue; playwright-core and pngjs come along, 5 s)
#   bash scripts/setup.sh test    (the default) all of that, and what the tests add:
#                                   - Debian's chromium + chromium-driver and Mesa's lavapipe (apt)
#
# Each step says what it installs, why, and how long it took; a step that takes more than 30 s
# says so before it starts. Downloads run while cargo compiles: the apt and npm installs start
# first, in the background, and wasm-bindgen-cli and trunk compile side by side (two cargo
# installs keep both cores busy through each other's serial stretches: linking, build scripts).
#
# The cargo tools are built for what LinkLab uses and for a quick first install
# (scripts/bench/fresh-setup.sh measures it): --no-default-features (no TLS stack: Trunk runs
# offline, wasm-bindgen-test-runner talks to a local chromedriver), no LTO, 16 codegen units, no
# debug info, and trunk at opt-level 0 (it only runs cargo, wasm-bindgen and wasm-opt and copies
# files: 2 min 48 s to compile here against 11 min for the default install), wasm-bindgen at
# opt-level 1 (it rewrites each wasm; 1 min 50 s against 5 min 20 s).
#
# Nothing is downloaded from outside crates.io, Debian's apt mirrors and the npm registry.
# Needs root (or sudo) only when the apt packages are missing.
set -euo pipefail

# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

MODE="${1:-test}"
case "$MODE" in
  serve | test) ;;
  *)
    echo "usage: bash scripts/setup.sh [serve|test]" >&2
    exit 2
    ;;
esac

# Trunk 0.22 needs a newer rustc than the machines have (1.95).
TRUNK_VERSION="0.21.14"

T0=$SECONDS
say() { printf 'setup [%3ss]: %s\n' "$((SECONDS - T0))" "$*"; }
die() {
  printf 'setup: error: %s\n' "$*" >&2
  exit 1
}
have() { command -v "$1" >/dev/null 2>&1; }

have cargo || die "cargo not found (install Rust with rustup first: https://rustup.rs)"
have rustup || die "rustup not found (needed for the wasm32 target)"

LOGS="$(mktemp -d "${TMPDIR:-/tmp}/linklab-setup.XXXXXX")"
declare -A JOB_PID=() JOB_START=() JOB_WHAT=()
cleanup() {
  local name
  for name in "${!JOB_PID[@]}"; do kill "${JOB_PID[$name]}" 2>/dev/null || true; done
  rm -rf "$LOGS"
}
trap cleanup EXIT

# start NAME "what and why" "about how long" COMMAND...: runs COMMAND in the background, its
# output in a log that is shown if it fails.
start() {
  local name=$1 what=$2 eta=$3
  shift 3
  say "$name: $what${eta:+ — $eta}"
  JOB_WHAT[$name]=$what
  JOB_START[$name]=$SECONDS
  "$@" >"$LOGS/$name.log" 2>&1 &
  JOB_PID[$name]=$!
}

# finish NAME: waits for the job, then says how long it took (or shows its log and stops).
finish() {
  local name=$1
  if wait "${JOB_PID[$name]}"; then
    unset 'JOB_PID[$name]'
    say "$name: done in $((SECONDS - JOB_START[$name])) s"
  else
    unset 'JOB_PID[$name]'
    tail -n 40 "$LOGS/$name.log" >&2
    die "$name failed (${JOB_WHAT[$name]}); its log is above"
  fi
}

tool_version() { # prints the version a tool reports, or nothing
  "$1" --version 2>/dev/null | awk '{ print $2; exit }' || true
}

# fast_install OPT_LEVEL ARGS...: `cargo install ARGS` with a quick-to-compile release profile
# (see the header).
fast_install() {
  local opt_level=$1
  shift
  CARGO_PROFILE_RELEASE_OPT_LEVEL=$opt_level CARGO_PROFILE_RELEASE_LTO=false \
    CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 CARGO_PROFILE_RELEASE_DEBUG=0 \
    CARGO_PROFILE_RELEASE_INCREMENTAL=false CARGO_PROFILE_RELEASE_STRIP=true \
    cargo install --quiet --no-default-features "$@"
}

# --- apt (tests only), first: its download runs while cargo compiles -------------
lavapipe_icd() { compgen -G '/usr/share/vulkan/icd.d/lvp_icd.*.json' >/dev/null; }
apt_install() {
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
    chromium chromium-driver mesa-vulkan-drivers libvulkan1
  [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] && lavapipe_icd
}
if [ "$MODE" = test ]; then
  if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] && lavapipe_icd; then
    say "chromium, chromedriver, lavapipe: ok"
  else
    have apt-get || die "chromium/chromedriver/lavapipe missing and no apt-get to install them"
    if [ "$(id -u)" -ne 0 ] && ! have sudo; then
      die "need root or sudo to apt-get install chromium chromium-driver mesa-vulkan-drivers libvulkan1"
    fi
    start apt "installing Debian's chromium, chromium-driver and Mesa's lavapipe (the browser tests and the native render tests)" \
      "about 1 minute" apt_install
  fi
fi

# --- npm packages: wasm-opt and terser for the site, the e2e driver ----------------
have node || die "node not found (Node.js 20+ builds the site's JS and runs the e2e tests)"
have npm || die "npm not found"
STAMP="$E2E_DIR/node_modules/.linklab-setup-stamp"
want_stamp="$(cat "$E2E_DIR/package.json" "$E2E_DIR/package-lock.json" | sha256sum | awk '{ print $1 }')"
if [ -d "$E2E_DIR/node_modules" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want_stamp" ]; then
  say "npm packages in $E2E_DIR: ok"
else
  npm_install() {
    (cd "$E2E_DIR" && npm ci --no-audit --no-fund --loglevel=error) && printf '%s\n' "$want_stamp" >"$STAMP"
  }
  start npm "npm ci in $E2E_DIR (binaryen's wasm-opt and terser shrink the site; playwright-core drives the e2e tests)" "" npm_install
fi

# --- Rust targets ----------------------------------------------------------------
if rustup target list --installed | grep -qx 'wasm32-unknown-unknown'; then
  say "wasm32-unknown-unknown target: ok"
else
  say "adding the wasm32-unknown-unknown target (the app is WebAssembly)"
  rustup target add wasm32-unknown-unknown
fi
if rustup component list --installed | grep -qx 'rust-src'; then
  say "rust-src component: ok"
else
  say "adding the rust-src component (the web builds rebuild the standard library for size)"
  rustup component add rust-src
fi

# --- cargo tools, side by side -----------------------------------------------------
[ -f Cargo.lock ] || die "Cargo.lock missing: the wasm-bindgen version is read from it"
WB_VERSION="$(awk '
  /^\[\[package\]\]/ { in_wb = 0 }
  /^name = "wasm-bindgen"$/ { in_wb = 1; next }
  in_wb && /^version = / { gsub(/"/, "", $3); print $3; exit }
' Cargo.lock)"
[ -n "$WB_VERSION" ] || die "no wasm-bindgen package in Cargo.lock"
if [ "$(tool_version wasm-bindgen)" = "$WB_VERSION" ] && [ "$(tool_version wasm-bindgen-test-runner)" = "$WB_VERSION" ]; then
  say "wasm-bindgen-cli $WB_VERSION: ok"
else
  # No --locked: its lock file asks for crates this registry copy lacks (shared/TOOLCHAIN.md).
  start wasm-bindgen "compiling wasm-bindgen-cli $WB_VERSION (the app's JS glue; its test runner drives the browser tests)" \
    "about 4½ minutes on 2 cores beside trunk (2 alone)" fast_install 1 --force "wasm-bindgen-cli@$WB_VERSION"
fi
if [ "$(tool_version trunk)" = "$TRUNK_VERSION" ]; then
  say "trunk $TRUNK_VERSION: ok"
else
  start trunk "compiling trunk $TRUNK_VERSION (builds the site)" "about 5 minutes on 2 cores beside wasm-bindgen-cli (3 alone)" \
    fast_install 0 --locked --force "trunk@$TRUNK_VERSION"
fi

# --- the first serve build's compile, beside the tools' (serve only) --------------------
# What `trunk build` will ask of cargo (scripts/trunk.sh prebuild), so that Trunk, once
# compiled, only binds it: the two compiles fill each other's single-core stretches.
if [ "$MODE" = serve ] && [ "${LINKLAB_RELEASE:-0}" != 1 ] && [ -n "${JOB_PID[trunk]:-}" ] &&
  ! site_current serve && ! site_current release; then
  start site "compiling the app's serve build beside the tools (Trunk then only binds it)" \
    "about 4 minutes on 2 cores beside them" bash scripts/trunk.sh prebuild
fi

for name in apt npm wasm-bindgen trunk site; do
  if [ -n "${JOB_PID[$name]:-}" ]; then finish "$name"; fi
done
[ -x "$E2E_DIR/node_modules/.bin/terser" ] || die "terser missing after npm ci"
[ -x "$E2E_DIR/node_modules/.bin/wasm-opt" ] || die "wasm-opt missing after npm ci"
say "ready to $MODE in $((SECONDS - T0)) s"

#!/usr/bin/env bash
# Set up, then run every LinkLab test layer, stopping at the first failure:
#
#   1. native   cargo test --workspace
#   2. wasm     wasm-bindgen tests in headless Chromium, for linklab-kin and linklab-render (with
#               and without its WebGL2 backend), the test files that hold them (the app itself is
#               tested in the browser by layer 3, on the release build)
#   3. e2e      trunk build --release (scripts/trunk.sh) and the JavaScript API's module
#               (scripts/build-js.sh, pkg/), both built in the background while layers 1 and 2
#               run; the gzip size budgets; then tests/e2e/*.spec.mjs (node:test +
#               playwright-core) against dist/ served on 127.0.0.1
#
# Everything runs by default. Knobs (all optional):
#   LINKLAB_SKIP_SETUP=1    don't run scripts/setup.sh
#   LINKLAB_SKIP_NATIVE=1   skip layer 1
#   LINKLAB_SKIP_WASM=1     skip layer 2
#   LINKLAB_SKIP_E2E=1      skip layer 3
#   LINKLAB_GZIP_BUDGET=N     bytes allowed for gzip -9 of the WebGPU build's .wasm + .js
#                             (default 450 000, issue 25's budget)
#   LINKLAB_GZIP_BUDGET_GL=N  the same for the WebGL2 build (default 900 000)
#   LINKLAB_GZIP_BUDGET_WORKER=N  the same for the compute worker (default 450 000)
set -euo pipefail

# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

GZIP_BUDGET="${LINKLAB_GZIP_BUDGET:-450000}"
GZIP_BUDGET_GL="${LINKLAB_GZIP_BUDGET_GL:-900000}"
GZIP_BUDGET_WORKER="${LINKLAB_GZIP_BUDGET_WORKER:-450000}"
export CHROMEDRIVER="${CHROMEDRIVER:-/usr/bin/chromedriver}"
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-120}"
export WASM_BINDGEN_TEST_WEBDRIVER_JSON="${WASM_BINDGEN_TEST_WEBDRIVER_JSON:-$ROOT/.cargo/webdriver.json}"

LOG_DIR="$(mktemp -d "${TMPDIR:-/tmp}/linklab-test.XXXXXX")"
LAYERS=(native wasm e2e)
declare -A STATUS=([native]="not run" [wasm]="not run" [e2e]="not run")
declare -A PASSED=([native]=0 [wasm]=0 [e2e]=0)
CURRENT=""
SERVER_PID=""
SITE_PID=""
SIZE_LINE=""
START=$SECONDS

banner() { printf '\n==> %s\n' "$*"; }

finish() {
  local rc=$?
  if [ -n "$SITE_PID" ]; then
    kill -- -"$SITE_PID" 2>/dev/null || kill "$SITE_PID" 2>/dev/null || true
    wait "$SITE_PID" 2>/dev/null || true
  fi
  if [ -n "$SERVER_PID" ]; then
    kill "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
  fi
  if [ "$rc" -ne 0 ] && [ -n "$CURRENT" ]; then STATUS[$CURRENT]="FAILED"; fi
  printf '\n==> summary (%ss)\n' "$((SECONDS - START))"
  local layer
  for layer in "${LAYERS[@]}"; do
    printf '  %-8s %-8s %s tests passed\n' "$layer" "${STATUS[$layer]}" "${PASSED[$layer]}"
  done
  if [ -n "$SIZE_LINE" ]; then printf '  %s\n' "$SIZE_LINE"; fi
  if [ "$rc" -eq 0 ]; then
    printf 'ALL TESTS PASSED\n'
    rm -rf "$LOG_DIR"
  else
    printf 'FAILED (exit %s) in layer: %s; logs in %s\n' "$rc" "${CURRENT:-setup}" "$LOG_DIR"
  fi
  exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Sum the "N passed" of every libtest-style "test result:" line in a log
# (cargo test and wasm-bindgen-test-runner both print them).
cargo_passed() {
  awk '/^test result:/ { for (i = 2; i <= NF; i++) if ($i ~ /^passed/) s += $(i - 1) } END { print s + 0 }' "$1"
}

skip() { # skip LAYER VAR
  STATUS[$1]="skipped"
  printf '\n==> %s: skipped (%s=1)\n' "$1" "$2"
}

# --- setup --------------------------------------------------------------------
if [ "${LINKLAB_SKIP_SETUP:-0}" = 1 ]; then
  banner "setup: skipped (LINKLAB_SKIP_SETUP=1)"
else
  banner "setup"
  bash scripts/setup.sh test
fi

# --- the site, built beside layers 1 and 2 -----------------------------------------------
# Layer 3's builds (the site's three release wasm builds, the JavaScript API) need nothing of
# layers 1 and 2 and have a target directory of their own (scripts/env.sh), so they compile
# beside them: two cargo builds keep both cores busy through each other's serial stretches (a
# big crate compiling alone, a link).
SITE_PID=""
if [ "${LINKLAB_SKIP_E2E:-0}" != 1 ]; then
  banner "e2e: building the site and the JavaScript API beside layers 1 and 2 (log: $LOG_DIR/site.log)"
  # In a session of its own, so that a failure elsewhere stops it with all its cargo processes.
  setsid bash -c '. scripts/env.sh && build_site && LINKLAB_SKIP_SETUP=1 bash scripts/build-js.sh' \
    >"$LOG_DIR/site.log" 2>&1 &
  SITE_PID=$!
fi

# --- 1. native ----------------------------------------------------------------
if [ "${LINKLAB_SKIP_NATIVE:-0}" = 1 ]; then
  skip native LINKLAB_SKIP_NATIVE
else
  CURRENT=native
  banner "native: module graphs (scripts/module_graph.py)"
  python3 scripts/module_graph.py
  banner "native: cargo test --workspace"
  cargo test --workspace 2>&1 | tee "$LOG_DIR/native.log"
  PASSED[native]="$(cargo_passed "$LOG_DIR/native.log")"
  STATUS[native]="ok"
fi

# --- 2. wasm in the browser ------------------------------------------------------
if [ "${LINKLAB_SKIP_WASM:-0}" = 1 ]; then
  skip wasm LINKLAB_SKIP_WASM
else
  CURRENT=wasm
  # browser_tests CRATE_DIR: `--test NAME` for each of the crate's test files that holds browser
  # tests (wasm_bindgen_test): only those are built for wasm — linking and binding the others,
  # which have no test to run there, took 2 of linklab-kin's 2 min 22 s on a fresh machine.
  browser_tests() {
    local f
    for f in "$1"/tests/*.rs; do
      if grep -q 'wasm_bindgen_test' "$f"; then printf -- '--test %s ' "$(basename "$f" .rs)"; fi
    done
  }
  # The renderer runs twice: as in the WebGPU-only build, and as in the WebGL2-only one.
  for args in "-p linklab-kin $(browser_tests crates/kin)" \
    "-p linklab-render $(browser_tests crates/render)" \
    "-p linklab-render --no-default-features --features webgl $(browser_tests crates/render)"; do
    log="$LOG_DIR/wasm-$(echo "$args" | tr -c 'a-z0-9\n' '_').log"
    banner "wasm: cargo test --target wasm32-unknown-unknown $args(headless chromium)"
    # No debug info in these builds (the panic messages stay): a cold build of linklab-render's
    # wasm tests took 106 s so against 155 s with it, on 2 cores.
    # shellcheck disable=SC2086 # $args is a list of words
    CARGO_PROFILE_DEV_DEBUG=0 cargo test --target wasm32-unknown-unknown $args 2>&1 | tee "$log"
    n="$(cargo_passed "$log")"
    PASSED[wasm]=$((PASSED[wasm] + n))
    if [ "$n" -eq 0 ]; then
      printf 'wasm: no test passed for %s (a crate whose browser tests do not run is a failure)\n' "$args" >&2
      exit 1
    fi
  done
  STATUS[wasm]="ok"
fi

# --- 3. e2e -------------------------------------------------------------------
if [ "${LINKLAB_SKIP_E2E:-0}" = 1 ]; then
  skip e2e LINKLAB_SKIP_E2E
else
  CURRENT=e2e
  banner "e2e: the site (trunk build --release, where the sources changed) and the JavaScript API"
  site_ok=0
  wait "$SITE_PID" || site_ok=$?
  SITE_PID=""
  cat "$LOG_DIR/site.log"
  if [ "$site_ok" -ne 0 ]; then
    echo "e2e: building the site or the JavaScript API failed (its log is above)" >&2
    exit 1
  fi

  # Two builds of the app (see index.html): a browser downloads one of them.
  gz() { local total=0 f; for f in "$@"; do total=$((total + $(gzip -9 -c "$f" | wc -c))); done; echo "$total"; }
  raw() { local total=0 f; for f in "$@"; do total=$((total + $(wc -c <"$f"))); done; echo "$total"; }
  check_size() { # check_size LABEL BUDGET_BYTES GLOB: the .wasm + .js of one build in dist/
    local label=$1 budget=$2 glob=$3 wasm js wasm_gz js_gz total
    wasm="$(find dist -maxdepth 1 -name "${glob}_bg.wasm" | head -n1)"
    js="${wasm%_bg.wasm}.js"
    [ -n "$wasm" ] && [ -f "$js" ] || { echo "e2e: no ${label} build (${glob}) in dist/" >&2; exit 1; }
    wasm_gz="$(gz "$wasm")"
    js_gz="$(gz "$js")"
    total=$((wasm_gz + js_gz))
    local line="size ${label}: wasm $(raw "$wasm") B raw / ${wasm_gz} B gzip -9, js $(raw "$js") B raw / ${js_gz} B gzip -9, total gzip ${total} B (budget ${budget} B)"
    echo "e2e: $line"
    SIZE_LINE="${SIZE_LINE:+$SIZE_LINE
  }$line"
    if [ "$total" -gt "$budget" ]; then
      echo "e2e: the ${label} build's wasm+js gzip size ${total} B is over the budget of ${budget} B" >&2
      exit 1
    fi
  }
  # Trunk's content hashes are hex, so "linklab-web-[0-9a-f]*" excludes "linklab-web-gl-…".
  check_size webgpu "$GZIP_BUDGET" 'linklab-web-[0-9a-f]*'
  check_size webgl2 "$GZIP_BUDGET_GL" 'linklab-web-gl-[0-9a-f]*'
  check_size worker "$GZIP_BUDGET_WORKER" 'linklab-worker-[0-9a-f]*'


  banner "e2e: serving dist/ on 127.0.0.1"
  node "$E2E_DIR/serve.mjs" --dir dist --port 0 --host 127.0.0.1 >"$LOG_DIR/serve.log" 2>&1 &
  SERVER_PID=$!
  LINKLAB_URL=""
  for _ in $(seq 1 100); do
    LINKLAB_URL="$(sed -n 's/^LISTENING //p' "$LOG_DIR/serve.log")"
    [ -n "$LINKLAB_URL" ] && break
    kill -0 "$SERVER_PID" 2>/dev/null || { cat "$LOG_DIR/serve.log" >&2; echo "e2e: server died" >&2; exit 1; }
    sleep 0.1
  done
  [ -n "$LINKLAB_URL" ] || { cat "$LOG_DIR/serve.log" >&2; echo "e2e: server did not start" >&2; exit 1; }
  export LINKLAB_URL
  echo "e2e: $LINKLAB_URL"

  banner "e2e: node --test $E2E_DIR/*.spec.mjs"
  specs=("$E2E_DIR"/*.spec.mjs)
  node --test --test-concurrency=1 --test-reporter=spec --test-reporter-destination=stdout "${specs[@]}" 2>&1 | tee "$LOG_DIR/e2e.log"
  PASSED[e2e]="$(sed -n 's/^[^a-z]* pass \([0-9][0-9]*\)$/\1/p' "$LOG_DIR/e2e.log" | tail -n1)"
  PASSED[e2e]="${PASSED[e2e]:-0}"
  STATUS[e2e]="ok"
fi
CURRENT=""

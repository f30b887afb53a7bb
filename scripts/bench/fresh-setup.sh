#!/usr/bin/env bash
# Times the README's two commands from a fresh state, then again with nothing changed.
#
#   bash scripts/bench/fresh-setup.sh serve   `bash scripts/serve.sh` until the page is served
#                                             (HTTP 200 from 127.0.0.1), then the same again
#   bash scripts/bench/fresh-setup.sh test    `bash scripts/test.sh` to its end, then its setup
#                                             step again
#
# The fresh state, made in a temporary folder (removed at the end; LINKLAB_KEEP_FRESH=1 keeps it):
#   - a clone of this repository's HEAD (no target/, dist/, pkg/ or node_modules/);
#   - a new, empty CARGO_HOME (no registry cache, no installed tools) and an empty
#     CARGO_TARGET_DIR; a new npm cache;
#   - PATH without the current CARGO_HOME's bin, except rustup's own proxies (cargo, rustc,
#     rustup), which the fresh bin folder links to: rustup and its toolchains are what a new
#     machine of the project's kind has. The wasm32 target and rust-src, once added to that
#     toolchain, cannot be taken away here (a new machine adds them in some 20 s).
# Debian's packages cannot be made fresh without removing them: where chromium is already
# installed, the test run skips its apt step (about 1 minute on a new machine).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
MODE="${1:-}"
case "$MODE" in
  serve | test) ;;
  *)
    echo "usage: bash scripts/bench/fresh-setup.sh serve|test" >&2
    exit 2
    ;;
esac

FRESH="$(mktemp -d "${TMPDIR:-/tmp}/linklab-fresh.XXXXXX")"
SERVER=""
finish() {
  if [ -n "$SERVER" ]; then kill -- -"$SERVER" 2>/dev/null || kill "$SERVER" 2>/dev/null || true; fi
  if [ "${LINKLAB_KEEP_FRESH:-0}" = 1 ]; then
    echo "fresh-setup: kept $FRESH"
  else
    rm -rf "$FRESH"
  fi
}
trap finish EXIT

git clone --quiet "$ROOT" "$FRESH/linklab"
mkdir -p "$FRESH/cargo" "$FRESH/rustup-bin"
OLD_BIN="${CARGO_HOME:-$HOME/.cargo}/bin"
for proxy in cargo rustc rustup rustdoc; do
  [ -e "$OLD_BIN/$proxy" ] && ln -s "$OLD_BIN/$proxy" "$FRESH/rustup-bin/$proxy"
done
CLEAN_PATH="$(printf '%s' "$PATH" | tr ':' '\n' | grep -vxF "$OLD_BIN" | paste -sd: -)"
export CARGO_HOME="$FRESH/cargo"
export CARGO_TARGET_DIR="$FRESH/target"
export npm_config_cache="$FRESH/npm-cache"
export PATH="$FRESH/cargo/bin:$FRESH/rustup-bin:$CLEAN_PATH"
cd "$FRESH/linklab"
echo "fresh-setup: $(git log -1 --format='%h %s' | cut -c1-72)"
echo "fresh-setup: CARGO_HOME=$CARGO_HOME, CARGO_TARGET_DIR=$CARGO_TARGET_DIR (both empty)"

# serve_once LABEL: starts the serve command, waits for the page, stops it; prints the time.
serve_once() {
  local port log start
  port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
  log="$FRESH/serve-$1.log"
  start=$SECONDS
  setsid env LINKLAB_PORT="$port" bash scripts/serve.sh >"$log" 2>&1 &
  SERVER=$!
  until curl -fsS -o /dev/null "http://127.0.0.1:$port/" 2>/dev/null; do
    if ! kill -0 "$SERVER" 2>/dev/null; then
      cat "$log" >&2
      echo "fresh-setup: the serve command ended before serving" >&2
      exit 1
    fi
    sleep 1
  done
  local took=$((SECONDS - start))
  kill -- -"$SERVER" 2>/dev/null || true
  wait "$SERVER" 2>/dev/null || true
  SERVER=""
  grep '^setup \[' "$log" | sed 's/^/    /'
  echo "fresh-setup: serve ($1): served after $took s"
}

if [ "$MODE" = serve ]; then
  serve_once fresh
  serve_once "no change"
else
  start=$SECONDS
  # Each step and layer with the time it started at, from the start of the command.
  bash scripts/test.sh 2>&1 | tee "$FRESH/test.log" | while IFS= read -r line; do
    case "$line" in
      'setup ['* | '==> '* | 'ALL TESTS'* | FAILED*) printf '[%5s s] %s\n' "$((SECONDS - start))" "$line" ;;
    esac
  done
  took=$((SECONDS - start))
  grep -q '^ALL TESTS PASSED' "$FRESH/test.log" || {
    tail -n 60 "$FRESH/test.log" >&2
    echo "fresh-setup: the test command failed after $took s" >&2
    exit 1
  }
  echo "fresh-setup: test (fresh): all tests passed in $took s"
  start=$SECONDS
  bash scripts/setup.sh test
  echo "fresh-setup: test (no change): its setup step took $((SECONDS - start)) s"
fi

#!/usr/bin/env bash
# Screenshots of every tab at 1366 × 768, both builds, into docs/screenshots/ (the README shows
# them): builds the site if its sources changed, serves it on 127.0.0.1, runs
# tests/e2e/screenshots.mjs in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
build_site
port=${LINKLAB_SCREENSHOT_PORT:-8124}
node tests/e2e/serve.mjs --dir dist --port "$port" --host 127.0.0.1 &
server=$!
trap 'kill $server 2>/dev/null' EXIT
sleep 1
LINKLAB_URL="http://127.0.0.1:$port/" node tests/e2e/screenshots.mjs docs/screenshots

#!/usr/bin/env bash
# Set up, build the site and serve it on http://127.0.0.1:8080 (loopback only). Ctrl-C stops
# the server. The site is the release build when dist/ holds a current one (the test command
# makes it), else the quick-to-compile `serve` build (Cargo.toml's [profile.serve]: the same app,
# larger files): a first serve on a fresh machine compiles in minutes, not a quarter of an hour.
#
#   LINKLAB_PORT=8080     port to serve on
#   LINKLAB_RELEASE=1     build and serve the release build (small: what a deploy serves)
#   LINKLAB_SKIP_SETUP=1  don't run scripts/setup.sh
#   LINKLAB_WATCH=1       use `trunk serve` instead (rebuilds and reloads on changes)
set -euo pipefail

# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

PORT="${LINKLAB_PORT:-8080}"

if [ "${LINKLAB_SKIP_SETUP:-0}" != 1 ]; then
  bash scripts/setup.sh serve
fi

if [ "${LINKLAB_WATCH:-0}" = 1 ]; then
  echo "serve: trunk serve --release on http://127.0.0.1:$PORT/"
  exec bash scripts/trunk.sh serve --release --address 127.0.0.1 --port "$PORT"
fi

if [ "${LINKLAB_RELEASE:-0}" = 1 ] || site_current release; then
  echo "serve: the release build (trunk build --release through scripts/trunk.sh), where the sources changed"
  build_site release
else
  echo "serve: the serve build (trunk build, Cargo.toml's serve profile: quick to compile), where the sources changed"
  build_site serve
fi
echo "serve: serving dist/ on http://127.0.0.1:$PORT/ (Ctrl-C to stop)"
exec node tests/e2e/serve.mjs --dir dist --host 127.0.0.1 --port "$PORT"

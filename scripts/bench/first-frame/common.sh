# shellcheck shell=bash
# Sourced by scripts/bench/first-frame.sh and scripts/bench/first-frame-webgpu.sh: the npm
# packages they need, installed on demand in a cache folder, and static servers on 127.0.0.1.
#   FF_DIR    this folder (measure.js, summarize.py, the anchor pages)
#   FF_CACHE  ${XDG_CACHE_HOME:-~/.cache}/linklab-bench/first-frame: the packages, the built
#             three.js page and the results of each run
#   ff_playwright         makes playwright-core loadable by measure.js (NODE_PATH is exported)
#   ff_npm SPEC...        installs NAME@VERSION packages into FF_CACHE where they are not there
#   ff_serve DIR VAR      serves DIR on a free port of 127.0.0.1, sets VAR to its URL
#   ff_measure NAME URL [webgpu] >> FILE   one fresh browser, one JSON line
# Needs /usr/bin/chromium (LINKLAB_CHROMIUM elsewhere), node and npm, python3; ROOT set and the
# current directory the repository root (scripts/env.sh does both).
FF_DIR="$ROOT/scripts/bench/first-frame"
FF_CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/linklab-bench/first-frame"
FF_E2E_MODULES="$ROOT/tests/e2e/node_modules"
FF_SERVERS=()
mkdir -p "$FF_CACHE"

ff_stop_servers() {
  local pid
  for pid in "${FF_SERVERS[@]}"; do kill "$pid" 2>/dev/null || true; done
}
trap ff_stop_servers EXIT

[ -x "${LINKLAB_CHROMIUM:-/usr/bin/chromium}" ] || {
  echo "first-frame: ${LINKLAB_CHROMIUM:-/usr/bin/chromium} not found (Debian's chromium: apt-get install chromium)" >&2
  exit 1
}

ff_npm() {
  local spec name version have missing=()
  for spec in "$@"; do
    name="${spec%@*}" version="${spec##*@}"
    have="$(node -p "require('$FF_CACHE/node_modules/$name/package.json').version" 2>/dev/null || true)"
    [ "$have" = "$version" ] || missing+=("$spec")
  done
  [ "${#missing[@]}" = 0 ] && return
  echo "first-frame: npm install ${missing[*]} into $FF_CACHE" >&2
  [ -f "$FF_CACHE/package.json" ] ||
    printf '{\n  "name": "linklab-bench-first-frame",\n  "private": true\n}\n' >"$FF_CACHE/package.json"
  (cd "$FF_CACHE" && npm install --save-exact --no-audit --no-fund --loglevel=error "${missing[@]}" >/dev/null)
}

# tests/e2e's playwright-core (scripts/setup.sh test installs it), else the same version here.
ff_playwright() {
  if [ ! -f "$FF_E2E_MODULES/playwright-core/package.json" ]; then
    ff_npm "playwright-core@$(node -p "require('$ROOT/tests/e2e/package.json').devDependencies['playwright-core']")"
  fi
  export NODE_PATH="$FF_E2E_MODULES:$FF_CACHE/node_modules"
}

ff_serve() {
  local dir="$1" log
  log="$(mktemp "$FF_CACHE/serve.XXXXXX")"
  node "$ROOT/tests/e2e/serve.mjs" --dir "$dir" --host 127.0.0.1 --port 0 --quiet >"$log" 2>&1 &
  FF_SERVERS+=($!)
  for _ in $(seq 100); do
    if grep -q '^LISTENING ' "$log"; then
      printf -v "$2" '%s' "$(sed -n 's/^LISTENING //p' "$log" | head -n1)"
      rm -f "$log"
      return
    fi
    sleep 0.1
  done
  cat "$log" >&2
  echo "first-frame: the server for $dir did not start" >&2
  exit 1
}

ff_measure() {
  node "$FF_DIR/measure.js" "$@"
}

# ff_args NAME DEFAULT_ROUNDS CALLER_PWD DIST [ROUNDS]: sets `dist` (absolute; DIST is relative to
# CALLER_PWD, where the script was started) and `rounds`, or prints the usage and exits 2.
ff_args() {
  local name=$1 default=$2 from=$3
  shift 3
  local usage="usage: bash scripts/bench/$name.sh DIST [ROUNDS]"
  [ $# -ge 1 ] && [ $# -le 2 ] || { echo "$usage" >&2; exit 2; }
  rounds="${2:-$default}"
  case "$rounds" in '' | *[!0-9]* | 0) echo "$usage" >&2; exit 2 ;; esac
  dist="$1"
  case "$dist" in /*) ;; *) dist="$from/$dist" ;; esac
  [ -f "$dist/index.html" ] || { echo "$name: $dist/index.html not found (build the site: bash scripts/serve.sh)" >&2; exit 1; }
  dist="$(cd "$dist" && pwd)"
}

# Sourced by setup.sh, serve.sh and test.sh: works from the repository root, with the tools on
# PATH — npm's wasm-opt 132 (tests/e2e/node_modules/.bin) first, Debian's binaryen 108 breaks the
# build — then cargo's bin; and Trunk never downloads tools nor checks for updates.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
E2E_DIR="tests/e2e"
CARGO_BIN="${CARGO_HOME:-$HOME/.cargo}/bin"
case ":$PATH:" in
  *":$ROOT/$E2E_DIR/node_modules/.bin:$CARGO_BIN:"*) ;;
  *) export PATH="$ROOT/$E2E_DIR/node_modules/.bin:$CARGO_BIN:$PATH" ;;
esac
export TRUNK_OFFLINE=true
# The site's builds (scripts/trunk.sh) and the JavaScript API's (scripts/build-js.sh) have a
# target directory of their own, so that they can compile while the tests' builds run
# (scripts/test.sh) without waiting on the other's lock.
SITE_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}/site"

# Builds the site into dist/ through scripts/trunk.sh: `build_site` (or `build_site release`)
# with `trunk build --release` (the `web` profile: small, what the tests check and a deploy
# serves), `build_site serve` with `trunk build` (the `serve` profile: quick to compile, for a
# first serve). Not rebuilt when dist/ holds that kind of build, made after every source it is
# made from last changed: a second serve (or test run) with nothing changed skips the three
# builds' wasm-bindgen, wasm-opt and minify passes (some 35 s).
SITE_STAMP="$SITE_TARGET_DIR/linklab-site.stamp"

# site_current KIND: whether dist/ holds the KIND build (release or serve), made after every
# source it is made from last changed.
site_current() {
  [ -f "$SITE_STAMP" ] && [ "$(cat "$SITE_STAMP")" = "$1" ] && [ -f dist/index.html ] && [ -z "$(find crates \
    www index.html Trunk.toml Cargo.toml Cargo.lock .cargo scripts/trunk.sh scripts/postbuild.py \
    -newer "$SITE_STAMP" -print -quit)" ]
}

build_site() {
  local kind="${1:-release}" stamp="$SITE_STAMP"
  if site_current "$kind"; then
    echo "site: dist/ holds the $kind build, made after its sources last changed: not rebuilt"
    return
  fi
  rm -f "$stamp"
  mkdir -p "$(dirname "$stamp")"
  if [ "$kind" = release ]; then
    bash scripts/trunk.sh build --release
  else
    bash scripts/trunk.sh build
  fi
  echo "$kind" >"$stamp"
}

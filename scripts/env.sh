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

#!/usr/bin/env bash
# Two builds of the site side by side in one run: the e2e specs that measure (slider → frame and
# slider → matrices on the 7-DOF preset, the drag-IK step, the first frame) against build A and
# build B in turn, ROUNDS times each, interleaved so that the machine's load falls on both; then
# each figure's median over the rounds for A and for B, and B / A.
#
#   bash scripts/bench/e2e-side-by-side.sh DIST_A DIST_B [ROUNDS]
#
# e.g. a build of the commit before a change against one of the change: check out the earlier
# commit in a worktree, build its site there (scripts/trunk.sh build --release), and pass both
# dist/ folders. About 2 minutes a round on 2 cores. Needs tests/e2e's npm packages and
# Debian's chromium (scripts/setup.sh test).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
A="$(cd "${1:?usage: e2e-side-by-side.sh DIST_A DIST_B [ROUNDS]}" && pwd)"
B="$(cd "${2:?usage: e2e-side-by-side.sh DIST_A DIST_B [ROUNDS]}" && pwd)"
ROUNDS="${3:-3}"
SPECS=(tests/e2e/latency.spec.mjs tests/e2e/motion.spec.mjs tests/e2e/viewport.spec.mjs)
OUT="$(mktemp -d "${TMPDIR:-/tmp}/linklab-side-by-side.XXXXXX")"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$OUT"' EXIT

cd "$ROOT"
serve() { # serve DIR LABEL: starts a server, prints its URL
  node tests/e2e/serve.mjs --dir "$1" --port 0 --host 127.0.0.1 >"$OUT/serve-$2.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 100); do
    url="$(sed -n 's/^LISTENING //p' "$OUT/serve-$2.log")"
    [ -n "$url" ] && { echo "$url"; return; }
    sleep 0.1
  done
  echo "the server for $1 did not start" >&2
  exit 1
}
URL_A="$(serve "$A" a)"
URL_B="$(serve "$B" b)"
for ((r = 1; r <= ROUNDS; r++)); do
  for side in a b; do
    url="$URL_A"
    [ "$side" = b ] && url="$URL_B"
    echo "round $r, build ${side^^} ($url)" >&2
    LINKLAB_URL="$url" node --test --test-concurrency=1 "${SPECS[@]}" 2>&1 |
      sed -n 's/.*# METRIC /METRIC /p' >>"$OUT/metrics-$side.txt" || true
  done
done
python3 - "$OUT/metrics-a.txt" "$OUT/metrics-b.txt" "$A" "$B" <<'PY'
import re, statistics, sys
def read(path):
    by = {}
    for line in open(path):
        parts = line.split()
        name, fields = parts[1], dict(p.split("=", 1) for p in parts[2:] if "=" in p)
        key = name + "".join(f" {k}={fields[k]}" for k in ("backend", "mode", "preset") if k in fields)
        for k, v in fields.items():
            if re.fullmatch(r"-?[\d.]+", v) and k in ("median", "p90", "total_median", "total_p90", "busy_median", "ms"):
                by.setdefault((key, k), []).append(float(v))
    return by
a, b = read(sys.argv[1]), read(sys.argv[2])
print(f"A = {sys.argv[3]}\nB = {sys.argv[4]}\n(medians over the rounds, ms)")
print(f"{'figure':64} {'A':>8} {'B':>8} {'B/A':>6}")
for key in sorted(set(a) & set(b)):
    ma, mb = statistics.median(a[key]), statistics.median(b[key])
    print(f"{key[0] + ' ' + key[1]:64} {ma:8.2f} {mb:8.2f} {mb / ma if ma else float('nan'):6.2f}")
PY

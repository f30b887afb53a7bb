#!/usr/bin/env bash
# IK time on a general-form arm against its DH twin, side by side in one run (issue: imported
# arms are first-class): `linklab bench`'s TRAC-IK protocol (10,000 seeded targets, solved from
# the middle of the limits) on
#   - the UR5 preset (standard DH),
#   - the same arm in the general link form (`linklab convert general`),
#   - the UR5 URDF of the corpus imported (`linklab urdf import`, tests/fixtures/urdf-corpus),
# interleaved for ROUNDS rounds (default 3); prints each run and the medians with the ratios.
#
#   bash scripts/bench/ik-general-vs-dh.sh [ROUNDS]
set -euo pipefail
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
ROUNDS="${1:-3}"
cargo build --quiet --release -p linklab-cli
LINKLAB="${CARGO_TARGET_DIR:-$ROOT/target}/release/linklab"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
"$LINKLAB" convert general --robot preset:ur5 >"$WORK/ur5-general.json"
"$LINKLAB" urdf import tests/fixtures/urdf-corpus/ur5.urdf --tip tool0 >"$WORK/ur5-urdf.json" 2>/dev/null
for round in $(seq 1 "$ROUNDS"); do
  for arm in preset:ur5 "$WORK/ur5-general.json" "$WORK/ur5-urdf.json"; do
    label="$(basename "$arm" .json)"
    "$LINKLAB" bench --robot "$arm" --json | grep '"op":"ik"' |
      sed "s/^/{\"arm\":\"$label\",\"round\":$round,\"line\":/; s/\$/}/"
  done
done | tee "$WORK/runs.jsonl"
python3 - "$WORK/runs.jsonl" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
by = {}
for r in runs:
    by.setdefault(r["arm"], []).append(r["line"])
med = {a: (statistics.median(x["ns_median"] for x in v), statistics.median(x["ns_mean"] for x in v),
           min(x["success_rate"] for x in v)) for a, v in by.items()}
dh = med["preset:ur5"]
for a, (m, mean, ok) in med.items():
    print(f"{a:<14} IK median {m/1e3:7.2f} µs  mean {mean/1e3:7.2f} µs  success {100*ok:.2f} %  "
          f"median / DH {m/dh[0]:.2f}×  mean / DH {mean/dh[1]:.2f}×")
PY

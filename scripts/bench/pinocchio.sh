#!/usr/bin/env bash
# LinkLab's core against Pinocchio (C++), side by side on this machine: FK, FK + Jacobian, RNE,
# the inertia matrix M (Pinocchio's CRBA) and, Pinocchio only, ABA, on the UR5, the Puma 560 and
# the Panda of the Robotics Toolbox reference data (tests/fixtures/rtb-cases.json, which the
# presets are copied from). Pinocchio is timed by scripts/bench/pinocchio/pin_bench.cpp with
# `linklab bench`'s own protocol (the same pool of 256 configurations, batches of over 1 ms, 41
# batches, median and minimum per call); the two run back to back, alternating, for ROUNDS rounds
# (default 3). Prints a table per operation and arm: LinkLab's and Pinocchio's minimum and median
# (the minimum over the rounds of each run's minimum, the median of each run's median) and
# LinkLab / Pinocchio for both. Only ratios from one run mean anything: the machine's load
# changes absolute times from one run to the next.
#
#   bash scripts/bench/pinocchio.sh [ROUNDS]
#
# Steps, and what each took on the project's 2-core machine (2026-12-22):
#   1. LinkLab: ${LINKLAB_BIN:-target/release/linklab}; only where it is missing,
#      `cargo build --release -p linklab-cli` (some minutes from nothing). A binary older than
#      the core's sources is used as it is, with a warning;
#   2. once: a Python venv in ${XDG_CACHE_HOME:-~/.cache}/linklab-bench/pinocchio/venv with PyPI's
#      `pin` wheel (Pinocchio 4.1.0: its C++ headers and libraries, Boost and the rest it needs)
#      and `cmeel-eigen` (Eigen's headers, which `pin` does not bring): pip only, 500 MB, 15 s;
#   3. when the source, the reference data, the compiler, the flags or the CPU change: the C++
#      benchmark, g++ -O3 -march=native, every Pinocchio algorithm compiled here: 2.5 min;
#   4. the rounds: 3 s each (`linklab bench` also times planning, simulation and IK, not shown).
# The raw JSON lines of every run are kept in the cache folder; the path is printed at the end.
set -euo pipefail
# A relative LINKLAB_BIN is the caller's: env.sh moves to the repository root.
case "${LINKLAB_BIN:-/}" in /*) ;; *) LINKLAB_BIN="$PWD/$LINKLAB_BIN" ;; esac
# shellcheck source=scripts/env.sh
. "$(dirname "${BASH_SOURCE[0]}")/../env.sh"
ROUNDS="${1:-3}"
case "$ROUNDS" in '' | *[!0-9]* | 0) echo "usage: bash scripts/bench/pinocchio.sh [ROUNDS]" >&2; exit 2 ;; esac
HERE="$ROOT/scripts/bench/pinocchio"
CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/linklab-bench/pinocchio"
VENV="$CACHE/venv"
BUILD="$CACHE/build"
CASES="$ROOT/tests/fixtures/rtb-cases.json"
# reference-data name = LinkLab preset key
ARMS=(UR5=ur5 Puma560=puma560 Panda=panda)
# Pinocchio as in the reference data's "software" record; cmeel-eigen for Eigen's headers.
PIP_PACKAGES=(pin==4.1.0 cmeel-eigen==3.4.1)
mkdir -p "$CACHE" "$BUILD"

# 1. LinkLab.
if [ -n "${LINKLAB_BIN:-}" ]; then
  LINKLAB="$LINKLAB_BIN"
  [ -x "$LINKLAB" ] || { echo "pinocchio: LINKLAB_BIN=$LINKLAB is not an executable" >&2; exit 1; }
else
  LINKLAB="${CARGO_TARGET_DIR:-$ROOT/target}/release/linklab"
  if [ ! -x "$LINKLAB" ]; then
    echo "pinocchio: $LINKLAB is missing: cargo build --release -p linklab-cli" >&2
    cargo build --quiet --release -p linklab-cli
  elif [ -n "$(find crates/kin crates/cli Cargo.lock -newer "$LINKLAB" -print -quit)" ]; then
    echo "pinocchio: warning: $LINKLAB is older than the core's sources (cargo build --release -p linklab-cli)" >&2
  fi
fi

# 2. The venv.
venv_ready() {
  [ -x "$VENV/bin/python" ] && [ "$(cat "$VENV/.linklab-packages" 2>/dev/null)" = "${PIP_PACKAGES[*]}" ] &&
    "$VENV/bin/python" - <<'EOF' 2>/dev/null
import os, site
prefix = os.path.join(site.getsitepackages()[0], "cmeel.prefix")
for f in ("include/pinocchio/config.hpp", "include/eigen3/Eigen/Core", "include/boost/version.hpp"):
    assert os.path.exists(os.path.join(prefix, f)), f
EOF
}
if ! venv_ready; then
  echo "pinocchio: installing ${PIP_PACKAGES[*]} from PyPI into $VENV (under a minute; 500 MB)" >&2
  rm -rf "$VENV"
  python3 -m venv "$VENV" || { echo "pinocchio: python3 -m venv failed (Debian: apt-get install python3-venv)" >&2; exit 1; }
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --only-binary=:all: "${PIP_PACKAGES[@]}"
  printf '%s\n' "${PIP_PACKAGES[*]}" >"$VENV/.linklab-packages"
  venv_ready || { echo "pinocchio: $VENV lacks Pinocchio's, Eigen's or Boost's headers after the install" >&2; exit 1; }
fi
PREFIX="$("$VENV/bin/python" -c 'import os, site; print(os.path.join(site.getsitepackages()[0], "cmeel.prefix"))')"

# 3. The C++ benchmark.
python3 "$HERE/gen_robots.py" "$CASES" "$BUILD/robots.hpp.new" "${ARMS[@]}"
if cmp -s "$BUILD/robots.hpp.new" "$BUILD/robots.hpp"; then rm "$BUILD/robots.hpp.new"; else mv "$BUILD/robots.hpp.new" "$BUILD/robots.hpp"; fi
CXXFLAGS="${CXXFLAGS:--O3 -march=native -DNDEBUG}"
# What Pinocchio's CMake target pinocchio::pinocchio_default asks of the code that includes it
# (cmeel.prefix/lib/cmake/pinocchio). No PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: every algorithm
# is compiled here from the headers, for this CPU, and none comes from the wheel's libraries.
DEFINES="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
BIN="$BUILD/pin_bench"
# shellcheck disable=SC2206 # the flags are words
compile=(g++ -std=c++17 $CXXFLAGS $DEFINES -Wno-stringop-overread -Wno-array-bounds -I"$BUILD"
  -isystem "$PREFIX/include" -isystem "$PREFIX/include/eigen3" "$HERE/pin_bench.cpp" -o "$BIN.new")
# -march=native code is this CPU's: the stamp holds everything the binary depends on.
stamp="$(cat "$HERE/pin_bench.cpp" "$BUILD/robots.hpp" | md5sum | cut -c1-16) | $(g++ --version | head -n1) | ${PIP_PACKAGES[*]} | ${compile[*]} | $(grep -m1 'model name' /proc/cpuinfo) | $(grep -m1 '^flags' /proc/cpuinfo | md5sum | cut -c1-16)"
if [ ! -x "$BIN" ] || [ "$(cat "$BIN.stamp" 2>/dev/null)" != "$stamp" ]; then
  echo "pinocchio: compiling $BIN (g++ $CXXFLAGS; some 2.5 min)" >&2
  "${compile[@]}"
  mv "$BIN.new" "$BIN"
  printf '%s\n' "$stamp" >"$BIN.stamp"
fi

# 4. The rounds, LinkLab and Pinocchio taking turns to go first.
RUNS="$CACHE/runs-$(date -u +%Y%m%dT%H%M%SZ).jsonl"
linklab_run() {
  local arm key
  for arm in "${ARMS[@]}"; do
    key="${arm#*=}"
    "$LINKLAB" bench --robot "preset:$key" --json |
      sed "s/^/{\"side\":\"linklab\",\"round\":$1,\"preset\":\"$key\",\"line\":/; s/\$/}/"
  done
}
pinocchio_run() {
  # pin_bench checks its models against the reference data first, and stops where they differ.
  "$BIN" >"$CACHE/pin_bench.out" || { cat "$CACHE/pin_bench.out" >&2; exit 1; }
  sed "s/^/{\"side\":\"pinocchio\",\"round\":$1,\"line\":/; s/\$/}/" "$CACHE/pin_bench.out"
}
{
  printf '{"host":{"cpu":"%s","nproc":%s,"loadavg_before":"%s","linklab":"%s"}}\n' \
    "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')" "$(nproc)" \
    "$(cut -d' ' -f1-3 /proc/loadavg)" "$(git describe --always --dirty 2>/dev/null || echo unknown)"
  for round in $(seq 1 "$ROUNDS"); do
    echo "pinocchio: round $round of $ROUNDS" >&2
    if [ $((round % 2)) = 1 ]; then linklab_run "$round"; pinocchio_run "$round"
    else pinocchio_run "$round"; linklab_run "$round"; fi
  done
  printf '{"host":{"loadavg_after":"%s"}}\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
} >"$RUNS"

python3 - "$RUNS" "${ARMS[@]}" <<'EOF'
import json, statistics, sys
runs, arms = sys.argv[1], [a.split("=", 1)[1] for a in sys.argv[2:]]
# (side, preset, op) -> [(min, median)] over the rounds
times, checks, host, meta = {}, {}, {}, {}
for raw in open(runs):
    r = json.loads(raw)
    if "host" in r:
        host.update(r["host"])
        continue
    line = r["line"]
    if r["side"] == "linklab":
        times.setdefault(("linklab", r["preset"], line["op"]), []).append((line["ns_min"], line["ns_median"]))
    elif "meta" in line:
        meta = line["meta"]
    elif "check" in line:
        checks.setdefault(line["check"], {}).update({k: v for k, v in line.items() if k != "check"})
    else:
        times.setdefault(("pinocchio", line["robot"], line["op"]), []).append((line["ns_min"], line["ns_median"]))
print(f"LinkLab {host.get('linklab')} against Pinocchio {meta.get('pinocchio')} (Eigen {meta.get('eigen')}, "
      f"g++ -O3 -march=native), {host.get('cpu')}, {host.get('nproc')} cores; "
      f"load {host.get('loadavg_before')} before, {host.get('loadavg_after')} after")
err = lambda x: f"{x:.0e}" if isinstance(x, float) else str(x)
for arm in arms:
    c = checks.get(arm, {})
    print(f"  Pinocchio's {arm} against the reference data ({c.get('cases')} cases of each), largest relative error: "
          f"FK {err(c.get('fk'))}, Jacobian {err(c.get('jacob0'))}, RNE {err(c.get('rne'))}, M {err(c.get('inertia'))}, "
          f"ABA {err(c.get('aba'))}")
def summary(key):
    v = times.get(key)
    return (min(x[0] for x in v), statistics.median(x[1] for x in v)) if v else None
ops = [("fk", "FK"), ("fk_jacobian", "FK + Jacobian"), ("rne", "RNE"), ("inertia", "M (CRBA)"), ("aba", "ABA")]
print()
print(f"{'op':<14} {'robot':<8} {'LinkLab min':>11} {'median':>8} {'Pinocchio min':>13} {'median':>8}"
      f"   {'LinkLab / Pinocchio, min':>24} {'median':>7}")
fmt = lambda x: f"{x:.1f}" if x is not None else "—"
for op, label in ops:
    for arm in arms:
        ll, pin = summary(("linklab", arm, op)), summary(("pinocchio", arm, op))
        if not ll and not pin:
            continue
        ratio = lambda i: f"{ll[i] / pin[i]:.2f}" if ll and pin else "—"
        print(f"{label:<14} {arm:<8} {fmt(ll and ll[0]):>11} {fmt(ll and ll[1]):>8} {fmt(pin and pin[0]):>13} "
              f"{fmt(pin and pin[1]):>8}   {ratio(0):>24} {ratio(1):>7}")
notes = {}
for raw in open(runs):
    line = json.loads(raw).get("line", {})
    if line.get("note"):
        notes[(line["robot"], line["op"])] = line["note"]
for (arm, op), note in sorted(notes.items()):
    print(f"note: Pinocchio's {op} on the {arm}: {note}")
rounds = max(len(v) for v in times.values())
print(f"ns per call; {rounds} rounds; min: the lowest batch of all rounds, median: the median of the rounds' medians.")
print("LinkLab's RNE includes friction, and Pinocchio's here too (added to rnea's torques); LinkLab times no ABA.")
EOF
echo "pinocchio: raw JSON lines in $RUNS"

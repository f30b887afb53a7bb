#!/usr/bin/env python3
"""Writes robots.hpp for pin_bench.cpp: the DH tables, inertias, motor and friction parameters
and a few reference cases of some arms of the Robotics Toolbox reference data
(tests/fixtures/rtb-cases.json, the same data LinkLab's presets are copied from).

usage: gen_robots.py CASES_JSON OUT_HPP NAME=KEY [NAME=KEY ...]
  NAME: the robot's name in the reference data (UR5, Puma560, Panda, ...);
  KEY:  the LinkLab preset it is (`linklab bench --robot preset:KEY`), the name the benchmark prints.

Standard library only; doubles are written with repr(), which round-trips exactly.
"""
import json
import sys

MAXN = 7  # the longest arm the header's fixed-size arrays hold
CASES = 3  # reference cases of each kind checked against Pinocchio before timing


def num(x):
    return repr(float(x))


def arr(xs, size=None):
    xs = [float(x) for x in xs]
    if size is not None:
        if len(xs) > size:
            sys.exit(f"gen_robots.py: {len(xs)} values do not fit in {size}")
        xs += [0.0] * (size - len(xs))
    return "{" + ", ".join(num(x) for x in xs) + "}"


def rows(m):
    return [x for row in m for x in row]


def robot_source(r, key):
    name, n = r["name"], r["n"]
    if n > MAXN:
        sys.exit(f"gen_robots.py: {name} has {n} joints, at most {MAXN} fit")
    eye = [[float(i == j) for j in range(4)] for i in range(4)]
    lo, hi = r["qlim_effective"]
    links = []
    for i, L in enumerate(r["links"]):
        if L.get("flip"):
            sys.exit(f"gen_robots.py: {name}: flipped joints are not supported")
        if L["type"] not in ("R", "P"):
            sys.exit(f"gen_robots.py: {name}: joint type {L['type']!r}")
        tc = L["Tc"] if isinstance(L["Tc"], list) else [L["Tc"], -L["Tc"]]
        links.append(
            "  {%s}" % ", ".join([
                num(L["a"]), num(L["alpha"]), num(L["d"]), num(L["theta"]), num(L["offset"]),
                "'%s'" % L["type"], num(lo[i]), num(hi[i]), num(L["m"]), arr(L["r"]), arr(rows(L["I"])),
                num(L["Jm"]), num(L["G"]), num(L["B"]), num(tc[0]), num(tc[1]),
            ])
        )
    fk = ["  {%s, %s, %s}" % (arr(c["q"], MAXN), arr(rows(c["T"])), arr(rows(c["jacob0"]), 6 * MAXN))
          for c in r["fk_cases"][:CASES]]
    dyn = ["  {%s}" % ", ".join([arr(c["q"], MAXN), arr(c["qd"], MAXN), arr(c["qdd"], MAXN),
                                arr(c["tau"], MAXN), arr(c["tau_nofriction"], MAXN), arr(rows(c["M"]), MAXN * MAXN)])
           for c in r["dyn_cases"][:CASES]]
    body = (f"static const Link {key}_links[] = {{\n" + ",\n".join(links) + "\n};\n"
            f"static const FkCase {key}_fk[] = {{\n" + ",\n".join(fk) + "\n};\n"
            f"static const DynCase {key}_dyn[] = {{\n" + ",\n".join(dyn) + "\n};\n")
    entry = '  {"%s", "%s", %d, %s, %s, %s, %s, %s_links, %d, %s_fk, %d, %s_dyn}' % (
        key, name, n, "true" if r["convention"] == "modified" else "false",
        arr(rows(r["base"] or eye)), arr(rows(r["tool"] or eye)), arr(r["gravity"]),
        key, len(fk), key, len(dyn), key)
    return body, entry


def main():
    if len(sys.argv) < 4 or any("=" not in a for a in sys.argv[3:]):
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    with open(src) as f:
        ref = json.load(f)
    by_name = {r["name"]: r for r in ref["robots"]}
    bodies, entries = [], []
    for pair in sys.argv[3:]:
        name, key = pair.split("=", 1)
        if name not in by_name:
            sys.exit(f"gen_robots.py: no robot {name!r} in {src} (it has {', '.join(by_name)})")
        body, entry = robot_source(by_name[name], key)
        bodies.append(body)
        entries.append(entry)
    text = f"""// Written by scripts/bench/pinocchio/gen_robots.py from {src.split('/')[-1]}; do not edit.
#pragma once
#define MAXN {MAXN}
// One DH link as in the reference data: a, alpha, d, theta, offset; joint type 'R' or 'P'; limits;
// mass, centre of mass r and inertia I about it (3x3 row-major), both in the link frame {{i}};
// motor inertia Jm, gear ratio G, viscous friction B, Coulomb friction Tc+ and Tc-.
struct Link {{ double a, alpha, d, theta, offset; char type; double qlo, qhi, m; double r[3]; double I[9];
  double Jm, G, B, tc_pos, tc_neg; }};
struct FkCase {{ double q[MAXN]; double T[16]; double J0[6 * MAXN]; }};  // J0: 6 x n row-major (jacob0)
struct DynCase {{ double q[MAXN], qd[MAXN], qdd[MAXN], tau[MAXN], tau_nofriction[MAXN]; double M[MAXN * MAXN]; }};
struct Robot {{ const char* key; const char* name; int n; bool modified; double base[16]; double tool[16];
  double gravity[3]; const Link* links; int nfk; const FkCase* fk; int ndyn; const DynCase* dyn; }};
"""
    text += "\n".join(bodies)
    text += "static const Robot ROBOTS[] = {\n" + ",\n".join(entries) + "\n};\n"
    text += f"static const int NROBOTS = {len(entries)};\n"
    with open(out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()

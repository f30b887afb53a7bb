#!/usr/bin/env python3
"""Writes crates/kin/presets/*.json (LinkLab design files, version 1).

Six presets are copied from the Robotics Toolbox reference data (tests/fixtures/rtb-cases.json:
roboticstoolbox-python 1.5.0 DH models, with their dynamics); three are written from published
tables. Run from the repository root: python3 scripts/gen_presets.py
"""
import json
import math
import os

deg = math.pi / 180
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
out_dir = os.path.join(root, "crates", "kin", "presets")
ref = json.load(open(os.path.join(root, "tests", "fixtures", "rtb-cases.json")))

PALETTE = ["#e07a5f", "#3d85c6", "#81b29a", "#f2cc8f", "#9b72cf", "#5fb0b7", "#e6a23c"]


def link(name, joint="revolute", a=0.0, alpha=0.0, d=0.0, theta=0.0, offset=0.0, qlim=None,
         mass=0.0, com=(0, 0, 0), inertia=None, jm=0.0, g=1.0, b=0.0, tc=(0.0, 0.0), home=None):
    if qlim is None:
        qlim = [-math.pi, math.pi] if joint == "revolute" else [-1.0, 1.0]
    out = {"name": name, "joint": joint, "a": a, "alpha": alpha, "d": d, "theta": theta,
           "offset": offset, "qlim": list(qlim), "mass": mass, "com": list(com),
           "inertia": inertia or [[0.0] * 3 for _ in range(3)], "motor_inertia": jm,
           "gear_ratio": g, "viscous": b, "coulomb": list(tc)}
    if home is not None:
        out["home"] = home
    return out


def design(name, links, convention="standard", tool=None, base=None):
    for i, l in enumerate(links):
        l["color"] = PALETTE[i % len(PALETTE)]
    return {"format": "linklab.robot", "version": 1, "name": name, "convention": convention,
            "gravity": [0.0, 0.0, -9.81], "base": base, "tool": tool, "links": links}


def from_reference(rtb_name, display_name, home=None):
    rb = next(r for r in ref["robots"] if r["name"] == rtb_name)
    lo, hi = rb["qlim_effective"]
    links = []
    for i, l in enumerate(rb["links"]):
        joint = "revolute" if l["type"] == "R" else "prismatic"
        links.append(link(f"L{i + 1}", joint, l["a"], l["alpha"], l["d"], l["theta"], l["offset"],
                          [lo[i], hi[i]], l["m"], l["r"], l["I"], l["Jm"], l["G"], l["B"], l["Tc"],
                          home=None if home is None else home[i]))
    return design(display_name, links, rb["convention"], rb["tool"], rb["base"])


presets = {
    # Home: the Toolbox's nominal pose qn = (0, π/4, π, 0, π/4, 0), with q3 = -π (the same
    # angle, inside the joint's limits of -225°..45°): a first visit greets no singularity.
    "puma560": from_reference("Puma560", "Puma 560", home=[0.0, math.pi / 4, -math.pi, 0.0, math.pi / 4, 0.0]),
    "stanford": from_reference("Stanford", "Stanford arm"),
    "ur5": from_reference("UR5", "UR5"),
    # Home: the Toolbox's ready pose qr.
    "panda": from_reference("Panda", "Franka Panda", home=[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, math.pi / 4]),
    "scara": from_reference("Cobra600", "SCARA (Adept Cobra 600)"),
    "planar3": from_reference("Planar3", "Planar 3R"),
}

# ABB IRB 140: the Toolbox's DH table and ARTE's link masses/inertias (COMs in mm → m; the
# Toolbox scales link 2's COM by 1e3 and leaves link 3's unscaled, both typos).
irb_i = [
    [512052539.74, 1361335.88, 51305020.72, 1361335.88, 464074688.59, 70335556.04, 51305020.72, 70335556.04, 462745526.12],
    [94817914.40, -3859712.77, 37932017.01, -3859712.77, 328604163.24, -1088970.86, 37932017.01, -1088970.86, 277463004.88],
    [500060915.95, -1863252.17, 934875.78, -1863252.17, 75152670.69, -15204130.09, 934875.78, -15204130.09, 515424754.34],
]
def m3(v):
    return [[v[0] * 1e-9, v[1] * 1e-9, v[2] * 1e-9], [v[3] * 1e-9, v[4] * 1e-9, v[5] * 1e-9], [v[6] * 1e-9, v[7] * 1e-9, v[8] * 1e-9]]
presets["irb140"] = design("ABB IRB 140", [
    link("L1", a=0.070, alpha=-math.pi / 2, d=0.352, qlim=[-180 * deg, 180 * deg], mass=34.65536,
         com=[0.02787, 0.04312, -0.08903], inertia=m3(irb_i[0])),
    link("L2", a=0.360, alpha=0.0, qlim=[-100 * deg, 100 * deg], mass=15.99459,
         com=[0.19829, 0.00973, 0.09243], inertia=m3(irb_i[1])),
    link("L3", alpha=-math.pi / 2, qlim=[-220 * deg, 60 * deg], mass=20.86205,
         com=[-0.00456, -0.07996, -0.00586], inertia=m3(irb_i[2])),
    link("L4", alpha=math.pi / 2, d=0.380, qlim=[-200 * deg, 200 * deg]),
    link("L5", alpha=-math.pi / 2, qlim=[-120 * deg, 120 * deg]),
    link("L6", d=0.065, qlim=[-400 * deg, 400 * deg]),
])

# ABB IRB 6000 as tabulated in the original thesis: lengths 188 900 / 0 / 1175 / 1300 / 0 / 200 mm,
# α 90, −90, 0, 0, −90, 0°, θ5 offset −90°.
presets["irb6000"] = design("ABB IRB 6000 (thesis table)", [
    link("L1", a=0.188, d=0.900, alpha=90 * deg),
    link("L2", a=0.0, alpha=-90 * deg),
    link("L3", a=1.175, alpha=0.0),
    link("L4", a=1.300, alpha=0.0),
    link("L5", a=0.0, alpha=-90 * deg, offset=-90 * deg),
    link("L6", d=0.200, alpha=0.0),
])

# A 7-DOF redundant arm, KUKA LWR 4 geometry (standard DH), limits ±170/±120°.
lim = [170, 120, 170, 120, 170, 120, 170]
dd = [0.3105, 0.0, 0.4, 0.0, 0.39, 0.0, 0.078]
al = [math.pi / 2, -math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
presets["redundant7"] = design("7-DOF redundant arm (LWR-style)", [
    link(f"L{i + 1}", alpha=al[i], d=dd[i], qlim=[-lim[i] * deg, lim[i] * deg],
         mass=2.0 if i < 6 else 0.5, com=[0.0, 0.0, 0.0],
         inertia=[[0.02, 0, 0], [0, 0.02, 0], [0, 0, 0.01]])
    for i in range(7)
])

os.makedirs(out_dir, exist_ok=True)
for key, d in presets.items():
    with open(os.path.join(out_dir, f"{key}.json"), "w") as f:
        json.dump(d, f, indent=1)
        f.write("\n")
print("wrote", ", ".join(sorted(presets)))

#!/usr/bin/env python3
"""Checks `linklab urdf export` with Pinocchio's own URDF parser: for every preset (and the Puma
560 with a payload, with a base and a tool, and read as modified DH), the exported URDF is
loaded with `pinocchio.buildModelFromXML`, and the pose of its `tool` frame and its RNEA torques
at seeded random joint values, velocities and accelerations are compared with `linklab fk` and
`linklab rne`, to 1e-9. URDF carries no motor inertia and Pinocchio's RNEA no joint friction, so
the torques are compared on the design with its motor inertias and friction set to zero. Not
part of the test suite (it needs Pinocchio): run it from the repository root with a throwaway
venv that has `pip install pin`, and a release build of the CLI
(`cargo build --release -p linklab-cli`):
    /path/to/venv/bin/python scripts/check_urdf_export.py
"""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINKLAB = os.path.join(ROOT, "target", "release", "linklab")
PRESETS = os.path.join(ROOT, "crates", "kin", "presets")
TOL = 1e-9
CASES = 10


def linklab(*args, stdin=""):
    out = subprocess.run([LINKLAB, *args], input=stdin, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"linklab {' '.join(args)} failed: {out.stderr}")
    return out.stdout


def designs():
    """(label, design) for every preset and variants of the Puma 560."""
    for name in sorted(os.listdir(PRESETS)):
        with open(os.path.join(PRESETS, name)) as f:
            yield name[:-5], json.load(f)
    with open(os.path.join(PRESETS, "puma560.json")) as f:
        puma = json.load(f)
    yield "puma560 + payload", dict(puma, payload={"mass": 2.5, "com": [0.01, -0.02, 0.08],
        "inertia": [[0.01, 0.001, 0], [0.001, 0.02, 0], [0, 0, 0.015]]})
    yield "puma560 + base + tool", dict(puma,
        base=[[0, -1, 0, 0.1], [1, 0, 0, 0.2], [0, 0, 1, 0.3], [0, 0, 0, 1]],
        tool=[[1, 0, 0, 0], [0, 0, -1, 0.05], [0, 1, 0, 0.1], [0, 0, 0, 1]])
    yield "puma560 as modified DH", dict(puma, convention="modified")


def main():
    rng = np.random.default_rng(5)
    tmp = tempfile.mkdtemp(prefix="linklab-urdf-")
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    worst = 0.0
    for label, design in designs():
        rigid = json.loads(json.dumps(design))
        for link in rigid["links"]:
            link.update(motor_inertia=0.0, viscous=0.0, coulomb=[0.0, 0.0])
        path = os.path.join(tmp, "design.json")
        with open(path, "w") as f:
            json.dump(rigid, f)
        model = pin.buildModelFromXML(linklab("urdf", "export", "--robot", path))
        model.gravity.linear = np.array(design.get("gravity", [0, 0, -9.81]), dtype=float)
        data = model.createData()
        tool = model.getFrameId("tool")
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        lines, cases = [], []
        for _ in range(CASES):
            q = lo + (hi - lo) * rng.random(model.nq)
            qd, qdd = rng.normal(size=model.nv), rng.normal(size=model.nv)
            cases.append((q, qd, qdd))
            lines.append(json.dumps({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist()}))
        text = "\n".join(lines) + "\n"
        fk = [json.loads(l) for l in linklab("fk", "--robot", path, stdin=text).splitlines()]
        rne = [json.loads(l) for l in linklab("rne", "--robot", path, stdin=text).splitlines()]
        for (q, qd, qdd), f, t in zip(cases, fk, rne):
            pin.framesForwardKinematics(model, data, q)
            tau = np.array(t["tau"])
            errs = {
                "fk": np.abs(data.oMf[tool].homogeneous - np.array(f["T"])).max(),
                "rnea": np.abs(pin.rnea(model, data, q, qd, qdd) - tau).max() / max(1.0, np.abs(tau).max()),
            }
            for what, e in errs.items():
                worst = max(worst, e)
                if not e <= TOL:
                    sys.exit(f"{label}: {what} differs by {e:.3g} at q={q.tolist()}")
        print(f"{label:28s} fk, rnea: {CASES} cases within {TOL:g}")
    print(f"all designs agree; largest difference {worst:.3g} (rnea relative to max(1, |tau|))")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Checks `linklab export rtb` against the Robotics Toolbox for Python itself: for every preset
(and the presets with a payload, in modified DH, with a base and tool; every preset in the
general link form, an ERobot; and URDFs of example-robot-data imported, when that package is
installed), the exported script is run
with roboticstoolbox-python and its robot's fkine, jacob0 and rne (with joint friction) at seeded
random joint values, velocities and accelerations are compared with `linklab fk`, `jacobian` and
`rne` on the same design, to 1e-9. Not part of the test suite (it needs the Toolbox): run it
from the repository root with a throwaway venv that has `pip install roboticstoolbox-python==1.5.0`
and a release build of the CLI (`cargo build --release -p linklab-cli`):
    /path/to/venv/bin/python scripts/check_rtb_export.py
"""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINKLAB = os.path.join(ROOT, "target", "release", "linklab")
TOL = 1e-9
CASES = 10


def linklab(*args, stdin=""):
    out = subprocess.run([LINKLAB, *args], input=stdin, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"linklab {' '.join(args)} failed: {out.stderr}")
    return out.stdout


def designs():
    """(label, robot argument) for every preset, and variants of the Puma 560: with a payload,
    with a base and a tool transform, and read as modified DH."""
    keys = [line.split()[0] for line in linklab("presets").splitlines()]
    for key in keys:
        yield key, key
    with open(os.path.join(ROOT, "crates", "kin", "presets", "puma560.json")) as f:
        puma = json.load(f)
    variants = {
        "puma560 + payload": dict(puma, payload={"mass": 2.5, "com": [0.01, -0.02, 0.08],
            "inertia": [[0.01, 0.001, 0], [0.001, 0.02, 0], [0, 0, 0.015]]}),
        "puma560 + base + tool": dict(puma,
            base=[[0, -1, 0, 0.1], [1, 0, 0, 0.2], [0, 0, 1, 0.3], [0, 0, 0, 1]],
            tool=[[1, 0, 0, 0], [0, 0, -1, 0.05], [0, 1, 0, 0.1], [0, 0, 0, 1]]),
        "puma560 as modified DH": dict(puma, convention="modified"),
    }
    tmp = tempfile.mkdtemp(prefix="linklab-rtb-")
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    for label, design in variants.items():
        path = os.path.join(tmp, label.replace(" ", "_").replace("+", "") + ".json")
        with open(path, "w") as f:
            json.dump(design, f)
        yield label, path
    # The general link form (an ERobot): every preset converted, and real URDFs imported when
    # example-robot-data is installed in this Python.
    for key in keys:
        path = os.path.join(tmp, f"{key}-general.json")
        with open(path, "w") as f:
            f.write(linklab("convert", "general", "--robot", key))
        yield f"{key} (general)", path
    robots = next((os.path.join(p, "cmeel.prefix", "share", "example-robot-data", "robots")
                   for p in sys.path
                   if os.path.isdir(os.path.join(p, "cmeel.prefix", "share", "example-robot-data"))), None)
    for rel, tip in [("ur_description/urdf/ur5_robot.urdf", None), ("panda_description/urdf/panda.urdf", "panda_hand"),
                     ("xarm_description/urdf/xarm7.urdf", None)]:
        if robots is None:
            print(f"{rel}: skipped (pip install example-robot-data to check URDF imports)")
            continue
        path = os.path.join(tmp, os.path.basename(rel) + ".json")
        with open(path, "w") as f:
            f.write(linklab("urdf", "import", os.path.join(robots, rel), *(["--tip", tip] if tip else [])))
        yield f"{os.path.basename(rel)} (URDF)", path


def main():
    import roboticstoolbox as rtb  # noqa: F401 (the exported script imports it)

    rng = np.random.default_rng(7)
    worst = 0.0
    for label, robot in designs():
        arg = robot
        script = linklab("export", "rtb", "--robot", arg)
        scope = {}
        exec(compile(script, f"<{label}>", "exec"), scope)
        r = scope["robot"]
        n = r.n
        # The Toolbox refuses rne for a model without masses and motor inertias.
        dynamic = any(l.m != 0 or l.Jm != 0 for l in r.links)
        lo, hi = np.array(r.qlim[0]), np.array(r.qlim[1])
        lines, qs = [], []
        for _ in range(CASES):
            q = lo + (hi - lo) * rng.random(n)
            qd, qdd = rng.normal(size=n), rng.normal(size=n)
            qs.append((q, qd, qdd))
            lines.append(json.dumps({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist()}))
        text = "\n".join(lines) + "\n"
        fk = [json.loads(l) for l in linklab("fk", "--robot", arg, stdin=text).splitlines()]
        jac = [json.loads(l) for l in linklab("jacobian", "--robot", arg, stdin=text).splitlines()]
        rne = [json.loads(l) for l in linklab("rne", "--robot", arg, stdin=text).splitlines()]
        for (q, qd, qdd), f, j, t in zip(qs, fk, jac, rne):
            errs = {
                "fkine": np.abs(r.fkine(q).A - np.array(f["T"])).max(),
                "jacob0": np.abs(r.jacob0(q) - np.array(j["jacob0"])).max(),
            }
            if dynamic:
                errs["rne"] = np.abs(r.rne(q, qd, qdd) - np.array(t["tau"])).max() / max(
                    1.0, np.abs(np.array(t["tau"])).max())
            for what, e in errs.items():
                worst = max(worst, e)
                if not e <= TOL:
                    sys.exit(f"{label}: {what} differs by {e:.3g} at q={q.tolist()}")
        checked = "fkine, jacob0, rne" if dynamic else "fkine, jacob0 (no dynamics)"
        print(f"{label:28s} {checked}: {CASES} cases within {TOL:g}")
    print(f"all designs agree; largest difference {worst:.3g} (rne relative to max(1, |tau|))")


if __name__ == "__main__":
    main()

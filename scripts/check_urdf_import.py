#!/usr/bin/env python3
"""Checks `linklab urdf import` against Pinocchio on real robot files, not written by LinkLab:
URDFs of the example-robot-data package (UR5, UR10, Panda, xArm 7, Unitree Z1, Kinova, SO-100,
the Talos left arm). Each file is imported (`linklab urdf import FILE [--tip LINK]`) and loaded
with `pinocchio.buildModelFromUrdf`; joints off the imported chain are locked at zero
(`pinocchio.buildReducedModel`), as the import holds them. At seeded random joint values,
velocities and accelerations the pose of the tip link (`linklab fk`'s tool pose against
Pinocchio's frame) and the RNEA torques (`linklab rne`, with the file's joint friction set to
zero: Pinocchio's RNEA has none) must agree to 1e-9. Also prints the import time of each file.

Not part of the test suite (it needs Pinocchio and the robot files): run it from the
repository root with a throwaway venv that has `pip install pin example-robot-data`, and a
release build of the CLI (`cargo build --release -p linklab-cli`):
    /path/to/venv/bin/python scripts/check_urdf_import.py
"""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINKLAB = os.path.join(ROOT, "target", "release", "linklab")
TOL = 1e-9
CASES = 10
# (file under example-robot-data's robots/, the chain's tip link or None for the default)
ROBOTS = [
    ("ur_description/urdf/ur5_robot.urdf", None),
    ("ur_description/urdf/ur10_robot.urdf", None),
    ("panda_description/urdf/panda.urdf", "panda_hand"),
    ("xarm_description/urdf/xarm7.urdf", None),
    ("z1_description/urdf/z1.urdf", None),
    ("kinova_description/robots/kinova.urdf", None),
    ("so_arm_description/urdf/so100.urdf", None),
    ("talos_data/robots/talos_left_arm.urdf", None),
]


def robots_dir():
    for p in sys.path:
        d = os.path.join(p, "cmeel.prefix", "share", "example-robot-data", "robots")
        if os.path.isdir(d):
            return d
    sys.exit("example-robot-data is not installed in this Python (pip install example-robot-data)")


def linklab(*args, stdin=""):
    out = subprocess.run([LINKLAB, *args], input=stdin, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"linklab {' '.join(args)} failed: {out.stderr}")
    return out.stdout, out.stderr


def pin_q(model, q_by_name):
    """Pinocchio's configuration for joint values by name (cos, sin for a continuous joint)."""
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        v = q_by_name[model.names[jid]]
        if j.nq == 2:
            q[j.idx_q : j.idx_q + 2] = [np.cos(v), np.sin(v)]
        else:
            q[j.idx_q] = v
    return q


def main():
    base = robots_dir()
    rng = np.random.default_rng(7)
    tmp = tempfile.mkdtemp(prefix="linklab-urdf-import-")
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    worst = 0.0
    for rel, tip in ROBOTS:
        path = os.path.join(base, rel)
        args = ["urdf", "import", path] + (["--tip", tip] if tip else [])
        start = time.perf_counter()
        text, warnings = linklab(*args)
        ms = 1e3 * (time.perf_counter() - start)
        design = json.loads(text)
        for link in design["links"]:
            link.update(viscous=0.0, coulomb=[0.0, 0.0])
        names = [l["name"] for l in design["links"]]
        design_path = os.path.join(tmp, "design.json")
        with open(design_path, "w") as f:
            json.dump(design, f)

        full = pin.buildModelFromUrdf(path)
        lock = [jid for jid in range(1, full.njoints) if full.names[jid] not in names]
        model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
        data = model.createData()
        order = [model.names[jid] for jid in range(1, model.njoints)]
        if sorted(order) != sorted(names):
            sys.exit(f"{rel}: Pinocchio's joints {order} are not the design's {names}")
        # The tip: the chain's last link, the frame of the design's tool pose.
        chain = next(l for l in warnings.splitlines() if ": the chain " in l)
        tip_link = chain.split(": the chain ", 1)[1].rsplit(" (", 1)[0].split(" → ")[-1]
        frame = model.getFrameId(tip_link)
        lines, cases = [], []
        for _ in range(CASES):
            q = {n: rng.uniform(*l["qlim"]) for n, l in zip(names, design["links"])}
            qd = {n: rng.normal() for n in names}
            qdd = {n: rng.normal() for n in names}
            cases.append((q, qd, qdd))
            lines.append(json.dumps({k: [d[n] for n in names] for k, d in (("q", q), ("qd", qd), ("qdd", qdd))}))
        stdin = "\n".join(lines) + "\n"
        fk = [json.loads(l) for l in linklab("fk", "--robot", design_path, stdin=stdin)[0].splitlines()]
        rne = [json.loads(l) for l in linklab("rne", "--robot", design_path, stdin=stdin)[0].splitlines()]
        for (q, qd, qdd), f, t in zip(cases, fk, rne):
            qp = pin_q(model, q)
            v = np.array([qd[n] for n in order])
            a = np.array([qdd[n] for n in order])
            pin.framesForwardKinematics(model, data, qp)
            tau_pin = dict(zip(order, pin.rnea(model, data, qp, v, a)))
            tau = np.array(t["tau"])
            errs = {
                "fk": np.abs(data.oMf[frame].homogeneous - np.array(f["T"])).max(),
                "rnea": max(abs(tau_pin[n] - x) for n, x in zip(names, tau)) / max(1.0, np.abs(tau).max()),
            }
            for what, e in errs.items():
                worst = max(worst, e)
                if not e <= TOL:
                    sys.exit(f"{rel}: {what} differs by {e:.3g} at q={q}")
        held = sum(1 for w in warnings.splitlines() if "off the chain" in w)
        print(f"{rel:45s} {len(names)} joints ({held} held), {os.path.getsize(path):6d} B, "
              f"import + write {ms:6.1f} ms: fk, rnea {CASES} cases within {TOL:g}")
    print(f"all robots agree; largest difference {worst:.3g} (rnea relative to max(1, |tau|))")


if __name__ == "__main__":
    main()

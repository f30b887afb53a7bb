#!/usr/bin/env python3
"""Generate Pinocchio reference data for the real-URDF test corpus.

What it does
------------
For every arm listed in tests/fixtures/urdf-corpus/corpus.json this script

* parses the URDF with xml.etree to find the chain of joints from the root
  link to the arm's `tip` link (root -> tip order); that order defines q;
* loads the URDF with `pinocchio.buildModelFromUrdf` (fixed base: the root link
  is the world frame) and locks every moving joint that is NOT on the chain at
  zero with `pinocchio.buildReducedModel` (LinkLab holds off-chain joints at 0);
* checks that the reduced model has exactly the chain's moving joints, and
  drops arms whose chain holds a mimic, floating or planar joint, or which
  Pinocchio cannot load (reported on stdout, exit status 1 if any dropped);
* writes tests/fixtures/urdf-corpus/<name>.ref.json with
    {"name", "tip", "joints": [root->tip], "types": [...], "qlim": [[lo, hi]...],
     "gravity": [0, 0, -9.81],
     "fk":  100 x {"q", "t_root_tip": 4x4 row-major pose of tip in root frame},
     "rne": 10 x {"q", "qd", "qdd", "tau"}}   (tau = pinocchio.rnea, gravity
     (0, 0, -9.81), no friction, no armature / rotor inertia).
  q is uniform within the URDF limits (continuous joints: [-pi, pi]); qd and
  qdd are uniform in [-1, 1]; numpy default_rng seeded per arm (crc32 of the
  name), so reruns give identical files.  Continuous joints are nq=2
  (cos, sin) in Pinocchio; the script converts.

How to run (throwaway venv; NOT part of CI, the product never depends on it)
--------------------------------------------------------------------------
    python3 -m venv /tmp/pinvenv
    /tmp/pinvenv/bin/pip install pin numpy
    /tmp/pinvenv/bin/python scripts/gen_urdf_corpus_refs.py

Run it from the repository root (or pass the corpus folder as argument 1).
Generated with pin 4.1.0 (Pinocchio 3.x API).
"""
import json
import math
import os
import sys
import xml.etree.ElementTree as ET
import zlib

import numpy as np
import pinocchio as pin

MOVING = ("revolute", "continuous", "prismatic")
N_FK = 100
N_RNE = 10
GRAVITY = [0.0, 0.0, -9.81]


def urdf_chain(path, tip):
    """Return (root_link, [joint elements root->tip]) from the URDF XML."""
    root = ET.parse(path).getroot()
    joints = root.findall("joint")
    by_child = {j.find("child").get("link"): j for j in joints}
    links = {l.get("name") for l in root.findall("link")}
    if tip not in links:
        raise ValueError(f"tip link {tip!r} not in URDF")
    chain = []
    link = tip
    while link in by_child:
        j = by_child[link]
        chain.append(j)
        link = j.find("parent").get("link")
    chain.reverse()
    return link, chain, joints


def pinocchio_xml(path):
    """URDF text for Pinocchio, with joints renamed where a joint and a link share
    a name (e.g. SO-100's link and joint "gripper"): buildReducedModel turns locked
    joints into frames and then trips over the duplicate name.  Only the names
    change; the fixture file itself is untouched.  Returns (xml, rename map)."""
    tree = ET.parse(path)
    root = tree.getroot()
    links = {l.get("name") for l in root.findall("link")}
    rename = {}
    for j in root.findall("joint"):
        if j.get("name") in links:
            rename[j.get("name")] = j.get("name") + "__joint"
            j.set("name", rename[j.get("name")])
    for m in root.iter("mimic"):
        if m.get("joint") in rename:
            m.set("joint", rename[m.get("joint")])
    return ET.tostring(root, encoding="unicode"), rename


def joint_limits(j):
    t = j.get("type")
    if t == "continuous":
        return [-math.pi, math.pi]
    lim = j.find("limit")
    if lim is None or lim.get("lower") is None or lim.get("upper") is None:
        raise ValueError(f"joint {j.get('name')} has no lower/upper limit")
    lo, hi = float(lim.get("lower")), float(lim.get("upper"))
    if not lo < hi:
        raise ValueError(f"joint {j.get('name')} has empty range [{lo}, {hi}]")
    return [lo, hi]


def to_pin_q(model, names, types, q):
    """Chain-ordered q -> Pinocchio configuration vector (cos/sin for continuous)."""
    qp = pin.neutral(model)
    for name, t, v in zip(names, types, q):
        jm = model.joints[model.getJointId(name)]
        if t == "continuous":
            qp[jm.idx_q] = math.cos(v)
            qp[jm.idx_q + 1] = math.sin(v)
        else:
            qp[jm.idx_q] = v
    return qp


def to_pin_v(model, names, x):
    v = np.zeros(model.nv)
    for name, val in zip(names, x):
        v[model.joints[model.getJointId(name)].idx_v] = val
    return v


def from_pin_v(model, names, v):
    return [float(v[model.joints[model.getJointId(name)].idx_v]) for name in names]


def process(folder, arm):
    name, tip = arm["name"], arm["tip"]
    path = os.path.join(folder, arm["urdf"])
    root_link, chain, all_joints = urdf_chain(path, tip)
    for j in chain:
        if j.get("type") in ("floating", "planar") or j.find("mimic") is not None:
            raise ValueError(f"chain joint {j.get('name')} is {j.get('type')}"
                             + (" with mimic" if j.find("mimic") is not None else ""))
    moving = [j for j in chain if j.get("type") in MOVING]
    names = [j.get("name") for j in moving]
    types = [j.get("type") for j in moving]
    qlim = [joint_limits(j) for j in moving]
    if len(names) != arm["joints"]:
        raise ValueError(f"corpus.json says {arm['joints']} joints, chain has {len(names)}")

    xml, rename = pinocchio_xml(path)
    full = pin.buildModelFromXML(xml) if rename else pin.buildModelFromUrdf(path)
    pnames = [rename.get(n, n) for n in names]  # chain joint names as Pinocchio has them
    if full.frames[full.getFrameId(root_link, pin.FrameType.BODY)].parentJoint != 0:
        raise ValueError("root link is not the universe frame")
    lock = []
    for jid in range(1, full.njoints):
        if full.names[jid] not in pnames:
            lock.append(jid)
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    # Pinocchio's reduced model must hold exactly the chain joints, each one DoF.
    got = [model.names[i] for i in range(1, model.njoints)]
    if sorted(got) != sorted(pnames) or model.nv != len(names):
        raise ValueError(f"Pinocchio chain mismatch: model joints {got}, URDF chain {names}")
    for n, t in zip(pnames, types):
        jm = model.joints[model.getJointId(n)]
        if jm.nv != 1 or jm.nq != (2 if t == "continuous" else 1):
            raise ValueError(f"joint {n}: unexpected nq={jm.nq} nv={jm.nv} for {t}")
    model.gravity = pin.Motion(np.array(GRAVITY), np.zeros(3))
    model.armature[:] = 0.0
    model.friction[:] = 0.0
    data = model.createData()
    tip_fid = model.getFrameId(tip, pin.FrameType.BODY)
    root_fid = model.getFrameId(root_link, pin.FrameType.BODY)

    rng = np.random.default_rng(zlib.crc32(name.encode()))
    lo = np.array([l[0] for l in qlim])
    hi = np.array([l[1] for l in qlim])

    fk = []
    for _ in range(N_FK):
        q = rng.uniform(lo, hi)
        pin.framesForwardKinematics(model, data, to_pin_q(model, pnames, types, q))
        T = data.oMf[root_fid].actInv(data.oMf[tip_fid]).homogeneous
        fk.append({"q": [float(x) for x in q],
                   "t_root_tip": [float(x) for x in T.reshape(-1)]})

    rne = []
    for _ in range(N_RNE):
        q = rng.uniform(lo, hi)
        qd = rng.uniform(-1.0, 1.0, len(names))
        qdd = rng.uniform(-1.0, 1.0, len(names))
        tau = pin.rnea(model, data, to_pin_q(model, pnames, types, q),
                       to_pin_v(model, pnames, qd), to_pin_v(model, pnames, qdd))
        rne.append({"q": [float(x) for x in q], "qd": [float(x) for x in qd],
                    "qdd": [float(x) for x in qdd],
                    "tau": from_pin_v(model, pnames, tau)})

    out = {"name": name, "tip": tip, "joints": names, "types": types, "qlim": qlim,
           "gravity": GRAVITY, "fk": fk, "rne": rne}
    with open(os.path.join(folder, f"{name}.ref.json"), "w") as f:
        json.dump(out, f)
        f.write("\n")
    return len(names), len(lock)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "urdf-corpus")
    corpus = json.load(open(os.path.join(folder, "corpus.json")))
    failed = []
    for arm in corpus["arms"]:
        try:
            n, locked = process(folder, arm)
            print(f"ok    {arm['name']:20s} {n} chain joints, {locked} off-chain joints locked")
        except Exception as e:  # report and continue
            failed.append(arm["name"])
            print(f"DROP  {arm['name']:20s} {type(e).__name__}: {e}")
    if failed:
        print("dropped:", ", ".join(failed))
        sys.exit(1)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes tests/fixtures/rtb-fdyn.json: the uncontrolled Puma 560 falling under gravity, integrated
by roboticstoolbox-python's `fdyn` (SciPy RK45, tight tolerances), the oracle of the simulation
tests (crates/kin/tests/sim.rs).

The arm is the Toolbox's `models.DH.Puma560()` with `nofriction(coulomb=True, viscous=True)`
(motor armature kept): the same parameters as LinkLab's `preset:puma560` with its friction set to
zero. Zero torque is applied at the joints. Needs a throwaway venv with
`pip install roboticstoolbox-python==1.5.0`; run from the repository root:
    /path/to/venv/bin/python scripts/gen_sim_reference.py
"""
import json
import os

import numpy as np
import roboticstoolbox as rtb

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(os.path.dirname(here), "tests", "fixtures", "rtb-fdyn.json")

TOL = {"rtol": 1e-12, "atol": 1e-12}
robot = rtb.models.DH.Puma560().nofriction(coulomb=True, viscous=True)
starts = [
    {"q0": [0.0, np.pi / 4, -np.pi, 0.0, np.pi / 4, 0.0], "qd0": [0.0] * 6},
    {"q0": [0.3, 0.2, -0.5, 0.4, 0.6, -0.2], "qd0": [0.5, -0.3, 0.2, 1.0, -0.8, 0.4]},
]
cases = []
for s in starts:
    for T in (0.25, 0.5):
        tg = robot.fdyn(T, np.array(s["q0"]), qd0=np.array(s["qd0"]), solver="RK45",
                        solver_args=TOL)
        assert abs(tg.t[-1] - T) < 1e-12, tg.t[-1]
        cases.append({"q0": list(map(float, s["q0"])), "qd0": s["qd0"], "t": T,
                      "q": tg.q[-1].tolist(), "qd": tg.qd[-1].tolist()})
json.dump({
    "generator": "roboticstoolbox-python %s fdyn (SciPy RK45, rtol=atol=1e-12), scripts/gen_sim_reference.py"
    % rtb.__version__,
    "robot": "models.DH.Puma560().nofriction(coulomb=True, viscous=True), zero joint torque, gravity [0,0,-9.81]",
    "cases": cases,
}, open(out, "w"), indent=1)
print("wrote", out, len(cases), "cases")

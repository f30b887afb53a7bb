"""What scripts/check_rtb_export.py and scripts/check_urdf_export.py share: the release CLI,
and the designs they check — every preset, and the Puma 560 with a payload, with a base and a
tool transform, and read as modified DH."""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINKLAB = os.path.join(ROOT, "target", "release", "linklab")
PRESETS = os.path.join(ROOT, "crates", "kin", "presets")


def linklab(*args, stdin=""):
    """`linklab ARGS` with `stdin`: its stdout; a failure ends the check with its stderr."""
    out = subprocess.run([LINKLAB, *args], input=stdin, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"linklab {' '.join(args)} failed: {out.stderr}")
    return out.stdout


def designs():
    """(label, design) for every preset and the Puma 560 variants."""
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


def design_file(design):
    """`design` written to a fresh temporary design file: its path."""
    fd, path = tempfile.mkstemp(prefix="linklab-design-", suffix=".json")
    with os.fdopen(fd, "w") as f:
        json.dump(design, f)
    return path

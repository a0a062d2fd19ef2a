#!/bin/bash
# Two spheres from examples/two_sphere_scene.py collide head-on in bin/shear: they must come
# apart with the configured coefficient of restitution, conserve momentum, and the output
# must say where it came from (input file, its hash, the command line).
set -euo pipefail

"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out scene.h5 --speed 0.1 --restitution 0.7 >/dev/null
# Contact at t = 1; the collision lasts a few milliseconds.
"$BIN/shear" -q --in scene.h5 --out coarse.h5 --duration 1.5
"$BIN/shear" -q --in scene.h5 --out fine.h5 --duration 1.5 --time.dt_fraction 0.02
# The output is itself a valid input: continue the fine run.
"$BIN/shear" -q --in fine.h5 --out continued.h5 --duration 0.5

"$PYTHON" - <<'EOF'
import hashlib
import sys

import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)

with h5py.File("scene.h5", "r") as f:
    p = f["particles/all"]
    x0, v0 = p["position"][()], p["velocity"][()]
    radius, mass, ids = p["radius"][()], p["mass"][()], p["id"][()]
    restitution = float(text(f["parameters"].attrs["contact.restitution"]))
check(abs(restitution - 0.7) < 1e-15, "the scene should configure restitution 0.7")
normal = (x0[1] - x0[0]) / np.linalg.norm(x0[1] - x0[0])
approach = np.dot(v0[1] - v0[0], normal)  # negative: closing
momentum0 = (mass[:, None] * v0).sum(axis=0)

def last(group, name):
    return group[name + "/value"][-1]

def rebound(path, tolerance):
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        check(list(p["id"][()]) == list(ids), f"{path}: ids changed")
        x, v = last(p, "position"), last(p, "velocity")
        t = float(f["gouge/state"].attrs["time"])
        check(abs(t - 1.5) < 1e-2, f"{path}: end time {t}, expected 1.5")
        check(f["gouge/contacts/ids"].shape == (0, 2), f"{path}: contact history left after separation")
    gap = np.linalg.norm(x[1] - x[0]) - radius.sum()
    check(gap > 0, f"{path}: the spheres still touch (gap {gap})")
    separation = np.dot(v[1] - v[0], normal)
    check(separation > 0, f"{path}: the spheres are not moving apart")
    e = -separation / approach
    check(abs(e - restitution) <= tolerance * restitution,
          f"{path}: restitution {e:.5f}, configured {restitution} (tolerance {tolerance:.1%})")
    momentum = (mass[:, None] * v).sum(axis=0)
    check(np.allclose(momentum, momentum0, rtol=0, atol=1e-12 * np.abs(mass * v0[:, 0]).sum()),
          f"{path}: momentum {momentum} != {momentum0}")
    check(np.all(v[:, 1:] == 0) and np.all(x[:, 1:] == x0[:, 1:]), f"{path}: motion left the x axis")
    return e

e_coarse = rebound("coarse.h5", 0.04)  # default dt = 0.1 of the critical step
e_fine = rebound("fine.h5", 0.005)     # dt = 0.02 of the critical step
check(abs(e_fine - restitution) < abs(e_coarse - restitution), "a smaller dt should bring e closer to the configured value")

sha = hashlib.sha256(open("scene.h5", "rb").read()).hexdigest()
with h5py.File("fine.h5", "r") as f:
    prov = f["gouge/provenance"]
    command = text(prov.attrs["command_line"])
    check(text(prov.attrs["tool"]) == "shear", "provenance should name the tool")
    for piece in ("--in scene.h5", "--out fine.h5", "--duration 1.5", "--time.dt_fraction 0.02"):
        check(piece in command, f"provenance command line {command!r} lacks {piece!r}")
    check(len(prov["parents"]) == 1, "fine.h5 should have one parent")
    parent = prov["parents/0"]
    check(text(parent.attrs["path"]) == "scene.h5", "provenance should name the input file")
    check(text(parent.attrs["sha256"]) == sha, "provenance should carry the input's SHA-256")
    config = text(prov["config"][()])
    check("dt_fraction = 0.02" in config, "provenance config should hold the effective dt_fraction")
    check(text(f["parameters"].attrs["time.dt_fraction"]) == "0.02", "/parameters should record dt_fraction")
    check("shear" in text(f["h5md/creator"].attrs["name"]), "/h5md/creator should name the tool")
    fine_step = int(f["gouge/state"].attrs["step"])

with h5py.File("continued.h5", "r") as f:
    prov = f["gouge/provenance"]
    check(text(prov["parents/0"].attrs["path"]) == "fine.h5", "continued.h5 should name fine.h5")
    nested = text(prov["parents/0/provenance"][()])
    check("--out fine.h5" in nested and "parent: scene.h5" in nested,
          "the parent's own provenance (and its parent) should be embedded")
    check(int(f["gouge/state"].attrs["step"]) > fine_step, "the continued run should carry on counting steps")
    check(text(f["parameters"].attrs["time.dt_fraction"]) == "0.02", "stored parameters should carry over")

print(f"restitution: configured {restitution}, default dt {e_coarse:.5f}, dt_fraction 0.02 {e_fine:.5f}")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
EOF

#!/usr/bin/python3
"""The ESyS-Particle oblique-impact cross-check's cases (docs/crosscheck.md).

  two_sphere_case.py case VT CASE.json SCENE.h5   the case for tangential speed VT as JSON (read
                                                  by esys_oblique.py) and as a gouge-dem scene
  two_sphere_case.py compare VT CASE.json END.h5 ESYS.json
                                                  one table row: both codes' velocities, spins,
                                                  energy errors, the gross-sliding closed form;
                                                  exit 1 if a check fails its tolerance
Two equal spheres (r 0.5, m 1, I = 2/5 m r^2 = 0.1) approach at vn = 1 each along x and
VT each along y (opposite), offset so that the line of centres is along x at the touch.
"""
import json
import sys

import h5py
import numpy as np

from scene_file import write_scene

RADIUS, MASS, GAP, VN = 0.5, 1.0, 1e-3, 1.0
KN, MU = 1e8, 0.5
KT = KN * 2.0 / 7.0  # tangential and normal modes of equal spheres share one period
DT = 1e-7            # contact time pi sqrt(m* / kn) = 2.2e-4: 2,200 steps per contact
INERTIA = 0.4 * MASS * RADIUS**2


def case(vt):
    contact_time = np.pi * np.sqrt(0.5 * MASS / KN)
    steps = int(round((GAP / VN + 2.0 * contact_time) / DT))
    return {"radius": RADIUS, "mass": MASS, "gap": GAP, "vn": VN, "vt": vt, "kn": KN, "kt": KT, "mu": MU,
            "dt": DT, "steps": steps}


def write_case_scene(c, path):
    offset = c["vt"] * c["gap"] / c["vn"]
    centre, r, g = 5.0, c["radius"], c["gap"]
    write_scene(path, [[centre - r - g, centre - offset, centre], [centre + r + g, centre + offset, centre]],
                [[c["vn"], c["vt"], 0.0], [-c["vn"], -c["vt"], 0.0]], [r, r], [c["mass"]] * 2, [0, 1],
                {"contact.model": "linear", "contact.scale_by_radius": "false", "contact.kn": repr(c["kn"]),
                 "contact.kt": repr(c["kt"]), "contact.mu_static": repr(c["mu"]), "contact.mu_dynamic": repr(c["mu"]),
                 "contact.restitution": "1", "time.dt": repr(c["dt"])}, "two_sphere_case.py")


def last(group, name):
    d = group[name]
    return d["value"][-1] if isinstance(d, h5py.Group) else d[()]


def compare(vt, c, end_path, esys_path):
    a = h5py.File(end_path, "r")["particles/all"]
    ids = list(last(a, "id"))
    row = ids.index(0)  # sphere 0 (the one moving +x, +y), whatever the storage order
    ours_v, ours_w = last(a, "velocity")[row], last(a, "angular_velocity")[row]
    e = json.load(open(esys_path))["0"]
    esys_v, esys_w = np.array(e["velocity"]), np.array(e["spin"])
    energy0 = c["vn"] ** 2 + vt**2  # two spheres of m = 1: sum of 1/2 m v^2 = v^2

    def energy(v, w):
        return (v @ v + INERTIA * (w @ w)) / energy0 - 1.0

    # Gross sliding through the whole impact (rigid-body Coulomb, e = 1, normal fixed along x):
    # normal impulse J = m* (1 + e) 2 vn; each sphere's tangential speed falls by mu J / m and
    # its spin grows by mu J r / I. Holds where 2 vt exceeds the 7 mu J / m that sticking
    # would take (vt > 3.5 here), up to the turn of the normal during the contact.
    impulse = 0.5 * c["mass"] * 2.0 * 2.0 * c["vn"]
    slide_vy = vt - c["mu"] * impulse / c["mass"]
    slide_wz = -c["mu"] * impulse * c["radius"] / INERTIA
    gross = 2.0 * vt > 7.0 * c["mu"] * impulse / c["mass"]
    # Full sticking (Maw, Barber & Fawcett 1976): with kt / kn = 2/7 the tangential mode of
    # equal spheres has the normal mode's period, the tangential force keeps the ratio
    # (2/7) vt / vn to the normal force, and the contact point's tangential velocity
    # (vy + wz r of sphere 0, vt before) is exactly reversed, if that ratio stays below mu.
    sticks = 2.0 / 7.0 * vt / c["vn"] <= c["mu"]
    slip = ours_v[1] + ours_w[2] * c["radius"]
    checks = {
        # Tangential velocity and spin: the same law in both codes.
        "vy": abs(ours_v[1] - esys_v[1]) <= 2e-3 * max(abs(esys_v[1]), 1e-3),
        "wz": abs(ours_w[2] - esys_w[2]) <= 2e-3 * abs(esys_w[2]),
        # Normal velocity: ESyS leaves the spring where it was when the pair turns, we turn it
        # with the pair (docs/crosscheck.md); the difference is of order the turn angle.
        "vx": abs(ours_v[0] - esys_v[0]) <= 1e-3,
        # Ours conserves energy while the contact sticks (nothing dissipates but sliding).
        "energy": not sticks or abs(energy(ours_v, ours_w)) <= 1e-4,
    }
    if sticks:
        checks["reversal"] = abs(slip + vt) <= 1e-3 * vt
    if gross:
        checks["closed form"] = (abs(ours_v[1] - slide_vy) <= 0.01 * abs(slide_vy) and
                                 abs(ours_w[2] - slide_wz) <= 0.01 * abs(slide_wz))
    failed = [k for k, ok in checks.items() if not ok]
    form = (f"slides: vy {slide_vy:+.5f} wz {slide_wz:+.5f}" if gross else
            f"sticks: slip {slip:+.7f} -> {-vt:+.4f}" if sticks else "partial slip")
    print(f"{vt:5.2f} | {ours_v[0]:+.7f} {ours_v[1]:+.7f} {ours_w[2]:+.7f} {energy(ours_v, ours_w):+.1e} | "
          f"{esys_v[0]:+.7f} {esys_v[1]:+.7f} {esys_w[2]:+.7f} {energy(esys_v, esys_w):+.1e} | {form} | "
          f"{'ok' if not failed else 'FAILED: ' + ', '.join(failed)}")
    return not failed


if __name__ == "__main__":
    command, vt = sys.argv[1], float(sys.argv[2])
    c = case(vt)
    if command == "case":
        json.dump(c, open(sys.argv[3], "w"))
        write_case_scene(c, sys.argv[4])
    elif command == "compare":
        sys.exit(0 if compare(vt, c, sys.argv[4], sys.argv[5]) else 1)
    else:
        sys.exit(f"two_sphere_case.py: unknown command {command}")

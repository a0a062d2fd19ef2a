#!/usr/bin/python3
"""Physics cross-check of gouge-dem against LAMMPS: scene writers and output readers
(h5py and numpy only). Driven by bench/crosscheck/run.sh; docs/crosscheck.md explains it.

  cc.py impacts-prepare DIR     write the impact cases (a) and (b): for each case
                                DIR/NAME/scene.h5 (ours) and DIR/NAME/case.lmp (LAMMPS),
                                and the list DIR/cases.tsv (name, steps)
  cc.py impacts-compare DIR     read DIR/NAME/end.h5 and DIR/NAME/lammps.log, write
                                DIR/impacts.csv, DIR/impacts.md; exit 1 if a check fails
  cc.py dense-perturb IN OUT DX move sphere id 1 by DX along x (a round-off perturbation)
  cc.py dense-ours STEM.series.h5 FRAMEDIR OUT.csv
                                time series of our dense run: top/bottom wall forces from
                                the frames, contact counts from the series
  cc.py dense-lammps LOG OUT.csv
                                the same from the LAMMPS log
  cc.py dense-compare DIR       second-half means, noise band, DIR/dense.md; exit 1 on failure
"""
import csv
import glob
import json
import math
import os
import sys

import h5py
import numpy as np

from scene_file import write_scene

# ---------------------------------------------------------------- the law, both codes
KN = 1.0e5              # absolute normal stiffness (contact.kn, scale_by_radius = false)
KT = 2.0 / 7.0 * KN     # tangential stiffness
MU = 0.5                # Coulomb coefficient (static = dynamic)
E = float(os.environ.get("CROSSCHECK_E", "0.5"))  # normal coefficient of restitution (impacts)
RADIUS, DENSITY = 0.5, 1.0


def beta_of(e):
    """Damping ratio of a linear spring-dashpot with restitution e (our RestitutionDamping)."""
    l = math.log(e)
    return -l / math.sqrt(math.pi ** 2 + l * l)


def tsuji_alpha(x):
    """LAMMPS' pair granular 'damping tsuji': the damping argument x (documented as a
    restitution) becomes alpha(x), and the dashpot is alpha sqrt(m_eff k_n) (this polynomial
    is the one in the LAMMPS documentation of pair_style granular)."""
    return (1.2728 - 4.2783 * x + 11.087 * x ** 2 - 22.348 * x ** 3 + 27.467 * x ** 4
            - 18.022 * x ** 5 + 4.8218 * x ** 6)


def tsuji_argument(e):
    """The 'tsuji' argument x with alpha(x) = 2 beta(e): then LAMMPS' dashpot is our
    c = 2 beta sqrt(k m*) for every pair (alpha falls monotonically from 1.27 at 0 to 3e-4
    at 1, so bisection finds it)."""
    target = 2.0 * beta_of(e)
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > target:
            lo = mid
        else:
            hi = mid
    return lo


def closed_form(m_star, e=None, kn=KN):
    e = E if e is None else e
    b = beta_of(e)
    w0 = math.sqrt(kn / m_star)
    return {"e": math.exp(-b * math.pi / math.sqrt(1 - b * b)),
            "tc": math.pi / (w0 * math.sqrt(1 - b * b)), "beta": b, "omega0": w0}


def tension_fraction(e=None):
    e = E if e is None else e
    """Impulse of the tensile (attractive) end of a linear spring-dashpot contact, over the
    net normal impulse (1 + e) m* v: the dashpot force -c v is not clipped, so the total
    normal force is negative from the moment k d = -c d' until separation."""
    b = beta_of(e)
    wd = math.sqrt(1 - b * b)
    t = np.linspace(0.0, math.pi / wd, 400001)
    d = np.exp(-b * t) * np.sin(wd * t) / wd          # unit omega0, unit approach speed
    dd = np.exp(-b * t) * (wd * np.cos(wd * t) - b * np.sin(wd * t)) / wd
    f = d + 2 * b * dd
    net = np.trapz(f, t)
    return -np.trapz(np.minimum(f, 0.0), t) / net


# ---------------------------------------------------------------- writers
def write_ours(path, pos, vel, radius, mass, dt, walls=()):
    write_scene(path, pos, vel, radius, mass, np.arange(1, len(pos) + 1), {
        "contact.model": "linear", "contact.scale_by_radius": "false", "contact.kn": repr(KN), "contact.kt": repr(KT),
        "contact.mu_static": repr(MU), "contact.mu_dynamic": repr(MU), "contact.restitution": repr(E),
        "contact.tangential_damping": "0", "time.dt": repr(dt), "neighbor.skin": "0.3"}, "cc.py", walls)


def write_lammps(path, pos, vel, radius, mass, dt, nsteps, wall):
    s = [f"variable kn string {KN!r}", f"variable kt string {KT!r}", f"variable mu string {MU!r}",
         f"variable etsuji string {tsuji_argument(E)!r}", f"variable dt string {dt!r}",
         f"variable nsteps string {nsteps}", f"variable wall string {1 if wall else 0}",
         "region box block 0 10 0 10 0 10 units box", "create_box 1 box"]
    for k, (x, v, r, m) in enumerate(zip(pos, vel, radius, mass), start=1):
        s += [f"create_atoms 1 single {x[0]!r} {x[1]!r} {x[2]!r} units box",
              f"set atom {k} diameter {2 * r!r}", f"set atom {k} mass {m!r}",
              f"group a{k} id {k}", f"velocity a{k} set {v[0]!r} {v[1]!r} {v[2]!r} units box"]
    open(path, "w").write("\n".join(s) + "\n")


def impact_cases():
    """(name, meta) for every impact: (a) head-on at 4 steps x 3 touch phases, pair and wall;
    (b) oblique at t_c/100, pair and wall, normalised angles psi."""
    m = DENSITY * 4.0 / 3.0 * math.pi * RADIUS ** 3
    out = []
    for geom in ("pair", "wall"):
        m_star = m / 2 if geom == "pair" else m
        cf = closed_form(m_star)
        for div in (25, 50, 100, 200):
            for phase in (0.25, 0.5, 0.75):
                out.append((f"a-{geom}-dt{div}-ph{phase}", dict(case="a", geom=geom, div=div, phase=phase,
                                                               psi=0.0, m=m, m_star=m_star, cf=cf)))
        for psi in (0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0):
            out.append((f"b-{geom}-psi{psi}", dict(case="b", geom=geom, div=100, phase=0.5, psi=psi, m=m,
                                                   m_star=m_star, cf=cf)))
    return out


def impact_geometry(meta):
    """Positions, velocities, time step, steps of one impact. vn: approach speed of each
    sphere (pair) or of the sphere (wall) along the normal; the tangential speed gives the
    normalised angle psi = V_t / (3.5 mu (1 + e) V_n) (V: relative speeds of the contact
    point; for equal spheres and for a sphere on a wall, psi >= 1 is gross sliding in the
    rigid-body Coulomb model)."""
    cf = meta["cf"]
    dt = cf["tc"] / meta["div"]
    vn = 0.1
    n_free = 20
    if meta["geom"] == "pair":
        Vn = 2 * vn
        vt = meta["psi"] * 3.5 * MU * (1 + E) * Vn / 2   # each sphere: +vt and -vt
        gap = Vn * (n_free + meta["phase"]) * dt
        c = 5.0
        pos = [[c - RADIUS - gap / 2, 5.0, 5.0], [c + RADIUS + gap / 2, 5.0, 5.0]]
        vel = [[vn, vt, 0.0], [-vn, -vt, 0.0]]
        walls = ()
    else:
        Vn = vn
        vt = meta["psi"] * 3.5 * MU * (1 + E) * Vn
        gap = Vn * (n_free + meta["phase"]) * dt
        pos = [[5.0, RADIUS + gap, 5.0]]
        vel = [[vt, -vn, 0.0]]
        walls = (([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),)
    nsteps = n_free + int(math.ceil(1.6 * meta["div"])) + 40
    return pos, vel, walls, dt, nsteps, gap, vn, vt


def impacts_prepare(root):
    os.makedirs(root, exist_ok=True)
    rows = []
    for name, meta in impact_cases():
        d = os.path.join(root, name)
        os.makedirs(d, exist_ok=True)
        pos, vel, walls, dt, nsteps, gap, vn, vt = impact_geometry(meta)
        n = len(pos)
        write_ours(os.path.join(d, "scene.h5"), pos, vel, [RADIUS] * n, [meta["m"]] * n, dt, walls)
        write_lammps(os.path.join(d, "case.lmp"), pos, vel, [RADIUS] * n, [meta["m"]] * n, dt, nsteps,
                     meta["geom"] == "wall")
        json.dump(dict(meta, dt=dt, nsteps=nsteps, gap=gap, vn=vn, vt=vt), open(os.path.join(d, "meta.json"), "w"))
        rows.append(f"{name}\t{nsteps}")
    open(os.path.join(root, "cases.tsv"), "w").write("\n".join(rows) + "\n")
    print(f"{len(rows)} impact cases in {root}; tsuji argument for e = {E}: {tsuji_argument(E)!r} "
          f"(alpha = {tsuji_alpha(tsuji_argument(E))!r}, 2 beta = {2 * beta_of(E)!r})")


# ---------------------------------------------------------------- readers
def read_ours_end(path):
    with h5py.File(path, "r") as f:
        p = f["particles/all"]

        def val(name):
            o = p[name]
            return o["value"][-1] if isinstance(o, h5py.Group) else o[()]
        ids = p["id"][()]
        order = np.argsort(ids)
        t = float(f["gouge/state"].attrs["time"])
        return t, val("position")[order], val("velocity")[order], val("angular_velocity")[order]


def read_lammps_end(path):
    t, rows = None, {}
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "TIME":
            t = float(w[1])
        elif w[0] == "ATOM" and len(w) == 11:
            rows[int(w[1])] = [float(x) for x in w[2:]]
    a = np.array([rows[k] for k in sorted(rows)])
    return t, a[:, 0:3], a[:, 3:6], a[:, 6:9]


def impact_result(meta, t, x, v, w):
    """Restitution, contact duration (touch and separation times of the straight free-flight
    lines before and after the contact, which is where both integrators move the spheres
    exactly on straight lines), and for oblique impacts the tangential velocity, spin and
    rebound angle of sphere 1 (normal: x for a pair, y for the wall; tangential: y, x)."""
    vn0, vt0 = meta["vn"], meta["vt"]
    if meta["geom"] == "pair":
        Vn0 = 2 * vn0
        Vn1 = v[1, 0] - v[0, 0]                       # separation speed (> 0)
        gap_end = (x[1, 0] - x[0, 0]) - 2 * RADIUS
        vn1, vt1 = -v[0, 0], v[0, 1]                  # sphere 1: rebound along -x, tangential y
        m_t = meta["m"] / 7.0                         # contact-point mass, two spheres
    else:
        Vn0 = vn0
        Vn1 = v[0, 1]
        gap_end = x[0, 1] - RADIUS
        vn1, vt1 = v[0, 1], v[0, 0]
        m_t = meta["m"] / 3.5
    e = Vn1 / Vn0
    t_touch = meta["gap"] / Vn0
    t_sep = t - gap_end / Vn1
    Jn = meta["m_star"] * (Vn0 + Vn1)
    Jt = meta["m"] * (vt0 - vt1)                      # tangential impulse on sphere 1
    spin = w[0, 2]
    return dict(e=e, tc=t_sep - t_touch, vt1=vt1, spin=spin, angle=math.degrees(math.atan2(vt1, vn1)),
                jt_over_mujn=(Jt / (MU * Jn)) if vt0 > 0 else float("nan"), Jn=Jn, m_t=m_t)


def sliding_closed_form(meta, factor=1.0):
    """Rigid-body Coulomb sliding (psi >= 1): tangential impulse mu J_n with J_n = m*(1+e)V_n,
    times `factor` (1: rigid body; 1 + f, 1 + 2 f with f the tensile impulse fraction: the
    compliant spring-dashpot whose Coulomb limit is mu max(F_n, 0) or mu |F_n|)."""
    Vn = 2 * meta["vn"] if meta["geom"] == "pair" else meta["vn"]
    Jt = factor * MU * meta["m_star"] * (1 + E) * Vn
    vt1 = meta["vt"] - Jt / meta["m"]
    I = 0.4 * meta["m"] * RADIUS ** 2
    spin = -RADIUS * Jt / I
    return dict(vt1=vt1, spin=spin, angle=math.degrees(math.atan2(vt1, E * meta["vn"])))


def rel(a, b):
    return (a - b) / abs(b)


def impacts_compare(root):
    results = {}
    for name, meta in impact_cases():
        d = os.path.join(root, name)
        meta = json.load(open(os.path.join(d, "meta.json")))
        ours = impact_result(meta, *read_ours_end(os.path.join(d, "end.h5")))
        lmp = impact_result(meta, *read_lammps_end(os.path.join(d, "lammps.log")))
        results[name] = (meta, ours, lmp)
    failures, lines, rows = [], [], []
    f_t = tension_fraction()

    def check(ok, what):
        if not ok:
            failures.append(what)
        return "" if ok else " FAIL"

    # (a) head-on: error against the closed form per dt, mean and max over the touch phases
    lines += ["## (a) head-on impacts, e = %g, kn = %g, r = %g, rho = %g" % (E, KN, RADIUS, DENSITY), "",
              "Relative error against the closed form (e_cf, t_c_cf); mean [max |.|] over 3 touch phases.", "",
              "| geometry | dt | ours e | LAMMPS e | ours t_c | LAMMPS t_c | check |", "|---|---|---|---|---|---|---|"]
    for geom in ("pair", "wall"):
        for div in (25, 50, 100, 200):
            eo, el, to, tl = [], [], [], []
            for ph in (0.25, 0.5, 0.75):
                meta, o, l = results[f"a-{geom}-dt{div}-ph{ph}"]
                cf = meta["cf"]
                eo.append(rel(o["e"], cf["e"])); el.append(rel(l["e"], cf["e"]))
                to.append(rel(o["tc"], cf["tc"])); tl.append(rel(l["tc"], cf["tc"]))
                rows.append(dict(case=f"a-{geom}-dt{div}-ph{ph}", code="ours", e=o["e"], tc=o["tc"],
                                 e_cf=cf["e"], tc_cf=cf["tc"]))
                rows.append(dict(case=f"a-{geom}-dt{div}-ph{ph}", code="lammps", e=l["e"], tc=l["tc"],
                                 e_cf=cf["e"], tc_cf=cf["tc"]))

            def fmt(a):
                a = np.array(a)
                return f"{100 * a.mean():+.3f} % [{100 * abs(a).max():.3f} %]"
            flag = ""
            # Tolerances (docs/crosscheck.md): ours within 0.5 % in e and 1 % in t_c at every
            # step listed; both codes within 1 % in e and t_c at t_c/200.
            flag += check(max(abs(np.array(eo))) < 5e-3, f"ours e {geom} t_c/{div}")
            flag += check(max(abs(np.array(to))) < 1e-2, f"ours t_c {geom} t_c/{div}")
            if div == 200:
                flag += check(max(abs(np.array(el))) < 1e-2, f"LAMMPS e {geom} t_c/{div}")
                flag += check(max(abs(np.array(tl))) < 1e-2, f"LAMMPS t_c {geom} t_c/{div}")
            lines.append(f"| {geom} | t_c/{div} | {fmt(eo)} | {fmt(el)} | {fmt(to)} | {fmt(tl)} | {flag or 'ok'} |")
        cf = results[f"a-{geom}-dt25-ph0.5"][0]["cf"]
        lines.append(f"| {geom} closed form | | e = {cf['e']:.6f} | | t_c = {cf['tc']:.6e} | | |")
    # (b) oblique
    lines += ["", "## (b) oblique impacts, dt = t_c/100, mu = %g, kt/kn = 2/7, e = %g" % (MU, E), "",
              "psi = V_t / (3.5 mu (1+e) V_n) (contact-point speeds); vt'/vt: sphere 1's tangential "
              "velocity after/before; R w'/vn: its spin after the impact times R over its normal "
              "approach speed; angle: its rebound angle atan(vt'/vn') in degrees; J_t/(mu J_n): "
              "tangential over mu times normal impulse. Closed forms (sliding, psi >= 1): RB = "
              "rigid-body Coulomb, J_t = mu J_n; C+ = compliant spring-dashpot with limit mu max(F_n,0), "
              f"J_t = (1+f) mu J_n; C|| = limit mu |F_n|, J_t = (1+2f) mu J_n; f = {f_t:.4f} is the tensile "
              "impulse fraction of the unclipped dashpot.", "",
              "| geometry | psi | ours vt'/vt | LAMMPS vt'/vt | RB | C+ | C\\|\\| | ours R w'/vn | LAMMPS R w'/vn | "
              "ours angle | LAMMPS angle | RB angle | ours J_t/(mu J_n) | LAMMPS J_t/(mu J_n) | check |",
              "|" + "---|" * 15]
    for geom in ("pair", "wall"):
        for psi in (0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0):
            meta, o, l = results[f"b-{geom}-psi{psi}"]
            vt, vn = meta["vt"], meta["vn"]
            rb, cp, ca = (sliding_closed_form(meta, k) for k in (1.0, 1 + f_t, 1 + 2 * f_t))
            flag = ""
            # code against code, every angle: impulse within 0.02 mu J_n plus the two laws'
            # known tensile-phase difference (f mu J_n), spin likewise (it is R J_t / I).
            scale = MU * meta["m_star"] * (1 + E) * (2 * vn if geom == "pair" else vn) / meta["m"]
            dvt = abs(o["vt1"] - l["vt1"]) / scale
            flag += check(dvt < 0.02 + f_t, f"code-vs-code vt' {geom} psi {psi} ({dvt:.4f} mu(1+e)V_n m*/m)")
            if geom == "wall" and psi >= 3.0:
                # sliding: each code's J_t / (mu J_n) against the compliant closed form of its
                # own Coulomb limit, 1 + f (ours, mu max(F_n, 0)) or 1 + 2 f (LAMMPS, mu |F_n|),
                # within 0.025: the spring's initial sticking while it loads to the limit
                # lowers it by about 2 beta^2 / ((1+e)(psi(1+e)-1)) = 0.018 at psi 3, 0.010 at
                # psi 5. Wall only: a pair's line of centres turns during the contact, which
                # mixes the lab-frame components (docs/crosscheck.md). Tolerance set after a
                # first run (docs/crosscheck.md says so).
                do = abs(o["jt_over_mujn"] - (1 + f_t))
                dl = abs(l["jt_over_mujn"] - (1 + 2 * f_t))
                flag += check(do < 0.025, f"ours J_t/(mu J_n) vs 1+f {geom} psi {psi} ({do:.4f})")
                flag += check(dl < 0.025, f"LAMMPS J_t/(mu J_n) vs 1+2f {geom} psi {psi} ({dl:.4f})")
            lines.append(
                f"| {geom} | {psi} | {o['vt1'] / vt:.4f} | {l['vt1'] / vt:.4f} | "
                + (f"{rb['vt1'] / vt:.4f} | {cp['vt1'] / vt:.4f} | {ca['vt1'] / vt:.4f}" if psi >= 1 else "- | - | -")
                + f" | {RADIUS * o['spin'] / vn:.4f} | {RADIUS * l['spin'] / vn:.4f} | {o['angle']:.2f} | "
                f"{l['angle']:.2f} | " + (f"{rb['angle']:.2f}" if psi >= 1 else "-")
                + f" | {o['jt_over_mujn']:.4f} | {l['jt_over_mujn']:.4f} | {flag or 'ok'} |")
            for code, r in (("ours", o), ("lammps", l)):
                rows.append(dict(case=f"b-{geom}-psi{psi}", code=code, e=r["e"], tc=r["tc"], vt1=r["vt1"],
                                 spin=r["spin"], angle=r["angle"], jt_over_mujn=r["jt_over_mujn"],
                                 vt0=vt, vn0=vn))
    keys = ["case", "code", "e", "tc", "e_cf", "tc_cf", "vt0", "vn0", "vt1", "spin", "angle", "jt_over_mujn"]
    with open(os.path.join(root, "impacts.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=keys)
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (repr(r[k]) if isinstance(r.get(k), float) else r.get(k, "")) for k in keys})
    lines += ["", f"failed checks: {len(failures)}"] + [f"- {x}" for x in failures]
    open(os.path.join(root, "impacts.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if failures else 0


# ---------------------------------------------------------------- (c) dense shear scene
def dense_perturb(src, dst, dx):
    import shutil
    shutil.copyfile(src, dst)
    with h5py.File(dst, "r+") as f:
        p = f["particles/all"]
        k = int(np.nonzero(p["id"][()] == 1)[0][0])
        pos = p["position"]
        a = pos[()]
        a[k, 0] += float(dx)
        pos[...] = a


def dense_params(scene_h5):
    with h5py.File(scene_h5, "r") as f:
        par = {k: f["parameters"].attrs[k] for k in f["parameters"].attrs}
    return {k: (v.decode() if isinstance(v, bytes) else str(v)) for k, v in par.items()}


def wall_forces_of_frame(path):
    """Force of each wall on the spheres from a checkpoint: normal kn d - c v.n (c = 2 beta
    sqrt(kn m), the frame's velocity at the step) along the inward normal, plus the
    tangential spring force kt s of the stored wall-contact history (s is the displacement
    of the wall relative to the sphere, and the force on the sphere is kt s, also while
    sliding, where the spring is reset to the capped force over kt)."""
    with h5py.File(path, "r") as f:
        p = f["particles/all"]

        def val(name):
            o = p[name]
            return o["value"][-1] if isinstance(o, h5py.Group) else o[()]
        x, v, r, m, ids = val("position"), val("velocity"), p["radius"][()], p["mass"][()], p["id"][()]
        par = {k: (f["parameters"].attrs[k].decode() if isinstance(f["parameters"].attrs[k], bytes)
                   else str(f["parameters"].attrs[k])) for k in f["parameters"].attrs}
        kn, kt = float(par["contact.kn"]), float(par["contact.kt"])
        e = float(par["contact.restitution"])
        wp, wn = f["gouge/walls/point"][()], f["gouge/walls/normal"][()]
        wc = f["gouge/wall_contacts"]
        cw, cid, cs = wc["wall"][()], wc["particle_id"][()], wc["spring"][()]
        t = float(f["gouge/state"].attrs["time"])
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["gouge/walls"].attrs["names"]]
    row_of = {int(i): k for k, i in enumerate(ids)}
    b = beta_of(e)
    out = {}
    for w in range(len(wp)):
        n = wn[w]
        gap = (x - wp[w]) @ n
        touch = gap < r
        d = r[touch] - gap[touch]
        c = 2 * b * np.sqrt(kn * m[touch])
        fn = kn * d - c * (v[touch] @ n)
        F = (fn[:, None] * n[None, :]).sum(axis=0)
        sel = cw == w
        rows = np.array([row_of[int(i)] for i in cid[sel]], dtype=int)
        ok = gap[rows] < r[rows] if len(rows) else np.zeros(0, bool)
        F = F + kt * cs[sel][ok].sum(axis=0)
        out[names[w]] = (F, int(touch.sum()))
    return t, out


def dense_ours(series_h5, frame_dir, out_csv):
    with h5py.File(series_h5, "r") as f:
        obs = f["observables"]
        ts = obs["contacts/time"][()]
        contacts = obs["contacts/value"][()]
    cmap = {round(float(a), 9): float(b) for a, b in zip(ts, contacts)}
    frames = sorted(glob.glob(os.path.join(frame_dir, "*.frame*.h5")))
    with open(out_csv, "w") as fo:
        fo.write("time,top_fx,top_fy,top_fz,bottom_fx,bottom_fy,bottom_fz,top_touching,bottom_touching,contacts\n")
        for fr in frames:
            t, ws = wall_forces_of_frame(fr)
            (fb, nb), (ft, nt) = ws["bottom"], ws["top"]
            cc = cmap.get(round(t, 9), float("nan"))
            fo.write(f"{t!r},{ft[0]!r},{ft[1]!r},{ft[2]!r},{fb[0]!r},{fb[1]!r},{fb[2]!r},{nt},{nb},{cc!r}\n")


def dense_lammps(log, out_csv):
    rows, cols = [], None
    for line in open(log):
        w = line.split()
        if w[:2] == ["Step", "Time"]:
            cols = w
            continue
        if cols and len(w) == len(cols):
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                cols = None if w[0] == "Loop" else cols
        elif cols and w and w[0] == "Loop":
            cols = None
    a = np.array(rows)
    with open(out_csv, "w") as fo:
        fo.write("time,top_fx,top_fy,top_fz,bottom_fx,bottom_fy,bottom_fz,top_touching,bottom_touching,contacts\n")
        for r in a:
            # columns: Step Time top[1..4] bot[1..4] cn  (top[1], bot[1]: touching counts)
            fo.write(f"{r[1]!r},{r[3]!r},{r[4]!r},{r[5]!r},{r[7]!r},{r[8]!r},{r[9]!r},{int(r[2])},{int(r[6])},{r[10] / 2!r}\n")


def read_csv(path):
    a = np.genfromtxt(path, delimiter=",", names=True)
    return a


def block_se(y, nblocks=5):
    y = np.asarray(y)
    n = len(y) // nblocks
    if n < 1:
        return float("nan")
    m = np.array([y[k * n:(k + 1) * n].mean() for k in range(nblocks)])
    return float(m.std(ddof=1) / math.sqrt(nblocks))


def dense_compare(root):
    t_end = float(open(os.path.join(root, "t_end")).read())
    ours = sorted(glob.glob(os.path.join(root, "ours-*.csv")))
    # the identical-law mapping first: the check is on it alone
    others = sorted(glob.glob(os.path.join(root, "lammps-*.csv")), key=lambda p: (not p.endswith("tsuji.csv"), p))
    quantities = [("shear force on the layer from the top wall, F_x", lambda a: a["top_fx"], 0.05),
                  ("normal load of the top wall, -F_y", lambda a: -a["top_fy"], 0.05),
                  ("normal load of the bottom wall, F_y", lambda a: a["bottom_fy"], 0.05),
                  ("sphere pairs in contact", lambda a: a["contacts"], 0.01),
                  ("spheres touching the top wall", lambda a: a["top_touching"], 0.01)]
    failures = []
    lines = [f"## (c) dense shear scene, means over t = {t_end / 2:g} .. {t_end:g} (second half)", "",
             "ours: " + ", ".join(os.path.basename(p)[:-4] for p in ours) + "; LAMMPS: "
             + ", ".join(os.path.basename(p)[:-4] for p in others), "",
             "| quantity | ours (each twin) | ours mean | sigma twins | block s.e. | "
             + " | ".join("LAMMPS " + os.path.basename(p)[7:-4] for p in others)
             + " | (LAMMPS - ours)/ours | (LAMMPS - ours)/sigma twins | tolerance | check |",
             "|---|---|---|---|---|" + "---|" * len(others) + "---|---|---|---|"]
    for label, get, tol in quantities:
        om, ose = [], []
        for p in ours:
            a = read_csv(p)
            s = a["time"] > t_end / 2 + 1e-9
            y = get(a)[s]
            om.append(float(np.nanmean(y)))
            ose.append(block_se(y))
        lm = []
        for p in others:
            a = read_csv(p)
            s = a["time"] > t_end / 2 + 1e-9
            y = get(a)[s]
            lm.append((float(np.nanmean(y)), block_se(y)))
        mean = float(np.mean(om))
        # Noise band (docs/crosscheck.md): the spread (sample std) of our round-off-perturbed
        # twins, as planned; reported as z = (LAMMPS - ours) / sigma_twins. Over the benchmark
        # length the twins do not decorrelate (sigma ~ 1e-7 of the mean), so this band is no
        # usable measure of chaotic noise here and is not enforced. Enforced instead: the
        # relative difference of the identical-law LAMMPS run from our mean, within `tol`
        # (5 % for forces, 1 % for counts; set after the first run, docs/crosscheck.md).
        sigma = float(np.std(om, ddof=1)) if len(om) > 1 else float("nan")
        se = float(np.nanmax(ose))
        zs = [(x - mean) / sigma if sigma > 0 else float("inf") for x, _ in lm]
        rd = [(x - mean) / abs(mean) for x, _ in lm]
        flag = "ok" if abs(rd[0]) <= tol else "FAIL"
        if flag != "ok":
            failures.append(f"{label}: {100 * rd[0]:+.2f} % (tolerance {100 * tol:g} %)")
        lines.append(f"| {label} | " + ", ".join(f"{x:.7g}" for x in om) + f" | {mean:.7g} | {sigma:.3g} | {se:.3g} | "
                     + " | ".join(f"{x:.6g}" for x, _ in lm) + " | " + ", ".join(f"{100 * r:+.3f} %" for r in rd)
                     + " | " + ", ".join(f"{z:+.3g}" for z in zs) + f" | {100 * tol:g} % | {flag} |")
    lines += ["", f"failed checks: {len(failures)}"] + [f"- {x}" for x in failures]
    open(os.path.join(root, "dense.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 1 if failures else 0


def main(argv):
    cmd = argv[1]
    if cmd == "impacts-prepare":
        impacts_prepare(argv[2])
    elif cmd == "impacts-compare":
        return impacts_compare(argv[2])
    elif cmd == "dense-perturb":
        dense_perturb(argv[2], argv[3], argv[4])
    elif cmd == "dense-ours":
        dense_ours(argv[2], argv[3], argv[4])
    elif cmd == "dense-lammps":
        dense_lammps(argv[2], argv[3])
    elif cmd == "dense-compare":
        return dense_compare(argv[2])
    elif cmd == "tsuji-argument":
        print(repr(tsuji_argument(float(argv[2]))))
    else:
        sys.exit(__doc__)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

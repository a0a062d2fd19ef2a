#!/usr/bin/python3
"""Generate the "confined shear" benchmark scene shared by all DEM codes.

Pipeline (all deterministic for a given --seed):
  1. Jittered FCC lattice of N spheres (radii uniform in [rmin, rmax]) in a
     box periodic in X and Z, bounded by walls at y=0 and y=H0.  The lattice
     spacing is chosen so that no two spheres overlap and no sphere touches a
     wall.  Written to lattice.csv.
  2. (default, needs `lmp`) LAMMPS pre-compaction: the box height is reduced
     affinely from H0 to H (target packing fraction, default 0.62) with the
     same contact law as the benchmark, then relaxed with a viscous drag.
     The compacted positions are dumped and written to scene.csv
     (velocities set to zero, contact history dropped), so every code starts
     from exactly the same state.
  3. scene.json: box, walls, contact parameters, time step.

With --no-compact, scene.csv is just the (loose) lattice with H = H0.

Usage: /usr/bin/python3 make_scene.py [--seed 1] [--n 10000] [--phi 0.62]
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import csv_to_lammps  # noqa: E402  (same directory)

# ---------------------------------------------------------------- parameters
KN = 1.0e5                  # normal spring, absolute (force/length)
KT = 2.0 / 7.0 * KN         # tangential spring with history
MU = 0.5                    # Coulomb friction (particle-particle and wall)
RHO = 1.0
RMIN, RMAX = 0.35, 0.50
E_TARGET = 0.5              # restitution for a pair of mean-radius spheres
WALL_VX = 0.5               # top wall velocity (+x); bottom wall fixed
DT = 1.0e-4


def sphere_mass(r):
    return 4.0 / 3.0 * math.pi * r ** 3 * RHO


def derived_parameters():
    """gamma_n (LAMMPS/LIGGGHTS convention: F_damp = -m_eff*gamma_n*v_n)."""
    rmean = 0.5 * (RMIN + RMAX)
    meff_mean = 0.5 * sphere_mass(rmean)
    w0 = math.sqrt(KN / meff_mean)
    a = -math.log(E_TARGET) / math.pi
    gamma_n = 2.0 * a * w0 / math.sqrt(1.0 + a * a)

    def restitution(meff):
        w = math.sqrt(KN / meff)
        zeta = gamma_n / (2.0 * w)
        return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))

    def tcontact(meff):
        w = math.sqrt(KN / meff)
        return math.pi / math.sqrt(w * w - 0.25 * gamma_n ** 2)

    mmin, mmax = sphere_mass(RMIN), sphere_mass(RMAX)
    return {
        "gamma_n": round(gamma_n, 3),
        "gamma_t": 0.0,
        "restitution_min_pair": restitution(0.5 * mmin),
        "restitution_mean_pair": restitution(meff_mean),
        "restitution_max_pair": restitution(0.5 * mmax),
        "restitution_wall_max_sphere": restitution(mmax),
        "t_contact_undamped_min_pair": math.pi * math.sqrt(0.5 * mmin / KN),
        "t_contact_damped_min_pair": tcontact(0.5 * mmin),
    }


# ---------------------------------------------------------------- lattice
def make_lattice(n, nx, ny, nz, rng):
    """Jittered FCC lattice. Returns (xyz, r, Lx, H0, Lz)."""
    dmax = 2.0 * RMAX
    a = math.sqrt(2.0) * dmax * 1.01            # conventional cell edge
    nn = a / math.sqrt(2.0)                      # nearest-neighbour distance
    basis = np.array([[0, 0, 0], [.5, .5, 0], [.5, 0, .5], [0, .5, .5]])
    ii, jj, kk = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz),
                             indexing="ij")
    cells = np.stack([ii.ravel(), jj.ravel(), kk.ravel()], axis=1)
    sites = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3) * a
    if len(sites) < n:
        raise SystemExit(f"lattice {nx}x{ny}x{nz} has only {len(sites)} sites")
    # deterministic choice of occupied sites, sorted for a tidy table
    keep = np.sort(rng.choice(len(sites), size=n, replace=False))
    sites = sites[keep]
    r = rng.uniform(RMIN, RMAX, size=n)
    # jitter: |d_i| <= nn/2 - r_i guarantees no overlaps (nn >= r_i+r_j+|d_i|+|d_j|)
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    mag = rng.uniform(0.0, 1.0, size=n) * (0.5 * nn - r) * 0.999
    xyz = sites + dirs * mag[:, None]
    y0 = 0.5 * nn + 0.01                         # lowest layer above wall
    xyz[:, 1] += y0
    Lx, Lz = nx * a, nz * a
    H0 = (2 * ny - 1) * 0.5 * a + 2.0 * y0
    xyz[:, 0] %= Lx
    xyz[:, 2] %= Lz
    return xyz, r, Lx, H0, Lz


def check_no_overlap(xyz, r, L, cutoff):
    """Cheap cell-list overlap check (debug / sanity)."""
    Lx, Ly, Lz = L
    nc = np.maximum((np.array([Lx, Ly, Lz]) / cutoff).astype(int), 1)
    cell = np.floor(xyz / np.array([Lx, Ly, Lz]) * nc).astype(int)
    cell = np.minimum(cell, nc - 1)
    buckets = {}
    for i, c in enumerate(map(tuple, cell)):
        buckets.setdefault(c, []).append(i)
    worst = -math.inf
    for c, members in buckets.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    cy = c[1] + dy
                    if cy < 0 or cy >= nc[1]:
                        continue
                    o = ((c[0] + dx) % nc[0], cy, (c[2] + dz) % nc[2])
                    other = buckets.get(o)
                    if not other:
                        continue
                    for i in members:
                        d = xyz[other] - xyz[i]
                        d[:, 0] -= Lx * np.round(d[:, 0] / Lx)
                        d[:, 2] -= Lz * np.round(d[:, 2] / Lz)
                        dist = np.sqrt((d * d).sum(1))
                        ov = r[i] + r[other] - dist
                        ov[np.array(other) == i] = -1
                        worst = max(worst, ov.max())
    return worst


def write_csv(path, ids, xyz, r):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "x", "y", "z", "radius", "density", "mass",
                    "vx", "vy", "vz"])
        for i, (p, rr) in enumerate(zip(xyz, r)):
            w.writerow([int(ids[i]), repr(float(p[0])), repr(float(p[1])),
                        repr(float(p[2])), repr(float(rr)), repr(RHO),
                        repr(sphere_mass(float(rr))), 0.0, 0.0, 0.0])


def read_lammps_dump(path):
    """Read a LAMMPS 'dump custom id x y z radius' text file (one frame)."""
    with open(path) as f:
        lines = f.read().splitlines()
    i = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[i + 1])
    j = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[j].split()[2:]
    data = np.array([l.split() for l in lines[j + 1:j + 1 + n]], dtype=float)
    tab = {c: data[:, k] for k, c in enumerate(cols)}
    order = np.argsort(tab["id"])
    return ({c: v[order] for c, v in tab.items()})


COMPACT_INPUT = """\
# LAMMPS pre-compaction for the confined-shear benchmark (generated by make_scene.py)
units           si
atom_style      sphere
atom_modify     map array
boundary        p f p
newton          off
comm_modify     vel yes
read_data       lattice.data
neighbor        {skin} bin
neigh_modify    delay 0 every 1 check yes
pair_style      gran/hooke/history {kn} {kt} {gn} NULL {mu} 0
pair_coeff      * *
timestep        {dt}
fix             integ all nve/sphere
fix             bot all wall/gran hooke/history {kn} {kt} {gn} NULL {mu} 0 yplane 0.0 NULL
variable        dy equal yhi-{H0}
region          topreg plane 0.0 {H0} 0.0 0.0 -1.0 0.0 side in move NULL v_dy NULL units box
fix             top all wall/gran/region hooke/history {kn} {kt} {gn} NULL {mu} 0 region topreg
fix             drag all viscous {drag}
compute         cn all contact/atom
compute         cnavg all reduce ave c_cn
thermo_style    custom step atoms ke yhi c_cnavg
thermo_modify   norm no
thermo          1000
# 1) affine compression of the box height H0 -> H
fix             squeeze all deform 1 y final 0.0 {H} remap x
run             {ncomp}
unfix           squeeze
# 2) relax at fixed height with drag
run             {nrelax}
write_dump      all custom compacted.dump id x y z radius modify format float %.17g
"""


def compact_with_lammps(workdir, lmp, H0, H, ncomp, nrelax, gamma_n):
    inp = COMPACT_INPUT.format(
        skin=0.1, kn=KN, kt=repr(KT), gn=gamma_n, mu=MU, dt=DT, H0=repr(H0),
        H=repr(H), drag=2.0, ncomp=ncomp, nrelax=nrelax)
    with open(os.path.join(workdir, "in.lammps.compact"), "w") as f:
        f.write(inp)
    cmd = [lmp, "-nocite", "-log", "log.compact", "-screen", "none",
           "-in", "in.lammps.compact"]
    print("running:", " ".join(cmd), "(in", workdir + ")", flush=True)
    res = subprocess.run(cmd, cwd=workdir)
    if res.returncode != 0:
        raise SystemExit("LAMMPS compaction failed; see " +
                         os.path.join(workdir, "log.compact"))
    return read_lammps_dump(os.path.join(workdir, "compacted.dump"))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--n", type=int, default=10000, help="number of spheres")
    ap.add_argument("--cells", type=int, nargs=3, default=[14, 13, 14],
                    metavar=("NX", "NY", "NZ"),
                    help="FCC conventional cells (4 sites each) in x y z")
    ap.add_argument("--phi", type=float, default=0.62,
                    help="target packing fraction after compaction")
    ap.add_argument("--no-compact", action="store_true")
    ap.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    ap.add_argument("--ncomp", type=int, default=6000,
                    help="compaction steps")
    ap.add_argument("--nrelax", type=int, default=4000,
                    help="relaxation steps after compaction")
    ap.add_argument("--outdir", default=HERE)
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    nx, ny, nz = args.cells
    xyz, r, Lx, H0, Lz = make_lattice(args.n, nx, ny, nz, rng)
    ids = np.arange(1, args.n + 1)
    vp = float(sum(4.0 / 3.0 * math.pi * r ** 3))
    phi0 = vp / (Lx * H0 * Lz)
    H = vp / (args.phi * Lx * Lz)
    print(f"N={args.n} box {Lx:.4f} x {H0:.4f} x {Lz:.4f}  phi0={phi0:.4f}"
          f" -> H={H:.4f} (phi={args.phi})", flush=True)
    worst = check_no_overlap(xyz, r, (Lx, H0, Lz), 2 * RMAX)
    assert worst < 0, f"lattice overlaps: {worst}"
    assert (xyz[:, 1] - r).min() > 0 and (xyz[:, 1] + r).max() < H0

    params = derived_parameters()
    os.makedirs(args.outdir, exist_ok=True)
    work = os.path.join(args.outdir, "work_scene")
    os.makedirs(work, exist_ok=True)
    write_csv(os.path.join(work, "lattice.csv"), ids, xyz, r)
    box = {"xlo": 0.0, "xhi": Lx, "ylo": 0.0, "yhi": H0, "zlo": 0.0,
           "zhi": Lz}

    if args.no_compact:
        H = H0
    else:
        csv_to_lammps.write_data(os.path.join(work, "lattice.data"),
                                 csv_to_lammps.read_csv(
                                     os.path.join(work, "lattice.csv")), box,
                                 title="confined shear lattice (pre-compaction)")
        tab = compact_with_lammps(work, args.lmp, H0, H, args.ncomp,
                                  args.nrelax, params["gamma_n"])
        assert np.array_equal(tab["id"].astype(int), ids)
        assert np.allclose(tab["radius"], r)
        xyz = np.stack([tab["x"], tab["y"], tab["z"]], axis=1)
        xyz[:, 0] %= Lx
        xyz[:, 2] %= Lz
        r = tab["radius"]

    write_csv(os.path.join(args.outdir, "scene.csv"), ids, xyz, r)
    mmin = sphere_mass(RMIN)
    scene = {
        "name": "confined_shear",
        "seed": args.seed,
        "n_particles": args.n,
        "units": "consistent (treated as SI by LAMMPS/LIGGGHTS)",
        "box": {"xlo": 0.0, "xhi": Lx, "ylo": 0.0, "yhi": H, "zlo": 0.0,
                "zhi": Lz},
        "periodic": [True, False, True],
        "walls": [
            {"name": "bottom", "normal_axis": "y", "position": 0.0,
             "inward_normal": [0, 1, 0], "velocity": [0.0, 0.0, 0.0]},
            {"name": "top", "normal_axis": "y", "position": H,
             "inward_normal": [0, -1, 0], "velocity": [WALL_VX, 0.0, 0.0],
             "note": "moves tangentially only (position fixed in y)"},
        ],
        "packing_fraction": vp / (Lx * H * Lz),
        "radius_range": [RMIN, RMAX],
        "density": RHO,
        "gravity": [0.0, 0.0, 0.0],
        "contact": {
            "model": "linear spring-dashpot (Hooke) + tangential spring with "
                     "history + Coulomb",
            "kn": KN,
            "kt": KT,
            "kt_over_kn": 2.0 / 7.0,
            "gamma_n": params["gamma_n"],
            "gamma_n_convention": "F_n = kn*delta - m_eff*gamma_n*v_n, "
                                  "m_eff = mi*mj/(mi+mj) (wall: m_eff = mi)",
            "gamma_t": 0.0,
            "friction": MU,
            "wall_same_parameters": True,
            "restitution": {k: v for k, v in params.items()
                            if k.startswith("restitution")},
        },
        "dt": DT,
        "t_contact_undamped_min_pair": params["t_contact_undamped_min_pair"],
        "t_contact_damped_min_pair": params["t_contact_damped_min_pair"],
        "neighbor_skin": 0.1,
        "mass_min": mmin,
        "compaction": None if args.no_compact else {
            "code": "LAMMPS", "H0": H0, "phi0": phi0,
            "steps_compress": args.ncomp, "steps_relax": args.nrelax,
            "drag_fix_viscous": 2.0},
    }
    with open(os.path.join(args.outdir, "scene.json"), "w") as f:
        json.dump(scene, f, indent=2)
    print(f"wrote scene.csv ({args.n} spheres) and scene.json: box "
          f"{Lx:.4f} x {H:.4f} x {Lz:.4f}, phi={scene['packing_fraction']:.4f}"
          f", gamma_n={params['gamma_n']}")


if __name__ == "__main__":
    main()

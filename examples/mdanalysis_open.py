#!/usr/bin/python3
"""Opens the particles of a gouge-dem checkpoint in MDAnalysis (Debian's python3-mdanalysis)
and finds the touching sphere pairs with MDAnalysis's periodic distance search, checked
against the contact history stored in the file.

    examples/mdanalysis_open.py runs/check-viz/sheared.h5 [--group gouge]

MDAnalysis 2.4's own H5MD reader does not open our files as they are (docs/checkpoint-format.md,
"MDAnalysis"): it has no H5MD topology, wants unit attributes, and reads the box only from a
time-dependent box/edges/value holding a 3 x 3 matrix, while ours is a fixed edge vector (valid
H5MD 1.1). So the arrays are read with h5py and handed to MDAnalysis in memory: a Universe
with radii, masses, ids and the group names as atom types.
"""
import argparse
import sys
import warnings

import h5py
import numpy as np

# MDAnalysis 2.4 imports the deprecated xdrlib and forces its DeprecationWarnings on: collect
# them instead of printing them.
with warnings.catch_warnings(record=True):
    import MDAnalysis as mda
    from MDAnalysis.lib.distances import self_capped_distance

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("checkpoint")
parser.add_argument("--group", default="gouge", help="pairs with a sphere of this group are compared")
args = parser.parse_args()


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


with h5py.File(args.checkpoint, "r") as f:
    p = f["particles/all"]
    x, v = p["position/value"][-1], p["velocity/value"][-1]
    radius, mass, ids = p["radius"][()], p["mass"][()], p["id"][()]
    names = [text(n) for n in p["group"].attrs["names"]]
    group = p["group"][()]
    edges = p["box/edges"][()]
    periodic = np.array([text(b) == "periodic" for b in p["box"].attrs["boundary"]])
    history = {tuple(sorted(map(int, pair))) for pair in f["gouge/contacts/ids"][()]}
    time = float(f["gouge/state"].attrs["time"])

n = len(x)
u = mda.Universe.empty(n, trajectory=True, velocities=True)
u.atoms.positions = x
u.atoms.velocities = v
# MDAnalysis treats every box axis as periodic; an axis that is not ("none": Y, between the
# blocks) gets twice its length, so no minimum image ever folds across it.
u.dimensions = list(np.where(periodic, edges, 2 * edges)) + [90.0, 90.0, 90.0]
u.add_TopologyAttr("radii", radius)
u.add_TopologyAttr("masses", mass)
u.add_TopologyAttr("ids", ids)
u.add_TopologyAttr("types", [names[g] for g in group])
print(f"{args.checkpoint}: {u.atoms.n_atoms} spheres at t = {time:g}, box {u.dimensions[:3]} "
      f"(Y doubled: not periodic), types {sorted(set(u.atoms.types))}")

members = u.select_atoms(f"type {args.group}")
if members.n_atoms == 0:
    sys.exit(f"{args.checkpoint}: no sphere of group '{args.group}' (groups: {', '.join(names)})")
# Candidate pairs closer than the largest diameter, then the touching test r_i + r_j.
pairs, dist = self_capped_distance(u.atoms.positions, 2 * radius.max(), box=u.dimensions)
gap = dist - (radius[pairs[:, 0]] + radius[pairs[:, 1]])
gid = names.index(args.group)
in_group = (group[pairs[:, 0]] == gid) | (group[pairs[:, 1]] == gid)
touching = {tuple(sorted((int(ids[a]), int(ids[b])))) for (a, b), g, m in zip(pairs, gap, in_group) if g < 0 and m}
row = {int(i): k for k, i in enumerate(ids)}
stored = {pair for pair in history if gid in (group[row[pair[0]]], group[row[pair[1]]])}


# MDAnalysis keeps positions in float32: a pair within ~1e-5 of grazing may be classed either way.
def gap_of(pair):
    a, b = row[pair[0]], row[pair[1]]
    d = x[b] - x[a]
    d[periodic] -= edges[periodic] * np.round(d[periodic] / edges[periodic])
    return np.linalg.norm(d) - radius[a] - radius[b]


differ = touching ^ stored
grazing = [pair for pair in differ if abs(gap_of(pair)) < 1e-5]
print(f"{members.n_atoms} spheres of group '{args.group}'; touching pairs with one of them: "
      f"MDAnalysis {len(touching)}, contact history in the file {len(stored)}, "
      f"differing {len(differ)} ({len(grazing)} within 1e-5 of grazing)")
if len(differ) != len(grazing):
    sys.exit("MDAnalysis and the checkpoint disagree on touching pairs")

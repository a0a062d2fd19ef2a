#!/usr/bin/python3
"""Opens the particles of a gouge-dem checkpoint in MDAnalysis (Debian's python3-mdanalysis)
and finds the touching sphere pairs with MDAnalysis's periodic distance search, checked
against the contact history stored in the file.

    examples/mdanalysis_open.py runs/check-viz/sheared.h5 [--group gouge]

The trajectory (positions, velocities, forces, time, box) is read by MDAnalysis's own H5MD
reader. MDAnalysis has no H5MD topology parser, so the topology comes from the same file
through h5py: the particle count, radii, masses, ids and the group names as atom types. Our
unit names (L0, t0, M0: docs/physics.md) are not among those MDAnalysis converts, so the
reader is asked not to convert (convert_units=False) and our unit names are added to its
table as labels; the values stay in model units. The box
is stored as MDAnalysis's reader wants it, a time-dependent 3 x 3 edge matrix
(docs/checkpoint-format.md, "MDAnalysis"); files written before that (a fixed edge vector)
give the reader no box and are refused here with a message.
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
    from MDAnalysis.coordinates.H5MD import H5MDReader
    from MDAnalysis.lib.distances import self_capped_distance

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("checkpoint")
parser.add_argument("--group", default="gouge", help="pairs with a sphere of this group are compared")
args = parser.parse_args()


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


with h5py.File(args.checkpoint, "r") as f:
    p = f["particles/all"]
    if not isinstance(p["box/edges"], h5py.Group):
        sys.exit(f"{args.checkpoint}: box/edges is a fixed vector (a file written before the box became "
                 "time-dependent); MDAnalysis's H5MD reader needs box/edges/value")
    radius, mass, ids = p["radius"][()], p["mass"][()], p["id"][()]
    names = [text(n) for n in p["group"].attrs["names"]]
    group = p["group"][()]
    x = p["position/value"][-1]
    edges = np.diag(p["box/edges/value"][-1])
    periodic = np.array([text(b) == "periodic" for b in p["box"].attrs["boundary"]])
    history = {tuple(sorted(map(int, pair))) for pair in f["gouge/contacts/ids"][()]}
    time = float(f["gouge/state"].attrs["time"])

# The reader looks every unit attribute up in its own table, convert_units or not, and stops
# at a name it does not know. Our names are added as labels of themselves: with
# convert_units=False nothing is converted, and u.trajectory.units then says L0, t0, ...
for kind, unit in (("time", "t0"), ("length", "L0"), ("velocity", "L0/t0"), ("force", "M0 L0/t0^2")):
    H5MDReader._unit_translation[kind].setdefault(unit, unit)

# The topology from the file, the trajectory through MDAnalysis's H5MD reader.
n = len(radius)
u = mda.Universe.empty(n)
with warnings.catch_warnings(record=True):
    u.load_new(args.checkpoint, format="H5MD", convert_units=False)
ts = u.trajectory.ts
if u.trajectory.n_frames != 1 or ts.dimensions is None:
    sys.exit(f"{args.checkpoint}: MDAnalysis's H5MD reader found {u.trajectory.n_frames} frames, box {ts.dimensions}")
if not np.allclose(ts.dimensions[:3], edges) or not np.allclose(ts.dimensions[3:], 90.0):
    sys.exit(f"{args.checkpoint}: MDAnalysis read the box {ts.dimensions}, the file holds {edges}")
if abs(ts.time - time) > 1e-9 * max(1.0, abs(time)):
    sys.exit(f"{args.checkpoint}: MDAnalysis read t = {ts.time}, the file holds {time}")
# MDAnalysis keeps coordinates in float32.
if np.max(np.abs(u.atoms.positions - x)) > 1e-5 * max(1.0, np.abs(x).max()):
    sys.exit(f"{args.checkpoint}: MDAnalysis's positions differ from the file's")
if not ts.has_velocities or not ts.has_forces:
    sys.exit(f"{args.checkpoint}: MDAnalysis found no velocities or forces")
u.add_TopologyAttr("radii", radius)
u.add_TopologyAttr("masses", mass)
u.add_TopologyAttr("ids", ids)
u.add_TopologyAttr("types", [names[g] for g in group])
print(f"{args.checkpoint}: MDAnalysis's H5MD reader: {u.atoms.n_atoms} spheres at t = {ts.time:g}, "
      f"box {ts.dimensions[:3]}, velocities and forces, units {u.trajectory.units}; "
      f"types {sorted(set(u.atoms.types))}")
# MDAnalysis treats every box axis as periodic; an axis that is not ("none": Y, between the
# blocks) gets twice its length for the pair search, so no minimum image folds across it.
search_box = np.array(list(np.where(periodic, edges, 2 * edges)) + [90.0, 90.0, 90.0], dtype=np.float32)

members = u.select_atoms(f"type {args.group}")
if members.n_atoms == 0:
    sys.exit(f"{args.checkpoint}: no sphere of group '{args.group}' (groups: {', '.join(names)})")
# Candidate pairs closer than the largest diameter, then the touching test r_i + r_j.
pairs, dist = self_capped_distance(u.atoms.positions, 2 * radius.max(), box=search_box)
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

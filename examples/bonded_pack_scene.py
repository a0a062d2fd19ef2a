#!/usr/bin/python3
"""Writes a small frictional packing scene with h5py, in the layout of
docs/checkpoint-format.md: spheres on a jittered lattice in a box periodic in X and Z,
falling under gravity onto a base wall that slides along +X, with a 2 x 2 x 2 cluster of
spheres held together by bonds along the cube edges, and a fixed lid wall above.
Run it through the engine with
    bin/shear --in bonded_pack.h5 --out settled.h5 --duration 0.5
"""
import argparse

import h5py
import numpy as np

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--out", default="bonded_pack.h5")
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--layers", type=int, default=7, help="lattice layers (6 x 6 spheres each)")
args = parser.parse_args()
rng = np.random.default_rng(args.seed)

nx = nz = 6
edges = np.array([6.0, 10.0, 6.0])
cluster_radius = 0.45

ids, groups, radii, positions, velocities, spins = [], [], [], [], [], []
cluster = {}  # lattice cell -> storage index
for ly in range(args.layers):
    for lx in range(nx):
        for lz in range(nz):
            in_cluster = lx in (2, 3) and lz in (2, 3) and ly in (3, 4)
            x = np.array([0.5 + lx, 0.6 + ly, 0.5 + lz])
            if in_cluster:
                cluster[(lx, ly, lz)] = len(ids)
                r, v, w = cluster_radius, np.zeros(3), np.zeros(3)
            else:
                x += rng.uniform(-0.03, 0.03, 3)
                r, v, w = rng.uniform(0.40, 0.48), rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)
            ids.append(1000 + 3 * len(ids))  # ids need not be 0..N-1
            groups.append(1 if in_cluster else 0)
            radii.append(r)
            positions.append(x)
            velocities.append(v)
            spins.append(w)
radii = np.array(radii)
positions = np.array(positions)
mass = 1.0 * 4.0 / 3.0 * np.pi * radii**3  # density 1

bond_pairs = []
for (cell_a, a) in cluster.items():
    for (cell_b, b) in cluster.items():
        if a < b and np.abs(np.subtract(cell_a, cell_b)).sum() == 1:
            bond_pairs.append((a, b))

with h5py.File(args.out, "w") as f:
    f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
    f["h5md"].create_group("author").attrs["name"] = "example script"
    creator = f["h5md"].create_group("creator")
    creator.attrs["name"] = "bonded_pack_scene.py"
    creator.attrs["version"] = "1"
    f.create_group("h5md/modules/gouge").attrs["version"] = "1"

    p = f.create_group("particles/all")
    box = p.create_group("box")
    box.attrs["dimension"] = 3
    box.attrs["boundary"] = np.array([b"periodic", b"none", b"periodic"])
    box["edges"] = edges
    p["position"] = positions
    p["velocity"] = np.array(velocities)
    p["angular_velocity"] = np.array(spins)
    p["radius"] = radii
    p["mass"] = mass
    p["id"] = np.array(ids, dtype=np.int64)
    p["group"] = np.array(groups, dtype=np.int32)
    p["group"].attrs["names"] = np.array([b"grains", b"cluster"])

    # Bonds name particles by id; the rest vector is x_b - x_a at creation.
    id_array = np.array(ids, dtype=np.int64)
    f["connectivity/bonds"] = np.array([[id_array[a], id_array[b]] for a, b in bond_pairs], dtype=np.int64)
    f["connectivity/bonds"].attrs["particles_group"] = "/particles/all"
    f["gouge/bonds/rest_vector"] = np.array([positions[b] - positions[a] for a, b in bond_pairs])
    f["gouge/bonds/normal_stiffness"] = np.full(len(bond_pairs), 1e5)
    f["gouge/bonds/shear_stiffness"] = np.full(len(bond_pairs), 5e4)

    walls = f.create_group("gouge/walls")
    walls.attrs["names"] = np.array([b"lid", b"base"])
    walls["point"] = np.array([[0.0, 9.5, 0.0], [0.0, 0.0, 0.0]])
    walls["normal"] = np.array([[0.0, -1.0, 0.0], [0.0, 1.0, 0.0]])  # pointing into the box
    walls["velocity"] = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])

    parameters = f.create_group("parameters")
    for key, value in {
        "contact.model": "linear",
        "contact.scale_by_radius": "false",
        "contact.kn": "2e5",
        "contact.kt": "1e5",
        "contact.mu_static": "0.5",
        "contact.mu_dynamic": "0.35",
        "contact.restitution": "0.5",
        "body.gravity": "0,-50,0",
        "neighbor.skin": "0.1",
    }.items():
        parameters.attrs[key] = value
print(f"wrote {args.out}: {len(ids)} spheres, {len(bond_pairs)} bonds")

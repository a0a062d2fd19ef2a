#!/usr/bin/python3
"""Converts the peer benchmark scene (bench/peers/scene.csv + scene.json, the particles the
LAMMPS and LIGGGHTS runs start from) into a gouge-dem checkpoint with the same particles,
walls and contact parameters.

usage: csv_to_scene.py SCENE.csv SCENE.json OUT.h5
"""
import json
import sys

import h5py
import numpy as np

csv_path, json_path, out_path = sys.argv[1:4]
meta = json.load(open(json_path))
data = np.genfromtxt(csv_path, delimiter=",", names=True)
box = meta["box"]
edges = np.array([box["xhi"] - box["xlo"], box["yhi"] - box["ylo"], box["zhi"] - box["zlo"]])
pos = np.stack([data["x"] - box["xlo"], data["y"] - box["ylo"], data["z"] - box["zlo"]], axis=1)
for a in (0, 2):
    pos[:, a] = np.mod(pos[:, a], edges[a])
c = meta["contact"]
with h5py.File(out_path, "w") as f:
    f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
    f.create_group("h5md/modules/gouge").attrs["version"] = "1"
    p = f.create_group("particles/all")
    b = p.create_group("box")
    b.attrs["dimension"] = 3
    b.attrs["boundary"] = np.array([b"periodic" if q else b"none" for q in meta["periodic"]])
    b["edges"] = edges
    p["position"] = pos
    p["velocity"] = np.stack([data["vx"], data["vy"], data["vz"]], axis=1)
    p["radius"] = data["radius"]
    p["mass"] = data["mass"]
    p["id"] = data["id"].astype(np.int64)
    walls = meta["walls"]
    g = f.create_group("gouge/walls")
    g["point"] = np.array([[0, w["position"] - box["ylo"], 0] for w in walls], dtype=float)
    g["normal"] = np.array([w["inward_normal"] for w in walls], dtype=float)
    g["velocity"] = np.array([w["velocity"] for w in walls], dtype=float)
    g.attrs["names"] = np.array([w["name"].encode() for w in walls])
    par = f.create_group("parameters")
    par.attrs["contact.model"] = "linear"
    par.attrs["contact.scale_by_radius"] = "false"
    par.attrs["contact.kn"] = repr(c["kn"])
    par.attrs["contact.kt"] = repr(c["kt"])
    par.attrs["contact.mu_static"] = repr(c["friction"])
    par.attrs["contact.mu_dynamic"] = repr(c["friction"])
    par.attrs["contact.restitution"] = "0.5"
    par.attrs["time.dt"] = repr(meta["dt"])
    par.attrs["neighbor.skin"] = repr(meta["neighbor_skin"])
    par.attrs["guard.max_overlap"] = "0.5"
print(f"wrote {out_path}: {len(pos)} spheres, box {edges}")

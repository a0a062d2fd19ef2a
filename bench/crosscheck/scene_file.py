"""The cross-check's scenes in gouge-dem's checkpoint layout (docs/checkpoint-format.md): a
non-periodic 10 x 10 x 10 box, the spheres, optional plane walls, and /parameters."""
import h5py
import numpy as np


def write_scene(path, positions, velocities, radii, masses, ids, parameters, creator, walls=()):
    """`parameters`: key -> value text; `walls`: (point, normal) pairs, at rest."""
    with h5py.File(path, "w") as f:
        f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
        f["h5md"].create_group("author").attrs["name"] = "bench/crosscheck"
        f["h5md"].create_group("creator").attrs["name"] = creator
        f.create_group("h5md/modules/gouge").attrs["version"] = "1"
        p = f.create_group("particles/all")
        box = p.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = np.array([b"none", b"none", b"none"])
        box["edges"] = np.array([10.0, 10.0, 10.0])
        p["position"] = np.asarray(positions, dtype=float)
        p["velocity"] = np.asarray(velocities, dtype=float)
        p["radius"] = np.asarray(radii, dtype=float)
        p["mass"] = np.asarray(masses, dtype=float)
        p["id"] = np.asarray(ids, dtype=np.int64)
        if walls:
            g = f.create_group("gouge/walls")
            g["point"] = np.array([w[0] for w in walls], dtype=float)
            g["normal"] = np.array([w[1] for w in walls], dtype=float)
            g["velocity"] = np.zeros((len(walls), 3))
            g.attrs["names"] = np.array([b"wall%d" % k for k in range(len(walls))])
        par = f.create_group("parameters")
        for key, value in parameters.items():
            par.attrs[key] = value

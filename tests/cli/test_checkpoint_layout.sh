#!/bin/bash
# The files bin/shear writes follow docs/checkpoint-format.md: H5MD metadata, element layout,
# types and shapes, ids as cross-references, contact history only for touching pairs; every
# dataset, attribute and /parameters key they hold is documented; and the h5py example in the
# document is a scene the engine runs.
set -euo pipefail
doc="$EXAMPLES/../docs/checkpoint-format.md"
[ -f "$doc" ] || { echo "missing $doc"; exit 1; }

"$PYTHON" "$EXAMPLES/bonded_pack_scene.py" --out scene.h5 >/dev/null
"$BIN/shear" -q --in scene.h5 --out out.h5 --steps 3000

# The document's own h5py example must produce a runnable scene.
sed -n '/^```python$/,/^```$/p' "$doc" | sed '1d;$d' >doc_example.py
[ -s doc_example.py ] || { echo "no python example found in $doc"; exit 1; }
"$PYTHON" doc_example.py
"$BIN/shear" -q --in scene.h5 --out example_end.h5 --duration 0.2

DOC="$doc" "$PYTHON" - <<'EOF'
import os
import re
import sys

import h5py
import numpy as np

doc = open(os.environ["DOC"]).read()
prose = re.sub(r"^```.*?^```$", "", doc, flags=re.S | re.M)  # code blocks are not documentation of names
documented = set(re.findall(r"`([^`]+)`", prose))
documented_words = set()
for item in documented:
    documented_words.update(re.split(r"[/@{},\s]+", item))
failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)

with h5py.File("out.h5", "r") as f:
    # H5MD metadata.
    check(list(f["h5md"].attrs["version"]) == [1, 1], "/h5md@version should be [1, 1]")
    check(f["h5md"].attrs["version"].dtype.kind == "i", "/h5md@version should be integers")
    for obj, attr in (("h5md/author", "name"), ("h5md/creator", "name"), ("h5md/creator", "version"),
                      ("h5md/modules/gouge", "version")):
        check(attr in f[obj].attrs, f"/{obj}@{attr} missing")
    check(text(f["h5md/modules/gouge"].attrs["version"]) == "1", "module version should be '1'")

    p = f["particles/all"]
    n = p["id"].shape[0]
    box = p["box"]
    check(int(box.attrs["dimension"]) == 3, "box@dimension should be 3")
    check([text(b) for b in box.attrs["boundary"]] == ["periodic", "none", "periodic"], "box@boundary")
    # A time-dependent element holding diag(edges), with its unit (MDAnalysis reads this form).
    e = box["edges"]
    check(isinstance(e, h5py.Group) and e["value"].shape == (1, 3, 3) and e["value"].dtype == np.float64,
          "box/edges/value should be float64 (1, 3, 3)")
    check(np.count_nonzero(e["value"][0] - np.diag(np.diag(e["value"][0]))) == 0, "box/edges/value should be diagonal")
    check(text(e["value"].attrs["unit"]) == "L0" and text(p["position/value"].attrs["unit"]) == "L0",
          "box and position should carry the unit L0")
    check(text(p["velocity/value"].attrs["unit"]) == "L0/t0" and text(p["position/time"].attrs["unit"]) == "t0",
          "velocity and time units")

    step = int(f["gouge/state"].attrs["step"])
    time = float(f["gouge/state"].attrs["time"])
    check(f["gouge/state"].attrs["step"].dtype == np.int64, "/gouge/state@step should be int64")
    check(f["gouge/state"].attrs["time"].dtype == np.float64, "/gouge/state@time should be float64")
    check(int(f["gouge/state"].attrs["forces_valid"]) == 1, "an engine-written state has valid forces")
    check(step == 3000, f"step should be 3000, is {step}")
    elements = {"position": (3, "f"), "velocity": (3, "f"), "force": (3, "f"), "angular_velocity": (3, "f"),
                "torque": (3, "f"), "orientation": (4, "f"), "image": (3, "i")}
    for name, (width, kind) in elements.items():
        g = p[name]
        check(isinstance(g, h5py.Group) and sorted(g) == ["step", "time", "value"],
              f"{name} should be an H5MD element {{step, time, value}}")
        frames = g["value"].shape[0]
        check(g["value"].shape == (frames, n, width) and g["value"].dtype.kind == kind,
              f"{name}/value has shape {g['value'].shape} {g['value'].dtype}")
        check(g["step"].shape == (frames,) and g["step"].dtype == np.int64 and g["step"][-1] == step,
              f"{name}/step should be int64 (F) ending at /gouge/state@step")
        check(g["time"].shape == (frames,) and g["time"].dtype == np.float64 and g["time"][-1] == time,
              f"{name}/time should be float64 (F) ending at /gouge/state@time")
    q = p["orientation/value"][-1]
    check(np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12), "orientations should be unit quaternions")
    fixed = {"id": (np.int64,), "radius": (np.float64,), "mass": (np.float64,), "group": (np.int32,),
             "kinematic": (np.int8,), "fixed_orientation": (np.int8,), "bond_only": (np.int8,)}
    for name, (dtype,) in fixed.items():
        check(p[name].shape == (n,) and p[name].dtype == dtype, f"{name}: {p[name].shape} {p[name].dtype}")
    check([text(g) for g in p["group"].attrs["names"]] == ["grains", "cluster"], "group names kept")
    ids = p["id"][()]
    check(len(set(ids)) == n, "ids should be unique")
    known = set(ids.tolist())

    bonds = f["connectivity/bonds"]
    m = bonds.shape[0]
    check(m == 12 and bonds.shape == (m, 2) and bonds.dtype == np.int64, f"bonds: {bonds.shape} {bonds.dtype}")
    check(set(bonds[()].ravel().tolist()) <= known, "bonds should name existing ids")
    check(text(bonds.attrs["particles_group"]) == "/particles/all", "bonds@particles_group")
    for name, shape in (("rest_vector", (m, 3)), ("normal_stiffness", (m,)), ("shear_stiffness", (m,))):
        check(f["gouge/bonds"][name].shape == shape and f["gouge/bonds"][name].dtype == np.float64,
              f"/gouge/bonds/{name}")

    c = f["gouge/contacts"]
    nc = c["ids"].shape[0]
    check(nc > 50, f"the settled packing should have contacts, has {nc}")
    check(c["ids"].dtype == np.int64 and c["ids"].shape == (nc, 2), "contacts/ids")
    check(c["spring"].dtype == np.float64 and c["spring"].shape == (nc, 3), "contacts/spring")
    check(c["sliding"].dtype == np.int8 and c["sliding"].shape == (nc,), "contacts/sliding")
    check(set(c["ids"][()].ravel().tolist()) <= known, "contacts should name existing ids")
    # Every recorded pair touches, and its spring lies in the tangent plane.
    row = {int(i): k for k, i in enumerate(ids)}
    x = p["position/value"][-1]
    r = p["radius"][()]
    edges = np.diag(box["edges/value"][-1])
    periodic = np.array([True, False, True])
    for (a, b), s in zip(c["ids"][()], c["spring"][()]):
        d = x[row[b]] - x[row[a]]
        d[periodic] -= edges[periodic] * np.round(d[periodic] / edges[periodic])
        dist = np.linalg.norm(d)
        check(dist < r[row[a]] + r[row[b]], f"contact {a}-{b} does not touch")
        check(abs(np.dot(s, d / dist)) <= 1e-9 * max(np.linalg.norm(s), 1e-300),
              f"contact {a}-{b}: spring not tangential")
    check(c["sliding"][()].sum() > 0, "some contacts should slide in the sheared packing")

    walls = f["gouge/walls"]
    k = walls["point"].shape[0]
    check([text(w) for w in walls.attrs["names"]] == ["lid", "base"], "wall names")
    for name in ("point", "normal", "velocity"):
        check(walls[name].shape == (k, 3) and walls[name].dtype == np.float64, f"walls/{name}")
    check(walls["point"][1][0] == 0.5 * time or abs(walls["point"][1][0] - 0.5 * time) < 1e-9,
          "the base wall should have travelled velocity * time")
    wc = f["gouge/wall_contacts"]
    nw = wc["wall"].shape[0]
    check(nw > 0 and wc["wall"].dtype == np.int32 and wc["particle_id"].dtype == np.int64, "wall_contacts")
    check(set(wc["wall"][()].tolist()) <= set(range(k)), "wall contacts should name existing walls")
    check(set(wc["particle_id"][()].tolist()) <= known, "wall contacts should name existing ids")
    check(wc["spring"].shape == (nw, 3) and wc["sliding"].shape == (nw,), "wall_contacts shapes")

    # Everything in the file is documented.
    names = []
    f.visititems(lambda name, obj: names.append(name))
    for name in names:
        parts = name.split("/")
        if parts[0] == "gouge" and len(parts) > 1 and parts[1] == "provenance" and len(parts) > 3:
            parts = parts[:2] + [p_ for p_ in parts[3:] if not p_.isdigit()]  # parents/<k>/...
        leaf = parts[-1]
        if leaf.isdigit():
            continue
        check(leaf in documented_words, f"/{name} is not documented")
        for attr in (f[name].attrs if name != "parameters" else []):  # keys: checked below
            check(attr in documented_words, f"/{name}@{attr} is not documented")
    for key in f["parameters"].attrs:
        check(key in documented, f"/parameters key {key} is not documented in docs/checkpoint-format.md")
    for key in ("contact.mu_static", "contact.mu_dynamic", "body.gravity"):
        check(key in f["parameters"].attrs, f"/parameters should hold {key}")

with h5py.File("example_end.h5", "r") as f:
    check(f["particles/all/position/value"].shape[1:] == (2, 3), "the document's example should run")

if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
print("layout as documented")
EOF

# The XDMF sidecars are well-formed XML whatever legal name the file has: a "--" in a comment
# and an unescaped "&" or "<" in a DataItem made ParaView read no points.
odd='run--1&b<c'
"$BIN/shear" -q --in "$EXAMPLES/../data/prepared/quick-sheared.h5" --out "$odd.h5" --steps 2 >/dev/null
"$BIN/analyze-contacts" -q --in "$odd.h5" --network "$odd-net.h5" >/dev/null
"$PYTHON" - "$odd" <<'PY'
import sys
import xml.etree.ElementTree as ET

stem = sys.argv[1]
for sidecar, h5 in ((stem + ".xdmf", stem + ".h5"), (stem + "-net.xdmf", stem + "-net.h5")):
    items = [e.text.strip() for e in ET.parse(sidecar).iter("DataItem") if e.get("Format") == "HDF"]
    assert items and all(t.startswith(h5 + ":/") for t in items), f"{sidecar}: DataItems do not name {h5}: {items[:2]}"
print("sidecars of an odd file name are XML naming the file")
PY

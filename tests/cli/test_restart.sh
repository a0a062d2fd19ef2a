#!/bin/bash
# Restart through the tool: shear for 2N steps in one go, or N steps, then N more from the
# checkpoint it wrote. The second run gets its configuration only from the checkpoint's
# /parameters, so this also checks that everything the physics needs is stored there. The
# two end states must agree bit for bit in every dataset.
set -euo pipefail

"$PYTHON" "$EXAMPLES/bonded_pack_scene.py" --out scene.h5 >/dev/null
# Let the packing fall onto the sliding base first, so the checkpoint holds real history.
# Settings given on the command line here must travel on through /parameters.
"$BIN/shear" -q --in scene.h5 --out start.h5 --steps 3500 --time.dt_fraction 0.08 --damping.viscous 0.5
"$BIN/shear" -q --in start.h5 --out straight.h5 --steps 1000
"$BIN/shear" -q --in start.h5 --out mid.h5 --steps 500
"$BIN/shear" -q --in mid.h5 --out restarted.h5 --steps 500

"$PYTHON" - <<'EOF'
import sys

import h5py
import numpy as np

failures = []

def datasets(f):
    out = {}
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and not name.startswith("gouge/provenance"):
            out[name] = obj
    f.visititems(visit)
    return out

with h5py.File("mid.h5", "r") as f:
    sliding = int(f["gouge/contacts/sliding"][()].sum()) + int(f["gouge/wall_contacts/sliding"][()].sum())
    springs = np.abs(f["gouge/contacts/spring"][()]).sum(axis=1)
    if f["gouge/contacts/ids"].shape[0] < 100 or sliding == 0 or np.count_nonzero(springs) < 50:
        failures.append(f"mid.h5 should hold a dense packing with sliding contacts "
                        f"({f['gouge/contacts/ids'].shape[0]} contacts, {sliding} sliding)")
    if f["connectivity/bonds"].shape[0] == 0:
        failures.append("mid.h5 should hold bonds")

with h5py.File("straight.h5", "r") as a, h5py.File("restarted.h5", "r") as b:
    da, db = datasets(a), datasets(b)
    if sorted(da) != sorted(db):
        failures.append(f"dataset lists differ: {sorted(set(da) ^ set(db))}")
    for name in sorted(set(da) & set(db)):
        x, y = da[name][()], db[name][()]
        if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
            failures.append(f"{name} differs between the straight and the restarted run")
    for group in ("gouge/state", "parameters", "particles/all/box"):
        ga, gb = dict(a[group].attrs), dict(b[group].attrs)
        if sorted(ga) != sorted(gb) or any(np.asarray(ga[k]).tobytes() != np.asarray(gb[k]).tobytes() for k in ga):
            failures.append(f"attributes of /{group} differ")
    for key, value in (("time.dt_fraction", "0.08"), ("damping.viscous", "0.5")):
        stored = b["parameters"].attrs[key]
        if (stored.decode() if isinstance(stored, bytes) else str(stored)) != value:
            failures.append(f"restarted.h5 /parameters {key} = {stored!r}, expected {value}")
    if int(a["gouge/state"].attrs["step"]) != 4500:
        failures.append(f"straight run ends at step {a['gouge/state'].attrs['step']}, expected 4500")

if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
print("restart through the tool: identical end states")
EOF

#!/bin/bash
# The tiny preset packs, then shears through at least one large slip; the servo holds the
# normal stress; the outputs carry provenance back to the pack run.
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 3 --out packed.h5 -q > pack.txt
grep -q "packing fraction" pack.txt
"$BIN/shear" --in packed.h5 --out end.h5 --duration 3 --drive.velocity 0.04 --series series.h5 \
  --output.stop_after_events 1 -q > shear.txt
cat shear.txt
grep -q "^stopped: events" shear.txt   # it reached a large slip before the 3 t0 ran out
$PYTHON - <<'PY'
import hashlib, h5py, numpy as np
s = h5py.File("series.h5", "r")
large = s["gouge/slip_events/large"][...].astype(bool)
drop = s["gouge/slip_events/drop"][...]
assert large.sum() >= 1, "no large slip event recorded"
assert (drop[large] >= 0.04).all(), drop
# Servo: over the run the normal stress stays at the 6000 target: mean within 1 %, rms
# deviation below 5 % (slips shake it; the stated tolerance is in docs/calibration.md).
t = s["observables/normal_stress/time"][...]
sigma = s["observables/normal_stress/value"][...][t > 0.1]
err = sigma / 6000.0 - 1.0
print(f"servo: mean error {err.mean():.4f}, rms {err.std():.4f}")
assert abs(err.mean()) < 0.01 and err.std() < 0.05
# Provenance: end.h5 names packed.h5 with its SHA-256, and that file's own provenance says pack.
e = h5py.File("end.h5", "r")
parent = e["gouge/provenance/parents/0"]
assert parent.attrs["path"].decode() == "packed.h5"
assert parent.attrs["sha256"].decode() == hashlib.sha256(open("packed.h5", "rb").read()).hexdigest()
nested = parent["provenance"][()].decode()
assert "tool: pack" in nested and "--seed 3" in nested, nested
assert s["gouge/provenance"].attrs["tool"].decode() == "shear"
print("ok")
PY

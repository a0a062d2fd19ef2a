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

# Drive through a spring: in quasi-static shearing the spring force k (V t - x_row) carries
# the shear stress, tau A, up to the row's inertia and the layer's noise.
"$BIN/shear" --in end.h5 --out spring.h5 --duration 0.5 --drive.mode spring --drive.spring_stiffness 2e5 \
  --drive.velocity 0.04 --series spring_series.h5 -q > spring.txt
$PYTHON - <<'PY'
import h5py, numpy as np
s = h5py.File("spring_series.h5", "r")
t = s["observables/displacement/time"][...]
x = s["observables/displacement/value"][...]
tau = s["observables/shear_stress/value"][...]
end = h5py.File("spring.h5", "r")
t_end = end["gouge/state"].attrs["time"]
load = end["gouge/drive"].attrs["load_point"] - 0.04 * (t_end - t)  # the load point moves at V
area = 5.0 * 5.0
spring_force = 2e5 * (load - x)
late = t > t[0] + 0.25
ratio = spring_force[late].mean() / (tau[late].mean() * area)
print(f"spring force / (tau A) = {ratio:.4f}, row travel {x[-1] - x[0]:.5f}, load travel {load[-1] - load[0]:.5f}")
assert abs(ratio - 1.0) < 0.05, ratio
assert x[-1] > x[0], "the row must move forward"
PY

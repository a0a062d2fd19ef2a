#!/bin/bash
# Defect 11: free mode (a scene without a driven group, here the two-sphere example) writes what
# it is asked for: the series (energies, momenta, contacts, with units), the rolling restart
# and the checkpoint times, each with the time step; an interrupted run resumes to the same
# bytes as a straight one; the options that need a sheared layer are refused, not dropped.
set -euo pipefail
"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out scene.h5 --speed 0.1 --restitution 0.7 >/dev/null

"$BIN/shear" -q --in scene.h5 --out end.h5 --duration 1.5 --series s.h5 --output.series_every 0.001 \
  --output.checkpoint_every 0.5 --output.checkpoint_times 0.5,1.2 > log.txt
for f in end.h5 s.h5 end.restart.h5 end.t0.5.h5 end.t1.2.h5; do
  [ -f $f ] || { echo "free mode did not write $f"; cat log.txt; exit 1; }
done
grep -q "wrote end.t0.5.h5" log.txt || { echo "the report should list the scheduled checkpoints"; exit 1; }

"$PYTHON" - <<'EOF'
import sys
import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)
def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)

with h5py.File("scene.h5", "r") as f:
    m = f["particles/all/mass"][()]
    v0 = f["particles/all/velocity"][()]
    e = float(text(f["parameters"].attrs["contact.restitution"]))
ke0 = 0.5 * np.sum(m[:, None] * v0**2)

with h5py.File("s.h5", "r") as f:
    obs = f["observables"]
    units = {"kinetic_energy": "M0 L0^2/t0^2", "translational_kinetic_energy": "M0 L0^2/t0^2",
             "rotational_kinetic_energy": "M0 L0^2/t0^2", "total_energy": "M0 L0^2/t0^2",
             "momentum_x": "M0 L0/t0", "momentum_y": "M0 L0/t0", "momentum_z": "M0 L0/t0",
             "angular_momentum_x": "M0 L0^2/t0", "angular_momentum_y": "M0 L0^2/t0",
             "angular_momentum_z": "M0 L0^2/t0", "contacts": None, "wall_contacts": None}
    for name, unit in units.items():
        check(name in obs, f"series lacks {name}")
        if name in obs and unit:
            got = text(obs[name + "/value"].attrs.get("unit", b""))
            check(got == unit, f"{name}: unit {got!r}, expected {unit!r}")
    t = obs["kinetic_energy/time"][()]
    ke = obs["kinetic_energy/value"][()]
    contacts = obs["contacts/value"][()]
    px = obs["momentum_x/value"][()]
    lz = obs["angular_momentum_z/value"][()]
    spacing = np.diff(t)
    check(len(t) > 1000 and np.allclose(spacing, spacing[0], rtol=1e-9) and abs(spacing[0] - 0.001) < 0.0005,
          f"{len(t)} samples, spacing {spacing[0] if len(t) > 1 else 0}: expected one every 0.001 (whole steps)")
    check(t[0] == 0 and 1.5 - t[-1] < spacing[0] * 1.0001, f"samples from 0 to the end, got {t[0]}..{t[-1]}")
    check(abs(ke[0] - ke0) < 1e-12 * ke0, f"initial kinetic energy {ke[0]} != {ke0}")
    check(contacts.max() == 1 and contacts[0] == 0 and contacts[-1] == 0, "the collision should show as one contact")
    hit = t[np.argmax(contacts)]
    check(0.95 < hit < 1.05, f"contact at t = {hit}, expected about 1")
    # About e^2 of it is left after the impact (the default dashpot is first order in dt: a few
    # per cent at this step, tests/cli/test_two_spheres.sh and docs/accuracy.md).
    check(abs(ke[-1] / ke0 - e * e) < 0.1 * e * e, f"kinetic energy after/before {ke[-1] / ke0:.5f}, e^2 = {e * e}")
    check(np.abs(px).max() < 1e-12, "momentum must stay zero (head-on, equal and opposite)")
    check(np.abs(lz - lz[0]).max() < 1e-12, "angular momentum must be conserved")
    check(np.all(obs["rotational_kinetic_energy/value"][()] == 0), "a head-on frictionless impact turns nothing")

with h5py.File("end.h5", "r") as f:
    dt = float(f["gouge/state"].attrs["dt"])
    v_end = f["particles/all/velocity/value"][-1]
ke_end = 0.5 * np.sum(m[:, None] * v_end**2)
check(abs(ke[-1] - ke_end) <= 1e-12 * ke_end, f"the last sample's kinetic energy {ke[-1]} is not the end state's {ke_end}")
for name, time in (("end.t0.5.h5", 0.5), ("end.t1.2.h5", 1.2), ("end.restart.h5", 1.5)):
    with h5py.File(name, "r") as f:
        st = f["gouge/state"].attrs
        check("dt" in st and float(st["dt"]) == dt, f"{name}: no /gouge/state@dt equal to the run's {dt}")
        check(abs(float(st["time"]) - time) < dt, f"{name}: time {float(st['time'])}, expected {time}")
with h5py.File("end.restart.h5", "r") as f:
    check("observables/kinetic_energy" in f, "the restart should carry the series so far")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
print("free mode: series, restart and checkpoint times written, with units and dt")
EOF

# The options only a sheared layer has are refused, naming the reason.
for opt in "--output.stick_fraction 0.7" "--output.stop_after_events 1"; do
  set +e
  "$BIN/shear" -q --in scene.h5 --out x.h5 --duration 0.1 $opt 2> err.txt
  status=$?
  set -e
  [ $status = 2 ] || { echo "$opt in free mode: exit $status, expected 2"; cat err.txt; exit 1; }
  grep -q "free mode" err.txt || { echo "$opt: the message should say free mode"; cat err.txt; exit 1; }
  [ ! -e x.h5 ] || { echo "$opt: an output was left"; exit 1; }
done
echo "free mode refuses the stick-phase and slip options"

# Resume: interrupt a longer run after its first restart, continue it with --resume true, and
# the end state and the series equal a straight run's byte for byte.
args=(--in ../scene.h5 --out run.h5 --series run-s.h5 --duration 6 --time.dt_fraction 0.005
      --output.checkpoint_every 1 --resume true)
mkdir straight interrupted
(cd straight && "$BIN/shear" "${args[@]}" >/dev/null 2>&1)
(cd interrupted && exec "$BIN/shear" "${args[@]}" >/dev/null 2>&1) &
pid=$!
for _ in $(seq 600); do [ -e interrupted/run.restart.h5 ] && break; kill -0 $pid 2>/dev/null || break; sleep 0.05; done
kill -INT $pid 2>/dev/null || { echo "the run ended before it could be interrupted"; exit 1; }
set +e
wait $pid
status=$?
set -e
[ $status = 130 ] || { echo "an interrupted free run exited $status, expected 130"; exit 1; }
[ ! -e interrupted/run.h5 ] && [ ! -e interrupted/run-s.h5 ] || { echo "an interrupted run left its outputs"; exit 1; }
(cd interrupted && "$BIN/shear" "${args[@]}" > log 2>&1)
grep -q "resuming from run.restart.h5" interrupted/log || { echo "did not resume"; cat interrupted/log; exit 1; }
cmp straight/run.h5 interrupted/run.h5
cmp straight/run-s.h5 interrupted/run-s.h5
echo "free mode: resumed at $(sed -n 's/resuming from run.restart.h5 at //p' interrupted/log), end state and series identical"

# A gouge scene with its drive off and no servo runs freely, but its driven row is held: it
# used to go on at the velocity the checkpoint stored, shearing and lifting the block.
"$BIN/shear" -q --in "$EXAMPLES/../data/prepared/quick-sheared.h5" --out held.h5 --duration 0.01 \
  --drive.mode off --servo.enabled false >/dev/null
"$PYTHON" - "$EXAMPLES/../data/prepared/quick-sheared.h5" <<'PY'
import sys
import h5py
import numpy as np

def driven_rows(path):
    with h5py.File(path, "r") as f:
        a = f["particles/all"]
        value = lambda k: a[k]["value"][-1] if isinstance(a[k], h5py.Group) else a[k][()]
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in a["group"].attrs["names"]]
        top = value("group") == names.index("driver_top")
        order = np.argsort(value("id")[top])
        return value("position")[top][order], value("velocity")[top][order]

x0, v0 = driven_rows(sys.argv[1])
x1, v1 = driven_rows("held.h5")
assert np.abs(v0).max() > 0, "the prepared state's driven row should be moving"
assert np.all(v1 == 0), f"the driven row still moves: {np.abs(v1).max()}"
assert np.all(x1 == x0), f"the driven row moved by {np.abs(x1 - x0).max()}"
print("free mode of a gouge scene with the drive off: the driven row is held at rest")
PY

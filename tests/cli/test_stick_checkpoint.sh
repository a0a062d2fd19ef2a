#!/bin/bash
# Stick-phase checkpoints are replayed from a thinned set of snapshots: the checkpoint lands on
# the step nearest the requested fraction of its phase, and continuing it with shear gives
# bit for bit the state the original run had at the same step.
set -euo pipefail
"$BIN/pack" --config "$EXAMPLES/../data/scenes/tiny.ini" --seed 3 --out packed.h5 -q
args=(--in packed.h5 --duration 4 --drive.velocity 0.04 --output.stop_after_events 2 -q)
"$BIN/shear" "${args[@]}" --out run.h5 --output.stick_fraction 0.7 > run.txt
[ -e run.stick01.h5 ] || { echo "no stick checkpoint"; cat run.txt; exit 1; }
# The step 1000 steps after the stick checkpoint, as an absolute time (exactly on a step).
read -r t_check later <<<"$("$PYTHON" - <<'PY'
import h5py
f = h5py.File("run.stick01.h5", "r")
g = f["gouge/stick"].attrs
t, start, onset = float(g["time"]), float(g["stick_start"]), float(g["slip_onset"])
target = start + 0.7 * (onset - start)
print(t, t + 0.01)
assert abs(t - target) < 1e-3, (t, target)
PY
)"
# The original run again, with a checkpoint at that later time; and the stick checkpoint continued.
"$BIN/shear" "${args[@]}" --out again.h5 --output.checkpoint_times "$later" > again.txt
steps=$("$PYTHON" -c "
import h5py
a = h5py.File('again.t$later.h5', 'r')['gouge/state'].attrs['step']
b = h5py.File('run.stick01.h5', 'r')['gouge/state'].attrs['step']
print(int(a) - int(b))")
"$BIN/shear" --in run.stick01.h5 --out continued.h5 --steps "$steps" -q > /dev/null
for d in position velocity angular_velocity; do
  h5diff -q "again.t$later.h5" continued.h5 /particles/all/$d/value /particles/all/$d/value \
    || { echo "the replayed stick checkpoint does not continue the original run ($d)"; exit 1; }
done
echo "stick checkpoint at t = $t_check (0.7 of its phase); continued $steps steps it equals the original run bit for bit"

# Every checkpoint of a shearing run records the time step it integrated with (/gouge/state@dt):
# the end state, the stick-phase and scheduled checkpoints, and (below) restarts and frames.
"$BIN/shear" -q --in packed.h5 --out short.h5 --duration 0.025 --drive.velocity 0.04 \
  --output.checkpoint_every 0.01 --output.frame_every 0.01 >/dev/null
"$PYTHON" - "$later" <<'PY'
import sys
import h5py
later = sys.argv[1]
dts = {}
for name in ("run.h5", "run.stick01.h5", "again.h5", f"again.t{later}.h5", "continued.h5", "short.h5",
             "short.restart.h5", "short.frame00001.h5", "short.frame00002.h5"):
    attrs = h5py.File(name, "r")["gouge/state"].attrs
    if "dt" not in attrs:
        sys.exit(f"{name}: no /gouge/state@dt")
    dts[name] = float(attrs["dt"])
if len(set(dts.values())) != 1 or not list(dts.values())[0] > 0:
    sys.exit(f"the recorded time steps differ: {dts}")
print(f"every checkpoint records dt = {list(dts.values())[0]}")
PY

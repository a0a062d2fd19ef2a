#!/bin/bash
# perturb: with amplitude 0 it is shear, bit for bit; a perturbed run interrupted and resumed
# equals the straight one byte for byte; bad requests are refused with a clear message and
# leave nothing behind; clock-advance reads the runs back.
set -euo pipefail
cp "$EXAMPLES/../data/prepared/events/event1.h5" stick.h5

# 1. Amplitude 0 == shear from the same checkpoint for the same time.
"$BIN/shear" -q --in stick.h5 --out shear.h5 --series shear-series.h5 --duration 0.06
"$BIN/perturb" -q --in stick.h5 --out zero.h5 --series zero-series.h5 --amplitude 0 --max-duration 0.06 \
  --vibration.duration 0.05 > zero.log
for d in position velocity angular_velocity orientation force; do
  h5diff -q shear.h5 zero.h5 /particles/all/$d/value /particles/all/$d/value \
    || { echo "amplitude 0 differs from shear in $d"; exit 1; }
done
h5diff -q shear.h5 zero.h5 /gouge/contacts/spring /gouge/contacts/spring
for c in mu normal_stress coordination_number; do
  h5diff -q shear-series.h5 zero-series.h5 /observables/$c/value /observables/$c/value
done
echo "amplitude 0: end state and series identical to shear"

# 2. The vibration moves the base row, and the run records what it did.
"$BIN/perturb" -q --in stick.h5 --out shaken.h5 --series shaken-series.h5 --amplitude 1e-5 --max-duration 0.06 \
  --vibration.duration 0.05 > shaken.log
! h5diff -q zero.h5 shaken.h5 /particles/all/position/value /particles/all/position/value >/dev/null \
  || { echo "the vibration changed nothing"; exit 1; }
h5dump -a /gouge/perturbation/amplitude shaken-series.h5 | grep -q "1e-05"
h5dump -a /gouge/perturbation/stop_reason shaken.h5 | grep -q duration
echo "amplitude 1e-5: the state differs, the vibration and the stop reason are recorded"

# 3. Interrupted and resumed (SIGINT while the row is shaking) == straight, byte for byte, with
# the storage sorted every 500 steps (the resumed run continues from a restart stored in
# another order than its input, and sorts at the straight run's steps).
mkdir straight interrupted
args=(--in ../stick.h5 --out run.h5 --series run-series.h5 --amplitude 1e-5 --max-duration 0.12
      --vibration.duration 0.1 --output.checkpoint_every 0.02 --neighbor.sort_every 500 --resume true -q)
(cd straight && "$BIN/perturb" "${args[@]}" >/dev/null)
(cd interrupted && exec "$BIN/perturb" "${args[@]}" >/dev/null 2>&1) &
pid=$!
for _ in $(seq 600); do [ -e interrupted/run.restart.h5 ] && break; sleep 0.05; done
kill -INT $pid
status=0; wait $pid || status=$?
[ "$status" = 130 ] || { echo "SIGINT: exit $status, want 130"; exit 1; }
[ ! -e interrupted/run.h5 ] || { echo "an interrupted run left its --out"; exit 1; }
(cd interrupted && "$BIN/perturb" "${args[@]}" >/dev/null)
cmp straight/run.h5 interrupted/run.h5
cmp straight/run-series.h5 interrupted/run-series.h5
echo "interrupted mid-vibration and resumed: identical end state and series"

# 4. Refusals: exit status, one line, nothing written.
refuse() {  # refuse STATUS PATTERN ARGS...: perturb must fail with STATUS, say PATTERN, write nothing
  local want=$1 pattern=$2; shift 2
  rm -f bad.h5 bad-series.h5
  status=0; "$BIN/perturb" -q --out bad.h5 --series bad-series.h5 "$@" > bad.log 2>&1 || status=$?
  [ "$status" = "$want" ] || { echo "perturb $*: exit $status, want $want"; cat bad.log; exit 1; }
  grep -q -- "$pattern" bad.log || { echo "perturb $*: message lacks '$pattern'"; cat bad.log; exit 1; }
  [ ! -e bad.h5 ] && [ ! -e bad-series.h5 ] || { echo "perturb $*: wrote an output"; exit 1; }
  echo "refused ($status): $(head -c 150 bad.log)"
}
refuse 2 "must be >= 0" --in stick.h5 --amplitude -1e-6
refuse 2 "must be finite" --in stick.h5 --amplitude nan
refuse 2 "must be finite" --in stick.h5 --amplitude inf
refuse 2 "at most" --in stick.h5 --amplitude 1e-6 --frequency 5000
refuse 2 "after the run's end" --in stick.h5 --amplitude 1e-6 --max-duration 0.05 --vibration.duration 0.1
refuse 2 "at most" --in stick.h5 --amplitude 0.5
refuse 2 "before the checkpoint's time" --in stick.h5 --amplitude 1e-6 --vibration.start 1
refuse 2 "whole number of half periods" --in stick.h5 --amplitude 1e-6 --vibration.envelope flat --frequency 1234
refuse 2 "not both" --in stick.h5 --amplitude 1e-6 --vibration.start 48 --vibration.start_fraction 0.8
# vibration.start_fraction: t_v at that share of the reference stick phase (the refusal says where it would end).
refuse 2 "after the run's end" --in stick.h5 --amplitude 1e-6 --vibration.start_fraction 0.75 --max-duration 0.01
"$PYTHON" - <<'PY'
import h5py, re
a = h5py.File("stick.h5", "r")["gouge/stick"].attrs
t_v = float(a["stick_start"]) + 0.75 * (float(a["slip_onset"]) - float(a["stick_start"]))
said = float(re.search(r"ends at t = ([0-9.e+-]+)", open("bad.log").read()).group(1))
assert abs(said - (t_v + 0.1)) < 1e-9, (said, t_v + 0.1)
print(f"vibration.start_fraction 0.75: t_v = {t_v:.6f} from /gouge/stick")
PY
"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out two.h5 >/dev/null
refuse 1 "no group 'substrate_base'" --in two.h5 --amplitude 1e-6
refuse 1 "shaken.h5" --in stick.h5 --amplitude 1e-6 --modulus shaken.h5  # not a probe-modulus result

# 5. clock-advance refuses series that are not perturb's, and NaN in mu.
status=0; "$BIN/clock-advance" --reference shear-series.h5 --perturbed zero-series.h5 --out t.csv > ca.log 2>&1 || status=$?
[ "$status" = 1 ] && grep -q "not a perturb series" ca.log || { echo "clock-advance took a shear series"; cat ca.log; exit 1; }
"$PYTHON" - <<'PY'
import h5py, shutil
shutil.copy("zero-series.h5", "nan-series.h5")
with h5py.File("nan-series.h5", "r+") as f:
    f["observables/mu/value"][3] = float("nan")
PY
status=0; "$BIN/clock-advance" --reference nan-series.h5 --perturbed zero-series.h5 --out t.csv > ca.log 2>&1 || status=$?
[ "$status" = 1 ] && grep -q "nan-series.h5: mu or time is not finite" ca.log || { echo "NaN in mu accepted"; cat ca.log; exit 1; }
[ ! -e t.csv ]
"$PYTHON" - <<'PY'
import h5py, shutil
shutil.copy("nan-series.h5", "lost-series.h5")
with h5py.File("lost-series.h5", "r+") as f:
    f["observables/load_lost/value"][3] = 1.0  # the same NaN, where the layer had lost its load
PY
"$BIN/clock-advance" --reference lost-series.h5 > ca.log 2>&1 || { echo "NaN mu flagged load_lost refused"; cat ca.log; exit 1; }
echo "clock-advance: a shear series and NaN in mu are refused, naming the file; NaN where load_lost is read"

# 6. clock-advance end to end on series with a slip written into them (a copy of the amplitude-0
# series whose mu falls by the reference drop at a chosen time): the advance is the shift over
# T_rec, in the CSV and in the HDF5 table alike; every listed input is guarded.
"$PYTHON" - <<'PY'
import h5py, shutil
def with_slip(src, dst, at):
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as f:
        st = f["gouge/perturbation/reference"].attrs if "reference" in f["gouge/perturbation"] else None
        t = f["observables/mu/time"][()]
        mu = f["observables/mu/value"]
        peak = float(st["mu_peak"]) if st is not None and "mu_peak" in st else float(mu[0])
        drop = float(st["mu_drop"]) if st is not None and "mu_drop" in st else 0.1
        v = mu[()]
        for k in range(len(t)):  # at the peak, down by the whole drop in 0.005, up by half of it after 0.01
            v[k] = peak if t[k] < at else max(peak - drop, peak - drop * (t[k] - at) / 0.005)
            if t[k] > at + 0.01: v[k] = peak - drop / 2
        mu[...] = v
t0 = h5py.File("zero-series.h5", "r")["observables/mu/time"][0]
with_slip("zero-series.h5", "ref-slip.h5", t0 + 0.03)
with_slip("shaken-series.h5", "pert-slip.h5", t0 + 0.02)
PY
"$BIN/clock-advance" -q --reference ref-slip.h5 --perturbed pert-slip.h5 --out table.csv > ca.log
"$BIN/clock-advance" -q --reference ref-slip.h5 --perturbed pert-slip.h5 --out table.h5 > ca.log
"$BIN/inspect" table.h5 --json > table.json
"$PYTHON" - <<'PY'
import csv, h5py, re
rows = list(csv.DictReader(l for l in open("table.csv") if not l.startswith("#")))
units_line = next(l for l in open("table.csv") if l.startswith("# units:"))
named = set(re.findall(r"(\w+) \[[^\]]+\]", units_line))
assert set(rows[0]) <= named, ("columns without a unit in table.csv", set(rows[0]) - named)
assert len(rows) == 1, rows
with h5py.File("table.h5", "r") as f:
    T = f["clock_advance/recurrence_t0"][0]
    adv = f["clock_advance/clock_advance"][0]
    assert f["clock_advance/clock_advance"].attrs["unit"] == "1"
    assert f["clock_advance/file"][0].decode() == "pert-slip.h5"
    t_ref, t_pert = f["clock_advance/reference_slip_t0"][0], f["clock_advance/perturbed_slip_t0"][0]
assert abs(float(rows[0]["clock_advance"]) - adv) <= 1e-15 * abs(adv), (rows[0]["clock_advance"], adv)
assert abs((t_ref - t_pert) - 0.01) < 2e-3, (t_ref, t_pert)  # the slips were written 0.01 apart
assert abs(adv - (t_ref - t_pert) / T) < 1e-12
import json
r = json.load(open("table.json"))
assert r["kind"] == "clock-advance table" and r["table"]["rows"] == 1, r
assert r["table"]["columns"]["clock_advance"]["min"] == adv and r["table"]["columns"]["clock_advance"]["unit"] == "1", r
print(f"clock-advance: advance {adv:.5f} = ({t_ref:.4f} - {t_pert:.4f}) / {T:.3f} in CSV and HDF5")
PY
status=0; "$BIN/clock-advance" --reference ref-slip.h5 --perturbed pert-slip.h5 zero-series.h5 --out ./zero-series.h5 \
  > ca.log 2>&1 || status=$?
[ "$status" = 2 ] && grep -q "would write over the input" ca.log || { echo "clock-advance wrote over a listed input"; cat ca.log; exit 1; }
status=0; "$BIN/clock-advance" --reference ref-slip.h5 --perturbed pert-slip.h5 --out table.txt > ca.log 2>&1 || status=$?
[ "$status" = 2 ] && grep -q "csv or .h5" ca.log || { echo "clock-advance took --out table.txt"; cat ca.log; exit 1; }
echo "clock-advance: the second of two --perturbed inputs is guarded; --out must be .csv or .h5"

#!/bin/bash
# bin/probe-modulus on a packed tiny layer (short settings): RESULT.h5 holds bulk_modulus,
# shear_modulus, density and sound_speed as root attributes in model units, with units and
# provenance, the CSV says the same in SI; the input is never changed; settings that leave
# nothing to average are refused (issue 11 defect 14: relax_steps 1, 2, 10; defect 13:
# relax_steps 100 and ramp_time 1e-300), an unphysical result (here: "not relaxed" against an
# impossible limit) exits 3, a refused result, with one line naming the file, and a bound above its tolerance
# warns. No failed run leaves a file.
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 3 --out tiny.h5 -q >/dev/null
sum=$(sha256sum tiny.h5)
short=(--probe.relax_steps 1000 --probe.cycle_time 0.01)

"$BIN/probe-modulus" -q --in tiny.h5 "${short[@]}" --out result.h5 --csv result.csv >stdout.txt
cat stdout.txt
[ "$(wc -l <stdout.txt)" = 1 ] || { echo "expected a one-line summary"; exit 1; }
grep -Eq 'K [0-9.e+]+ \([0-9.]+ GPa\), G [0-9.e+]+ \([0-9.]+ GPa\)' stdout.txt || { echo "summary lacks K and G"; exit 1; }
[ "$(sha256sum tiny.h5)" = "$sum" ] || { echo "the input changed"; exit 1; }
ls | grep -q 'part-' && { echo "a temporary file was left behind"; exit 1; }

expect_refusal() {  # STATUS PATTERN DESCRIPTION ARGS...
  local want=$1 pattern=$2 what=$3 status=0 before err
  shift 3
  before=$(ls | sort)
  err=$("$BIN/probe-modulus" -q --in tiny.h5 "$@" 2>&1 >/dev/null) || status=$?
  [ "$status" = "$want" ] || { echo "$what: exit status $status, expected $want: $err"; exit 1; }
  [ "$(printf '%s\n' "$err" | wc -l)" = 1 ] || { echo "$what: expected one line on stderr: $err"; exit 1; }
  grep -Eiq -- "$pattern" <<<"$err" || { echo "$what: stderr does not match /$pattern/: $err"; exit 1; }
  [ "$(ls | sort)" = "$before" ] || { echo "$what: files changed"; exit 1; }
  [ "$(sha256sum tiny.h5)" = "$sum" ] || { echo "$what: the input changed"; exit 1; }
}
for n in 1 2 10 100; do
  expect_refusal 2 'relax_steps' "relax_steps $n" --probe.relax_steps "$n" --out r.h5
done
expect_refusal 2 'ramp_time.*steps' "ramp_time 1e-300" "${short[@]}" --probe.ramp_time 1e-300 --out r.h5
expect_refusal 2 'cycle_time.*steps' "cycle_time of 2 steps" --probe.relax_steps 1000 --probe.cycle_time 3e-5 --out r.h5
expect_refusal 3 'tiny\.h5.*not relaxed' "an impossible relaxation limit" "${short[@]}" \
  --probe.relax_tolerance 1e-12 --probe.relax_limit 1e-12 --out r.h5 --csv r.csv
expect_refusal 2 'input' "--out naming the input" "${short[@]}" --out ./tiny.h5
expect_refusal 2 'same file' "--csv equal to --out" "${short[@]}" --out r.h5 --csv r.h5
expect_refusal 2 'directory' "--out in a missing directory" "${short[@]}" --out nodir/r.h5

# A bound above its tolerance: a warning on stderr and in both outputs, exit 0.
"$BIN/probe-modulus" -q --in tiny.h5 "${short[@]}" --probe.linearity_tolerance 1e-12 --out warned.h5 \
  --csv warned.csv >/dev/null 2>warn.txt
grep -q 'warning: tiny.h5: G at amplitude' warn.txt || { echo "no linearity warning: $(cat warn.txt)"; exit 1; }
grep -q '^# warning: G at amplitude' warned.csv || { echo "the CSV does not carry the warning"; exit 1; }

# bin/inspect describes the result file: its kind and every quantity with its unit.
"$BIN/inspect" result.h5 --json >result.json
"$BIN/inspect" result.h5 >result.txt
grep -q '^kind: modulus probe$' result.txt && grep -q '^  bulk_modulus = ' result.txt ||
  { echo "inspect does not describe the probe result"; cat result.txt; exit 1; }

# Defect 9: SIGINT ends the probe with 130 and no outputs (it used to be ignored, exit 0).
"$BIN/probe-modulus" -q --in tiny.h5 --probe.relax_steps 5000000 --out late.h5 --csv late.csv >/dev/null 2>int.txt &
pid=$!
sleep 1
kill -INT $pid || { echo "the probe ended before SIGINT"; exit 1; }
status=0; wait $pid || status=$?
[ "$status" = 130 ] && grep -q 'stopped by signal 2; outputs not written' int.txt ||
  { echo "interrupted probe: status $status, $(cat int.txt)"; exit 1; }
[ ! -e late.h5 ] && [ ! -e late.csv ] || { echo "an interrupted probe left its outputs"; exit 1; }
# The input's sidecar (tiny.xdmf, written by pack) is protected as the input is.
expect_refusal 2 'tiny\.xdmf.*its sidecar' "--out naming the input's sidecar" "${short[@]}" --out tiny.xdmf

"$PYTHON" - <<'PYEOF'
import hashlib
import sys

import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)

import json
report = json.load(open("result.json"))
with h5py.File("result.h5", "r") as f:
    a = dict(f.attrs)
    units = {k: text(v) for k, v in f["units"].attrs.items()}
    check(report["kind"] == "modulus probe", f"inspect kind {report['kind']}")
    q = report.get("quantities", {})
    check(set(q) == set(units), "inspect lists every quantity of /units")
    check(all(q[k]["value"] == float(a[k]) and q[k]["unit"] == units[k] for k in q), "inspect values and units")
    for name in ["bulk_modulus", "shear_modulus", "density", "sound_speed"]:
        check(name in a, f"root attribute {name} missing")
        check(np.isfinite(a[name]) and a[name] > 0, f"{name} = {a.get(name)} should be positive")
        check(name in units, f"/units@{name} missing")
    check(units["bulk_modulus"].startswith("M0 / (L0 t0^2)"), "K in the model stress unit")
    check(np.isclose(a["sound_speed"], np.sqrt(a["bulk_modulus"] / a["density"]), rtol=1e-12), "c = sqrt(K / rho)")
    check(text(a["warnings"]) == "", "no warnings expected")
    c = f["probe/cycle"]
    for name in ["time", "applied_strain", "strain", "shear_stress", "boundary_shear_stress"]:
        check(name in c and "unit" in c[name].attrs, f"/probe/cycle/{name} with a unit")
    check(np.isclose(c["applied_strain"][()].max(), 8.6e-6, rtol=1e-9), "the cycle reaches gamma_max")
    check(abs(c["applied_strain"][-1]) < 1e-12, "the cycle ends where it started")
    check("probe/check_cycle" in f and "probe/control" in f and "probe/relaxation/mean_fn" in f,
          "check cycle, control and relaxation recorded")
    prov = f["gouge/provenance"]
    check(text(prov.attrs["tool"]) == "probe-modulus", "provenance names the tool")
    check(text(prov["parents/0"].attrs["sha256"]) == hashlib.sha256(open("tiny.h5", "rb").read()).hexdigest(),
          "provenance carries the input's hash")
with h5py.File("warned.h5", "r") as f:
    check("G at amplitude" in text(f.attrs["warnings"]), "the warning is stored in RESULT.h5")

rows = {}
for line in open("result.csv"):
    if line.startswith("#") or line.startswith("quantity,"):
        continue
    name, value, unit, si, si_unit = line.rstrip("\n").split(",")
    rows[name] = (float(value), unit, float(si), si_unit)
check(np.isclose(rows["bulk_modulus"][0], a["bulk_modulus"], rtol=1e-9), "CSV and HDF5 K agree")
check(np.isclose(rows["bulk_modulus"][2], a["bulk_modulus"] * 6666.666666666667e-9, rtol=1e-9) and
      rows["bulk_modulus"][3] == "GPa", "K in GPa")
check(np.isclose(rows["density"][2], a["density"] / 150e-6**3, rtol=1e-9), "rho in kg/m^3")
check(np.isclose(rows["sound_speed"][2], a["sound_speed"] * 150e-6, rtol=1e-9), "c in m/s")
check(any("parent: tiny.h5" in l for l in open("result.csv")), "the CSV header names the input")
print(f"K {a['bulk_modulus']:.4g}, G {a['shear_modulus']:.4g}, rho {a['density']:.4g}")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
PYEOF

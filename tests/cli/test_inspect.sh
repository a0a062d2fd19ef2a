#!/bin/bash
# bin/inspect on each kind of file the tools write: the text and the JSON agree with the file
# as h5py reads it (kind, clock, counts per group, box, parameters that differ from the
# defaults, series ranges and units, slip events, network, provenance); bad files and bad
# usage fail with one line.
set -euo pipefail
data="$EXAMPLES/../data"
cp "$data/prepared/quick-sheared.h5" sheared.h5
"$BIN/shear" -q --in sheared.h5 --out end.h5 --duration 0.01 --series series.h5 >/dev/null
"$BIN/analyze-contacts" -q --in end.h5 --network net.h5 >/dev/null
"$BIN/analyze-contacts" -q --in sheared.h5 end.h5 --out stats.h5 >/dev/null

"$BIN/inspect" end.h5 >end.txt
"$BIN/inspect" --in end.h5 >end2.txt
cmp -s end.txt end2.txt || { echo "inspect FILE and inspect --in FILE differ"; exit 1; }
cat end.txt
grep -q '^kind: checkpoint$' end.txt || { echo "end.h5 is not reported as a checkpoint"; exit 1; }
# The quick preset's stiffness differs from the built-in default.
grep -Eq '^  contact\.kn = 6e\+?0?7 \(default 3e\+?0?7\)$' end.txt || { echo "contact.kn is not listed as changed"; exit 1; }
grep -q '^provenance:' end.txt && grep -q 'tool: shear' end.txt || { echo "no provenance chain"; exit 1; }

for f in end.h5 series.h5 net.h5 stats.h5; do "$BIN/inspect" "$f" --json >"$f.json"; done
"$BIN/inspect" stats.h5 >stats.txt
grep -q '^kind: contact statistics$' stats.txt && grep -q '^  coordination \[1\]: ' stats.txt ||
  { echo "the contact-statistics table is not described"; cat stats.txt; exit 1; }
"$BIN/inspect" series.h5 >series.txt
grep -q '^kind: series$' series.txt && grep -q '^  mu \[1\]: ' series.txt || { echo "series not described"; cat series.txt; exit 1; }
grep -q '^  normal_stress \[M0/(L0 t0^2)\]: ' series.txt || { echo "series units missing"; cat series.txt; exit 1; }

"$PYTHON" - <<'PY'
import json, sys
import h5py, numpy as np

def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)

r = json.load(open("end.h5.json"))
with h5py.File("end.h5") as f:
    p = f["particles/all"]
    n = len(p["radius"])
    names = [x.decode() if isinstance(x, bytes) else x for x in p["group"].attrs["names"]]
    counts = {name: int(np.sum(p["group"][()] == k)) for k, name in enumerate(names)}
    edges = [float(e) for e in np.diag(p["box/edges/value"][-1])]
    step = int(f["gouge/state"].attrs["step"])
    contacts = len(f["gouge/contacts/ids"])
    tool = f["gouge/provenance"].attrs["tool"]
    tool = tool.decode() if isinstance(tool, bytes) else tool
if r["kind"] != "checkpoint" or r["particles"] != n: fail(f"kind/particles {r['kind']} {r['particles']} != {n}")
if r["groups"] != counts: fail(f"groups {r['groups']} != {counts}")
if r["box"]["edges"] != edges: fail(f"box {r['box']['edges']} != {edges}")
if r["step"] != step or r["contacts"] != contacts: fail("step or contacts differ")
if r["changed_parameters"]["contact.kn"]["value"] != "6e+07" and float(r["changed_parameters"]["contact.kn"]["value"]) != 6e7:
    fail("contact.kn not changed")
if r["provenance"]["tool"] != tool or not r["provenance"]["parents"]: fail("provenance")

s = json.load(open("series.h5.json"))
with h5py.File("series.h5") as f:
    mu = f["observables/mu/value"][()]
    t = f["observables/mu/time"][()]
    events = len(f["gouge/slip_events/t_start"]) if "gouge/slip_events" in f else 0
if s["kind"] != "series" or s["series"]["rows"] != len(mu): fail("series rows")
c = s["series"]["columns"]["mu"]
if c["min"] != float(mu.min()) or c["max"] != float(mu.max()): fail(f"mu range {c} vs {mu.min()} {mu.max()}")
if s["series"]["time"] != [float(t[0]), float(t[-1])]: fail("time range")
if events and len(s["slip_events"]["t_start"]) != events: fail("slip events")

w = json.load(open("net.h5.json"))
with h5py.File("net.h5") as f:
    nc = len(f["contact_network/fn"])
if w["kind"] != "network" or w["network"]["contacts"] != nc: fail("network contacts")
t = json.load(open("stats.h5.json"))
with h5py.File("stats.h5") as f:
    cn = f["contact_statistics/coordination"][()]
    unit = f["contact_statistics/mean_fn"].attrs["unit"]
    unit = unit.decode() if isinstance(unit, bytes) else unit
cols = t["table"]["columns"]
if t["kind"] != "contact statistics" or t["table"]["rows"] != 2: fail(f"stats kind/rows {t['kind']} {t['table']['rows']}")
if cols["coordination"]["min"] != float(cn.min()) or cols["coordination"]["max"] != float(cn.max()): fail("coordination range")
if cols["mean_fn"]["unit"] != unit: fail("mean_fn unit")
if len(t["provenance"]["parents"]) != 2: fail("stats provenance names both frames")
print("inspect JSON agrees with h5py")
PY

# pack records the time step it integrated with (/parameters keeps time.dt = 0).
"$BIN/pack" -q --config "$data/scenes/tiny.ini" --seed 5 --scene.gouge_particles 40 --out small.h5 >pack.txt
dt=$(sed -n 's/.*dt \([0-9.e+-]*\)).*/\1/p' pack.txt)
"$BIN/inspect" small.h5 --json >small.json
"$PYTHON" -c "
import json, sys
r = json.load(open('small.json'))
sys.exit(0 if abs(r.get('dt', 0) - float('$dt')) <= 1e-5 * float('$dt') else 'inspect dt %s, pack printed $dt' % r.get('dt'))"

# Failures: one line, the right status.
printf 'not hdf5\n' >notes.h5
status=0; "$BIN/inspect" notes.h5 2>err.txt >/dev/null || status=$?
[ "$status" = 1 ] && [ "$(wc -l <err.txt)" = 1 ] && grep -q 'notes\.h5' err.txt || { echo "bad file: $status $(cat err.txt)"; exit 1; }
status=0; "$BIN/inspect" 2>err.txt >/dev/null || status=$?
[ "$status" = 2 ] || { echo "no file: status $status"; exit 1; }
status=0; "$BIN/inspect" end.h5 series.h5 2>err.txt >/dev/null || status=$?
[ "$status" = 2 ] || { echo "two files: status $status"; exit 1; }
# The text outputs are named for what they are, not "not an HDF5 file".
"$BIN/analyze-contacts" -q --in end.h5 --out stats.csv
status=0; "$BIN/inspect" stats.csv 2>err.txt >/dev/null || status=$?
[ "$status" = 1 ] && grep -q 'stats.csv: a CSV table (text)' err.txt || { echo "CSV: status $status: $(cat err.txt)"; exit 1; }
status=0; "$BIN/inspect" end.xdmf 2>err.txt >/dev/null || status=$?
[ "$status" = 1 ] && grep -q 'end.xdmf: an XDMF sidecar (text)' err.txt || { echo "XDMF: status $status: $(cat err.txt)"; exit 1; }
echo "inspect checks passed"

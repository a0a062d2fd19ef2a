#!/bin/bash
# bin/analyze-contacts --in FRAME... --out TABLE: one row per frame; the counts agree with the
# contact history stored in each file (recomputed here with numpy: the same pairs, the
# coordination number as grain ends per grain, rattlers removed repeatedly), weak + strong =
# contacts and the split is the network's strong flag (fn >= mean fn); the histogram is a
# density; CSV and HDF5 tables agree; bad requests are refused before any work.
set -euo pipefail

"$PYTHON" "$EXAMPLES/bonded_pack_scene.py" --out scene.h5 >/dev/null
"$BIN/shear" -q --in scene.h5 --out a.h5 --steps 3000
"$BIN/shear" -q --in a.h5 --out b.h5 --steps 400
"$BIN/analyze-contacts" -q --in a.h5 b.h5 --groups grains --out table.csv
"$BIN/analyze-contacts" -q --in a.h5 b.h5 --groups grains --out table.h5
"$BIN/analyze-contacts" -q --in b.h5 --groups grains --network net-b.h5
ls | grep -q 'part-' && { echo "a temporary file was left behind"; exit 1; }

expect_refusal() {  # STATUS DESCRIPTION ARGS...
  local want=$1 what=$2 status=0
  shift 2
  local before err
  before=$(ls | sort)
  err=$("$BIN/analyze-contacts" "$@" 2>&1 >/dev/null) || status=$?
  [ "$status" = "$want" ] || { echo "$what: exit status $status, expected $want: $err"; exit 1; }
  [ "$(printf '%s\n' "$err" | wc -l)" = 1 ] || { echo "$what: expected one line on stderr: $err"; exit 1; }
  [ "$(ls | sort)" = "$before" ] || { echo "$what: files changed"; exit 1; }
}
expect_refusal 2 "--out naming an input" --in a.h5 b.h5 --out ./b.h5
expect_refusal 2 "--out of another kind" --in a.h5 --out table.txt
expect_refusal 2 "--network with two frames" --in a.h5 b.h5 --network n.h5
expect_refusal 2 "--out equal to --network" --in a.h5 --out n.h5 --network n.h5
expect_refusal 1 "a missing frame" --in a.h5 missing.h5 --out t2.csv
help=$("$BIN/analyze-contacts" --help)
grep -q "fewer than 2 contacts" <<<"$help" || { echo "--help does not state the rattler rule"; exit 1; }

"$PYTHON" - <<'PYEOF'
import sys

import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)

lines = open("table.csv").read().splitlines()
header = [l for l in lines if l.startswith("#")]
rows = [l.split(",") for l in lines if not l.startswith("#")]
names, rows = rows[0], rows[1:]
check(len(rows) == 2, f"expected 2 frames, got {len(rows)}")
check(any("units:" in l and "mean_fn [M0 L0 / t0^2" in l for l in header), "the CSV header should give units")
check(any("parent: a.h5" in l for l in header) and any("parent: b.h5" in l for l in header),
      "the provenance should name both frames")
table = {n: [r[k] for r in rows] for k, n in enumerate(names)}
check(table["file"] == ["a.h5", "b.h5"], "frames in the order given")

with h5py.File("table.h5", "r") as f:
    g = f["contact_statistics"]
    for n in names[1:]:
        if n.startswith("p_"):
            continue
        check(np.allclose(g[n][()], np.array(table[n], float), rtol=1e-9), f"{n}: CSV and HDF5 differ")
        check("unit" in g[n].attrs, f"{n} has no unit attribute")
    hist = g["fn_histogram"][()]
    edges = g["fn_bin_edges"][()]

for k, path in enumerate(["a.h5", "b.h5"]):
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        ids, group = p["id"][()], p["group"][()]
        grains = [text(n) for n in p["group"].attrs["names"]].index("grains")
        pairs = f["gouge/contacts/ids"][()]
        sliding = f["gouge/contacts/sliding"][()]
        time = f["particles/all/position/time"][-1]
    row = {int(i): n for n, i in enumerate(ids)}
    grain = group == grains
    sel = [(row[a], row[b]) for a, b in pairs if grain[row[a]] or grain[row[b]]]
    slid = [s for (a, b), s in zip(pairs, sliding) if grain[row[a]] or grain[row[b]]]
    ends = sum(int(grain[i]) + int(grain[j]) for i, j in sel)
    check(int(table["contacts"][k]) == len(sel), f"{path}: contacts {table['contacts'][k]} vs history {len(sel)}")
    check(len(sel) > 50, f"{path}: the test needs a packing with contacts, has {len(sel)}")
    check(np.isclose(float(table["coordination"][k]), ends / grain.sum()), f"{path}: coordination")
    check(np.isclose(float(table["time"][k]), time), f"{path}: time")
    check(np.isclose(float(table["sliding_fraction"][k]), np.mean(slid)), f"{path}: sliding fraction")
    # Rattlers: fewer than 2 contacts among non-rattlers, removed until none is left.
    n = len(ids)
    rattler = np.zeros(n, bool)
    while True:
        deg = np.zeros(n, int)
        for i, j in sel:
            if not rattler[i] and not rattler[j]:
                deg[i] += 1
                deg[j] += 1
        new = grain & ~rattler & (deg < 2)
        if not new.any():
            break
        rattler |= new
    kept = sum(int(grain[i]) + int(grain[j]) for i, j in sel if not rattler[i] and not rattler[j])
    check(int(table["rattlers"][k]) == rattler.sum(), f"{path}: rattlers {table['rattlers'][k]} vs {rattler.sum()}")
    check(np.isclose(float(table["coordination_no_rattlers"][k]), kept / (grain.sum() - rattler.sum())),
          f"{path}: coordination without rattlers")
    check(int(table["weak"][k]) + int(table["strong"][k]) == len(sel), f"{path}: weak + strong != contacts")
    w = np.diff(edges)
    over = int(table["histogram_overflow"][k])
    check(np.isclose(np.sum(hist[k] * w), 1 - over / len(sel)), f"{path}: the histogram is not a density")

with h5py.File("net-b.h5", "r") as f:
    strong = f["contact_network/strong"][()]
    fn = f["contact_network/fn"][()]
check(int(table["strong"][1]) == strong.sum(), "strong count differs from the network's strong flags")
check(np.isclose(float(table["mean_fn"][1]), fn.mean(), rtol=1e-9), "mean fn differs from the network's")
check(0 < int(table["weak"][1]) and 0 < int(table["strong"][1]), "both weak and strong contacts should exist")
print(f"frames: contacts {table['contacts']}, CN {table['coordination']}, rattlers {table['rattlers']}, "
      f"weak {table['weak']}, strong {table['strong']}")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
PYEOF

#!/bin/bash
# Defect 17: the tiny scene sheared at V = 0.4 (inertia number far above quasi-static) loses
# its load now and then. Those samples are flagged (load_lost), their mu is NaN, the slip
# detector builds no event from them (no "large slip" spanning the run with a drop of 10), and
# the run warns once on stderr and again in its summary, also about the inertia number.
set -euo pipefail
DURATION=${DURATION:-12}
"$BIN/pack" --config "$EXAMPLES/../data/scenes/tiny.ini" --seed 5 --out tiny.h5 -q >/dev/null
"$BIN/shear" -q --in tiny.h5 --out sheared.h5 --duration 0.2 --drive.velocity 0.4 >/dev/null
"$BIN/shear" --in sheared.h5 --out t2.h5 --duration "$DURATION" --series t2s.h5 > out.txt 2> err.txt

lost_warnings=$(grep -c "warning: .*the layer has lost its load" err.txt || true)
[ "$lost_warnings" = 1 ] || { echo "expected one load-lost warning on stderr, got $lost_warnings"; cat err.txt; exit 1; }
grep -q "warning: .*inertia number .* above 0.001" err.txt || { echo "no inertia-number warning on stderr"; exit 1; }
grep -q "^warning: the layer lost its load in [0-9]* of [0-9]* samples" out.txt \
  || { echo "the summary should say how often the load was lost"; cat out.txt; exit 1; }
grep -q "^warning: inertia number above 0.001 (quasi-static limit, GDR MiDi 2004)" out.txt \
  || { echo "the summary should warn about the inertia number"; cat out.txt; exit 1; }

"$PYTHON" - <<'EOF'
import sys
import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

with h5py.File("t2s.h5", "r") as f:
    obs = f["observables"]
    t = obs["mu/time"][()]
    mu = obs["mu/value"][()]
    sigma = obs["normal_stress/value"][()]
    lost = obs["load_lost/value"][()]
    inertia = obs["inertia_number/value"][()]
    target = 6000.0  # servo.normal_stress of tiny.ini
    ev = {k: f["gouge/slip_events/" + k][()] for k in ("t_start", "t_end", "drop")}
n_lost = int(lost.sum())
check(n_lost > 0, "the run should have lost its load in some samples (the case this guards)")
check(set(np.unique(lost)) <= {0.0, 1.0}, "load_lost is a 0/1 flag")
check(np.array_equal(np.isnan(mu), lost == 1), "mu must be NaN exactly where the load is lost")
check(np.all(sigma[lost == 1] < 0.5 * target), "flagged samples carry less than half the target stress")
check(np.all(sigma[lost == 0] >= 0.5 * target), "unflagged samples carry at least half the target stress")
check(np.all(np.isnan(inertia[lost == 1])), "the inertia number is undefined without load")
check(np.nanmax(inertia) > 1e-3, "V = 0.4 is far above the quasi-static range")
check(np.all(np.abs(mu[lost == 0]) < 2), f"mu of loaded samples within |mu| < 2 (max {np.nanmax(np.abs(mu)):.3g})")
lost_times = t[lost == 1]
for a, b, d in zip(ev["t_start"], ev["t_end"], ev["drop"]):
    check(np.isfinite(d) and d < 1.0, f"event {a:.3f}..{b:.3f}: drop {d}")
    inside = lost_times[(lost_times >= a) & (lost_times <= b)]
    check(len(inside) == 0, f"event {a:.3f}..{b:.3f} spans {len(inside)} samples without load")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
print(f"load lost in {n_lost} of {len(t)} samples; {len(ev['t_start'])} events, none across them")
EOF

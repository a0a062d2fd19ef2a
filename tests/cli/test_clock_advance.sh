#!/bin/bash
# clock-advance (early form) detects the slip events of a shear series again: with the run's
# own slip settings it finds exactly the large slips shear reported; a threshold above every
# drop leaves none; the first slip's undefined recurrence is NaN in the file and "-" in text; a
# file that is not a series is refused with its name.
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 3 --out packed.h5 -q > /dev/null
"$BIN/shear" --in packed.h5 --out end.h5 --duration 3 --drive.velocity 0.04 --series series.h5 \
  --output.stop_after_events 2 -q > shear.txt
"$BIN/clock-advance" --reference series.h5 > again.txt
cat again.txt
online=$(sed -n 's/^large slips: \([0-9]*\),.*/\1/p' shear.txt)
offline=$(sed -n 's/^large slips: \([0-9]*\),.*/\1/p' again.txt)
[ "$online" -ge 1 ] && [ "$online" = "$offline" ]
# The event rows themselves agree (same onset, end, drop).
diff <(grep -E '^[0-9]+ ' shear.txt) <(grep -E '^[0-9]+ ' again.txt)
"$BIN/clock-advance" --reference series.h5 --slip.large_drop 10 | grep -q '^large slips: 0,'
# The first large slip has no recurrence (nor has a microslip): NaN in the series' column, "-"
# in the text reports and in inspect, null in its JSON; never 0.
grep -Eq '^1 .* -$' shear.txt || { echo "shear: the first slip's recurrence is not '-'"; exit 1; }
grep -Eq '^1 .* -$' again.txt || { echo "clock-advance: the first slip's recurrence is not '-'"; exit 1; }
"$PYTHON" - <<'PY'
import h5py, math
e = h5py.File("series.h5", "r")["gouge/slip_events"]
rec, large = e["recurrence"][()], e["large"][()]
first = list(large).index(1)
assert math.isnan(rec[first]), f"first large slip's recurrence {rec[first]}, expected NaN"
assert all(math.isnan(r) for r, l in zip(rec, large) if not l), "a microslip has a recurrence"
assert all(r > 0 for k, (r, l) in enumerate(zip(rec, large)) if l and k > first), "a later recurrence is not > 0"
PY
"$BIN/inspect" series.h5 >inspect.txt
grep -A3 '^slip events' inspect.txt | grep -Eq ' -( |$)' || { echo "inspect: no '-' among the slip events"; exit 1; }
"$BIN/inspect" --json series.h5 >inspect.json
grep -q '"recurrence": \[null' inspect.json || { echo "inspect --json: the first recurrence is not null"; exit 1; }
if "$BIN/clock-advance" --reference packed.h5 2> err.txt; then exit 1; fi
grep -q "packed.h5: no /observables group" err.txt
echo ok

#!/bin/bash
# Every CSV the tools and the figure scripts write says the unit of each of its columns: a
# "# units:" comment line naming every column of the header row as "name [unit]" (a wildcard
# "p_* [1]" covers the histogram bins). Checked on analyze-contacts' table and on
# plot_friction.py's mu(t) and slip-event tables (make demo); clock-advance's table is checked
# in tests/cli/test_perturb.sh, where its inputs are made (probe-modulus' CSV has a unit column).
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 5 --out tiny.h5 -q >/dev/null
"$BIN/shear" -q --in tiny.h5 --out sheared.h5 --duration 0.2 --drive.velocity 0.4 --series series.h5 >/dev/null 2>&1
"$BIN/analyze-contacts" -q --in tiny.h5 sheared.h5 --out contacts.csv
"$PYTHON" "$EXAMPLES/../pipelines/plot_friction.py" series.h5 mu.png >/dev/null
[ -s mu-events.csv ] || { echo "plot_friction.py wrote no event table"; exit 1; }

"$PYTHON" - contacts.csv mu.csv mu-events.csv <<'PY'
import fnmatch, re, sys
failures = []
for path in sys.argv[1:]:
    lines = open(path).read().splitlines()
    units = [l for l in lines if l.startswith("# units:")]
    header = next(l for l in lines if not l.startswith("#")).split(",")
    if len(units) != 1:
        failures.append(f"{path}: {len(units)} '# units:' lines, expected 1")
        continue
    named = dict(re.findall(r"([A-Za-z_*][\w*]*) \[([^\]]+)\]", units[0]))
    missing = [c for c in header if not any(fnmatch.fnmatch(c, n) for n in named)]
    if missing:
        failures.append(f"{path}: no unit for {missing}")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("every column of", ", ".join(sys.argv[1:]), "has its unit")
PY

# --help gives the unit of every key that has one, in the bracket with the default
# ("[0.1 t0]"); these dimensional keys used to show a bare number.
missing=()
check_help_unit() {  # TOOL KEY UNIT
  "$BIN/$1" --help | tr -s ' \n' ' ' | grep -Eq -- "--$2 arg [^[]*\[[^] ]+ $3[] ]" || missing+=("$1 --$2 ($3)")
}
for k in amplitude null.jitter; do check_help_unit perturb "$k" L0; done
for k in vibration.duration vibration.start max-duration; do check_help_unit perturb "$k" t0; done
check_help_unit perturb frequency '1/t0'
for k in output.frame_every output.frame_start output.frame_end output.series_every duration; do
  check_help_unit shear "$k" t0
done
check_help_unit shear drive.velocity 'L0/t0'
check_help_unit probe-modulus probe.cycle_time t0
[ ${#missing[@]} = 0 ] || { echo "--help without the unit: ${missing[*]}"; exit 1; }
echo "--help gives the units"

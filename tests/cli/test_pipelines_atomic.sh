#!/bin/bash
# The plot scripts of pipelines/ write all their outputs or none, the make target last
# (pipelines/atomic_outputs.py). plot_friction.py used to write mu.png (the target of make demo)
# first and in place, then mu.csv and mu-events.csv: with a directory in place of mu.csv, or a
# full disk, it failed with mu.png written, so make saw the target made, and it left
# mu.csv.part-PID behind; plot_clock_advance.py and plot_fig2.py wrote their targets first too.
# Here, on small synthetic inputs, each multi-output script meets a directory in place of one of
# its outputs, and a full tmpfs at several amounts of room (root only): every run either
# succeeds with every output or fails with one line on stderr, exit 1, the outputs of the
# earlier run untouched and no temporary file left. Also: the fig3a title says what the table
# holds (it said "three reference events" for a one-event run).
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pipes="$EXAMPLES/../pipelines"

"$PYTHON" - <<'EOF'
import os
import h5py
import numpy as np

# A shear series (plot_friction.py).
with h5py.File("series.h5", "w") as f:
    t = np.linspace(0, 2, 400)
    for name, v in (("mu", 0.5 + 0.02 * np.sin(9 * t)), ("gouge_kinetic_energy", 1e-6 * (1 + t))):
        f[f"observables/{name}/time"] = t
        f[f"observables/{name}/value"] = v
    f["observables/mu/time"].attrs["unit"] = "t0"
    e = f.create_group("gouge/slip_events")
    for k, v in dict(t_start=[0.3, 1.0], t_end=[0.35, 1.1], mu_start=[0.52, 0.51], mu_end=[0.48, 0.5],
                     drop=[0.04, 0.01], ke_peak=[1e-5, 2e-6], recurrence=[0.7, 0.7]).items():
        e[k] = np.array(v)
    e["large"] = np.array([1, 0], dtype=np.int8)

# A clock-advance table of one event (plot_clock_advance.py fig3a).
cols = "file,event,direction,frequency_hz,duration_t0,strain,wavelength_L0,mean_diameter_L0," \
       "vibration_stick_fraction,clock_advance,delay_at_least,noise_floor,significant,threshold_strain"
with open("table.csv", "w") as f:
    f.write("# synthetic\n" + cols + "\n")
    for k, (strain, adv) in enumerate(((1e-7, 0.01), (1e-6, -0.02), (3e-6, 0.3), (5e-6, 0.3))):
        f.write(f"a{k}.h5,event1,y,1000,0.1,{strain},2.05,0.85,0.7,{adv},,0.05,"
                f"{'advance' if adv > 0.05 else 'no'},3e-6\n")

# The runs of fig2 (plot_fig2.py): two cases, two probes.
os.makedirs("run", exist_ok=True)
for case, amp in (("a0", 0.0), ("a1e-6", 1e-6)):
    with h5py.File(f"run/{case}.h5", "w") as f:
        p = f.create_group("gouge/perturbation")
        p.attrs.update(vibration_start=10.0, duration=0.1, strain=amp * 0.5 if amp else float("nan"), amplitude=amp)
        t = 10 + np.linspace(-0.02, 0.3, 100)
        f["observables/mu/time"] = t
        f["observables/mu/value"] = 0.5 + 0.01 * np.cos(t)
        f["observables/coordination_number/value"] = 4 + 0.1 * np.sin(t)
    with open(f"run/{case}-contacts.csv", "w") as f:
        f.write("time,contacts,weak,strong\n" + "".join(f"{10 + 0.01 * k},{3000 - k},{1900 - k},{1100}\n" for k in range(11)))
    os.makedirs(f"run/{case}-G", exist_ok=True)
    for k in (0, 5):
        with open(f"run/{case}-G/{k}.csv", "w") as f:
            f.write("quantity,value\nshear_modulus,%g\n" % (1000 + k))

# A reference run's slips and stick-phase checkpoints (select_events.py).
with h5py.File("scan.h5", "w") as f:
    e = f.create_group("gouge/slip_events")
    for k, v in dict(t_start=[5.0, 10.0], t_end=[5.1, 10.1], mu_start=[0.55, 0.55], mu_end=[0.45, 0.45],
                     drop=[0.1, 0.1]).items():
        e[k] = np.array(v)
for k, (t, onset) in enumerate(((3.5, 5.0), (8.5, 10.0))):
    with h5py.File(f"stick{k}.h5", "w") as f:
        f.create_group("gouge/stick").attrs.update(time=t, slip_onset=onset, recurrence=5.0, mu_drop=0.1, mu_peak=0.55)
EOF
[ -e table.csv ] || { echo "FAIL: could not write the synthetic inputs"; exit 1; }

# The scripts, each as a command writing into folder $1, with its outputs (the target first).
friction() { "$PYTHON" "$pipes/plot_friction.py" series.h5 "$1/mu.png"; }
friction_outputs="mu.png mu.csv mu-events.csv"
clock() { "$PYTHON" "$pipes/plot_clock_advance.py" fig3a table.csv "$1/fig3a.png"; }
clock_outputs="fig3a.png fig3a.pdf fig3a-points.csv"
fig2() { "$PYTHON" "$pipes/plot_fig2.py" --run run --cases a0 a1e-6 --probes 0 5 --out "$1"; }
fig2_outputs="fig2a.png $(for l in a b c d e f; do echo fig2$l.pdf fig2$l.csv; done; echo fig2b.png fig2c.png fig2d.png fig2e.png fig2f.png)"
selection() { "$PYTHON" "$pipes/select_events.py" scan.h5 stick0.h5 stick1.h5 --out "$1"; }
selection_outputs="events.csv event1.h5 event2.h5"

# temporaries DIR: files a failed or interrupted write left behind.
temporaries() { ls -A "$1" | grep -E 'part' ; }

# in_the_way NAME OUTPUT: an earlier run's outputs in ok/, then OUTPUT replaced by a directory.
in_the_way() {
  local name=$1 blocked=$2 outputs dir=way-$1-$2
  outputs=${name}_outputs
  mkdir -p "$dir"
  "$name" "$dir" > /dev/null 2>"$dir.err" || { fail "$name: first run failed: $(cat "$dir.err")"; return; }
  for o in ${!outputs}; do [ -s "$dir/$o" ] || fail "$name: no $o"; cp "$dir/$o" "$dir/$o.before"; done
  eval "size_$name=$(cat "$dir"/*.before | wc -c)"
  rm -f "$dir/$blocked" "$dir/$blocked.before" && mkdir "$dir/$blocked"
  touch -d '2000-01-01' "$dir"/*.before
  local status=0
  "$name" "$dir" > /dev/null 2>"$dir.err" || status=$?
  [ "$status" = 1 ] || fail "$name with a directory as $blocked: exit status $status, expected 1"
  [ "$(awk 'END { print NR }' "$dir.err")" = 1 ] || fail "$name with a directory as $blocked: stderr not one line: $(head -c 400 "$dir.err")"
  grep -q "$blocked" "$dir.err" || fail "$name: the message does not name $blocked: $(cat "$dir.err")"
  for o in ${!outputs}; do
    [ "$o" = "$blocked" ] && continue
    cmp -s "$dir/$o" "$dir/$o.before" || fail "$name with a directory as $blocked: $o was replaced"
  done
  [ -z "$(temporaries "$dir")" ] || fail "$name: temporary files left: $(temporaries "$dir")"
}
in_the_way friction mu.csv
in_the_way clock fig3a.pdf
in_the_way fig2 fig2f.csv
in_the_way selection events.csv

# The fig3a title names what was run (the table's one event), not the full figure's three.
grep -q '^# title: Fig. 3a: one reference event (event1), 1000 Hz, Y$' way-clock-fig3a.pdf/fig3a-points.csv.before ||
  fail "fig3a title: $(grep '^# title' way-clock-fig3a.pdf/fig3a-points.csv.before || echo none written)"

# A full disk, at several amounts of room: all outputs or none, nothing else left.
mkdir full
if ! mount -t tmpfs -o size=2m tmpfs full 2>/dev/null; then
  echo "SKIP: cannot mount a tmpfs here (needs root); the disk-full cases did not run"
else
  trap 'umount full 2>/dev/null' EXIT
  full_case() {
    local name=$1 room=$2 outputs=${1}_outputs
    rm -rf full/*
    dd if=/dev/zero of=full/filler bs=4k 2>/dev/null
    truncate -s "-$room" full/filler
    local status=0
    "$name" full > /dev/null 2>"full-$name-$room.err" || status=$?
    local present=0 missing=0
    for o in ${!outputs}; do if [ -e "full/$o" ]; then present=$((present + 1)); else missing=$((missing + 1)); fi; done
    if [ "$status" = 0 ]; then
      [ "$missing" = 0 ] || fail "$name, room $room: exit 0 with $missing outputs missing: $(ls full)"
    else
      [ "$status" = 1 ] || fail "$name, room $room: exit status $status"
      [ "$present" = 0 ] || fail "$name, room $room: failed (status $status) but left $present outputs: $(ls full)"
      [ "$(ls -A full)" = filler ] || fail "$name, room $room: files left on the full disk: $(ls -A full)"
      [ "$(awk 'END { print NR }' "full-$name-$room.err")" = 1 ] &&
        grep -q "no space left on $PWD/full while writing full/" "full-$name-$room.err" ||
        fail "$name, room $room: stderr does not say (in one line) that the disk is full: $(head -c 400 "full-$name-$room.err")"
    fi
  }
  # Room for the first few outputs, not all (sizes from the runs above).
  for name in friction clock fig2; do
    total=size_$name
    total=${!total}
    for fraction in 0.5 0.95; do
      full_case "$name" "$(awk "BEGIN { print int($total * $fraction / 4096) * 4096 }")"
    done
  done
  # Single-output scripts clean up too.
  rm -rf full/* && dd if=/dev/zero of=full/filler bs=4k 2>/dev/null; truncate -s -8192 full/filler
  "$PYTHON" "$pipes/plot_envelopes.py" full/env.png 2>/dev/null && fail "plot_envelopes.py: exit 0 on a full disk"
  [ "$(ls -A full)" = filler ] || fail "plot_envelopes.py on a full disk left: $(ls -A full)"
fi

[ "$failures" = 0 ] || exit 1
echo "every plot script wrote all its outputs or none"

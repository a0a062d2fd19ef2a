#!/bin/bash
# Defect 9 in the tools beyond shear (tests/cli/test_crash_safety.sh has shear and its restart):
# SIGINT or SIGTERM ends pack, probe-modulus and analyze-contacts with exit status 128 + signal,
# one line "stopped by signal N; outputs not written", and no output. probe-modulus and
# analyze-contacts used to ignore the signal (the front-end's handler only sets a flag) and
# exit 0.
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
data="$EXAMPLES/../data"
"$BIN/pack" --config "$data/scenes/tiny.ini" --seed 5 --scene.gouge_particles 60 --out tiny.h5 -q >/dev/null ||
  { echo "cannot pack"; exit 1; }

# interrupt NAME SIGNAL DELAY OUTPUTS COMMAND...: starts COMMAND, sends SIGNAL after DELAY s,
# and checks the status, the message and that none of OUTPUTS (a glob) exists.
interrupt() {
  local name=$1 sig=$2 delay=$3 outputs=$4
  shift 4
  "$@" >"$name.stdout" 2>"$name.stderr" &
  local pid=$! status=0
  sleep "$delay"
  kill -"$sig" $pid 2>/dev/null || { fail "$name: ended before SIG$sig came"; wait $pid; return; }
  wait $pid || status=$?
  local want=$((128 + $(kill -l "$sig")))
  [ "$status" = "$want" ] || fail "$name: exit status $status, expected $want: $(tail -c 300 "$name.stderr")"
  grep -q "stopped by signal $(kill -l "$sig"); outputs not written" "$name.stderr" ||
    fail "$name: no stop message: $(tail -c 300 "$name.stderr")"
  # shellcheck disable=SC2086
  local left
  left=$(ls -d $outputs 2>/dev/null)
  [ -z "$left" ] || fail "$name: an interrupted run left $left"
}

interrupt pack TERM 1 'packed*' "$BIN/pack" --config "$data/scenes/tiny.ini" --seed 5 --out packed.h5 -q
interrupt probe INT 1.5 'probe*.h5 probe*.csv' "$BIN/probe-modulus" --in tiny.h5 --probe.relax_steps 5000000 \
  --out probe.h5 --csv probe.csv -q
frames=()
for _ in $(seq 3000); do frames+=(tiny.h5); done
interrupt analyze TERM 1 'table*' "$BIN/analyze-contacts" --in "${frames[@]}" --out table.csv -q
ls | grep -q 'part-' && fail "temporary files left: $(ls | grep part-)"

echo "interrupt checks: $failures failed"
[ "$failures" = 0 ]

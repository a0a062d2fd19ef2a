#!/bin/bash
# Crash safety: shear is killed with SIGKILL at 20 random moments while it writes a rolling
# restart checkpoint every few steps. After every kill, each .h5 file in place loads (no
# truncated or half-valid file is ever left under a real name), and the newest restart file
# continues. SIGTERM and SIGINT end a run with exit status 128 + signal, its rolling restart
# written and no --out (so that make stops there and a rerun resumes).
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 5 --out packed.h5 -q >/dev/null
RANDOM=42
for k in $(seq 1 20); do
  "$BIN/shear" --in packed.h5 --out run.h5 --duration 5 --output.checkpoint_every 0.0005 -q >/dev/null 2>&1 &
  pid=$!
  sleep "0.$(( RANDOM % 9 + 1 ))$(( RANDOM % 10 ))"
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  for f in *.h5; do
    "$BIN/shear" --in "$f" --out check.h5 --steps 1 --drive.mode off --servo.enabled false -q >/dev/null \
      || { echo "kill $k: $f does not load"; exit 1; }
    rm -f check.h5 check.xdmf
  done
done
[ -f run.restart.h5 ] || { echo "no restart file was ever completed"; exit 1; }
# The newest complete checkpoint resumes the run. That run writes the same outputs (run.h5,
# run.restart.h5 and their .xdmf sidecars), so it removes every temporary part a killed
# writer left behind.
before=$(find . -maxdepth 1 -name '*.part-*' | wc -l)
# (The restart is an output of its run and never an input of one writing it: continue a copy.)
cp run.restart.h5 newest.h5
"$BIN/shear" --in newest.h5 --out run.h5 --duration 0.01 --output.checkpoint_every 0.005 -q > /dev/null
leftovers=$(find . -maxdepth 1 -name '*.part-*' | wc -l)
[ "$leftovers" = 0 ] || { echo "$leftovers stale .part files: a new run should have removed them"; ls *.part-*; exit 1; }
echo "20 kills: every .h5 in place loaded; $before temporary part(s) of killed runs, none after a new run"

for sig in TERM INT; do
  rm -f sig.h5 sig.restart.h5 sig-series.h5
  "$BIN/shear" --in packed.h5 --out sig.h5 --series sig-series.h5 --duration 50 --output.checkpoint_every 0.01 \
    -q > sig.txt 2>&1 &
  pid=$!
  for _ in $(seq 300); do [ -e sig.restart.h5 ] && break; sleep 0.1; done
  kill -$sig $pid
  status=0; wait $pid || status=$?
  want=$(( 128 + $(kill -l $sig) ))
  [ "$status" = "$want" ] || { echo "SIG$sig: exit status $status, want $want"; cat sig.txt; exit 1; }
  grep -q "stopped by signal" sig.txt || { echo "SIG$sig: no message"; cat sig.txt; exit 1; }
  [ ! -e sig.h5 ] && [ ! -e sig-series.h5 ] || { echo "SIG$sig: an interrupted run left its --out or --series"; exit 1; }
  "$BIN/shear" --in sig.restart.h5 --out check.h5 --steps 1 -q >/dev/null
  echo "SIG$sig: exit $status, no outputs, the restart file loads"
done

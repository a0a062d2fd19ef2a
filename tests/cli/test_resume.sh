#!/bin/bash
# Resuming an interrupted shear run: kill it (SIGKILL, and SIGINT) after it wrote a rolling
# restart, run the same command again with --resume true, and the end state and the time series
# must equal an uninterrupted run's byte for byte (same relative paths, so even the provenance
# agrees). A restart written by another run (other duration) must not be used.
set -euo pipefail
cp "$EXAMPLES/../data/prepared/quick-sheared.h5" start.h5
# The storage is sorted every 500 steps, so the resumed run continues across sorts (the order
# of its force sums follows the storage, which its restart file holds as it was).
args=(--in ../start.h5 --out run.h5 --series run-series.h5 --duration 0.3 --output.checkpoint_every 0.05
      --neighbor.sort_every 500 --resume true)
run() { (cd "$1" && exec "$BIN/shear" "${args[@]}"); }  # run DIR: the same command in DIR
wait_for() {  # wait_for FILE PID: until FILE exists (or the run ended)
  for _ in $(seq 600); do [ -e "$1" ] && return 0; kill -0 "$2" 2>/dev/null || return 0; sleep 0.1; done
}
mkdir straight killed interrupted other
run straight >/dev/null 2>&1

for sig in KILL INT; do
  dir=$([ $sig = KILL ] && echo killed || echo interrupted)
  # Started directly (exec, no shell function around it) so that $! is the shear process.
  (cd $dir && exec "$BIN/shear" "${args[@]}" >/dev/null 2>&1) &
  pid=$!
  wait_for $dir/run.restart.h5 $pid
  kill -$sig $pid 2>/dev/null || { echo "the $sig run ended before it could be interrupted"; exit 1; }
  wait $pid 2>/dev/null || true
  [ -e $dir/run.restart.h5 ] || { echo "no restart file after SIGKILL/SIGINT"; exit 1; }
  run $dir > $dir/log 2>&1
  grep -q "resuming from run.restart.h5" $dir/log || { echo "$dir: did not resume"; cat $dir/log; exit 1; }
  cmp straight/run.h5 $dir/run.h5
  cmp straight/run-series.h5 $dir/run-series.h5
  echo "$dir ($sig): resumed at $(sed -n 's/resuming from run.restart.h5 at //p' $dir/log), end state and series identical"
done

# A restart of a different run (duration 0.2) next to this run's output is left alone.
(cd other && "$BIN/shear" -q --in ../start.h5 --out run.h5 --duration 0.2 --output.checkpoint_every 0.05 >/dev/null)
rm other/run.h5
run other > other/log 2>&1
grep -q "not resuming from run.restart.h5: it continues another input or duration" other/log
! grep -q "resuming from run.restart.h5 at" other/log
cmp straight/run.h5 other/run.h5
echo "a restart of another run was not used"

# A restart written with other physics (another drive velocity) is not continued either.
(cd other && "$BIN/shear" -q --in ../start.h5 --out fast.h5 --duration 0.2 --output.checkpoint_every 0.05 \
   --drive.velocity 0.8 >/dev/null && rm fast.h5)
(cd other && "$BIN/shear" -q --in ../start.h5 --out fast.h5 --duration 0.2 --output.checkpoint_every 0.05 \
   --resume true > settings-log 2>&1)
grep -q "not resuming from fast.restart.h5: it was written with other settings" other/settings-log \
  || { echo "a restart with another drive velocity was continued"; cat other/settings-log; exit 1; }
echo "a restart written with other settings was not used"

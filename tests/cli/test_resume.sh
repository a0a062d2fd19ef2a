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

# The restart of a different run (duration 0.2) that finished, its output in place, is not
# continued: it is replaced.
(cd other && "$BIN/shear" -q --in ../start.h5 --out run.h5 --duration 0.2 --output.checkpoint_every 0.05 >/dev/null)
run other > other/log 2>&1
grep -q "not resuming from run.restart.h5: it continues another input or duration (that run finished)" other/log
! grep -q "resuming from run.restart.h5 at" other/log
cmp straight/run.h5 other/run.h5
echo "the restart of another run that finished was not used"

# The restart of a different run that did not finish (its output is not there) is progress:
# the command is refused (usage error) and the restart left as it was.
(cd other && "$BIN/shear" -q --in ../start.h5 --out cut.h5 --duration 0.2 --output.checkpoint_every 0.05 >/dev/null \
   && rm cut.h5)
before=$(sha256sum < other/cut.restart.h5)
status=0
(cd other && "$BIN/shear" -q --in ../start.h5 --out cut.h5 --duration 0.3 --output.checkpoint_every 0.05 \
   --resume true > cut-log 2>&1) || status=$?
[ $status = 2 ] || { echo "an unfinished restart of another run: exit $status, expected 2"; cat other/cut-log; exit 1; }
grep -q "cut.restart.h5 holds the unfinished run of another command: it continues another input or duration" other/cut-log \
  || { cat other/cut-log; exit 1; }
[ "$(sha256sum < other/cut.restart.h5)" = "$before" ] || { echo "the unfinished restart was changed"; exit 1; }
[ ! -e other/cut.h5 ] || { echo "the refused run wrote its output"; exit 1; }
echo "the unfinished restart of another run was kept and the command refused"

# A restart written with other physics (another drive velocity) is not continued either.
(cd other && "$BIN/shear" -q --in ../start.h5 --out fast.h5 --duration 0.2 --output.checkpoint_every 0.05 \
   --drive.velocity 0.8 >/dev/null)
(cd other && "$BIN/shear" -q --in ../start.h5 --out fast.h5 --duration 0.2 --output.checkpoint_every 0.05 \
   --resume true > settings-log 2>&1)
grep -q "not resuming from fast.restart.h5: it was written with other settings" other/settings-log \
  || { echo "a restart with another drive velocity was continued"; cat other/settings-log; exit 1; }
echo "a restart written with other settings was not used"

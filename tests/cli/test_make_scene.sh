#!/bin/bash
# SCENE names a preset (quick, paper). Any other value used to run the quick preset's events
# silently into runs/SCENE/ (`make -n fig3a SCENE=bogus` listed the perturb runs): make now stops
# while it reads the makefiles, with one line naming the value and the presets. SCENE unset,
# quick and paper are unchanged, and make help, make demo keep working (checked with -n: nothing
# runs).
set -euo pipefail
root="$EXAMPLES/.."
unset SCENE MAKEFLAGS MFLAGS
for bad in bogus Quick "quick paper" ""; do
  status=0
  make -n -C "$root" fig3a SCENE="$bad" > out.txt 2> err.txt || status=$?
  [ "$status" != 0 ] || { echo "SCENE='$bad': make -n fig3a exited 0"; exit 1; }
  [ "$(awk 'END { print NR }' err.txt)" = 1 ] || { echo "SCENE='$bad': not one line:"; cat err.txt; exit 1; }
  grep -q "SCENE '$bad' is not a preset; the presets: quick paper" err.txt || { echo "SCENE='$bad':"; cat err.txt; exit 1; }
  if grep -q perturb out.txt; then echo "SCENE='$bad': runs were listed"; exit 1; fi
done
for good in "" SCENE=quick SCENE=paper; do
  make -n -C "$root" fig3a $good > out.txt 2> err.txt || { echo "make -n fig3a $good failed:"; cat err.txt; exit 1; }
done
grep -q 'runs/paper/events' out.txt
make -s -C "$root" help > help.txt && grep -q "^make fig3a" help.txt
make -n -B -C "$root" demo > demo.txt && grep -q plot_friction.py demo.txt
make -n -C "$root" test > /dev/null
echo "SCENE other than quick or paper stops make with one line"

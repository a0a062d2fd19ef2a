#!/bin/bash
# The progress line (stderr, plain lines when not a terminal): the run's own elapsed time and
# an ETA that reads 0:00 at the end; --quiet leaves stderr empty.
set -euo pipefail
"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out good.h5 >/dev/null
"$BIN/shear" --in good.h5 --out a.h5 --duration 0.05 >/dev/null 2>progress.txt
cat progress.txt
grep -Eq '^step [0-9]+/[0-9]+ .* elapsed [0-9]+:[0-9]{2}  ETA 0:00' progress.txt ||
  { echo "no final progress line with elapsed time and ETA 0:00"; exit 1; }
"$BIN/shear" -q --in good.h5 --out b.h5 --duration 0.05 >/dev/null 2>quiet.txt
[ ! -s quiet.txt ] || { echo "-q printed on stderr: $(cat quiet.txt)"; exit 1; }
echo "progress checks passed"

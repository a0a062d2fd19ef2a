#!/bin/bash
# Same inputs and seed give byte-identical files; 1 and 2 threads give identical physics
# (positions, velocities, spins, forces, contact history); only provenance differs.
set -euo pipefail
scenes="$EXAMPLES/../data/scenes"
"$BIN/pack" --config "$scenes/tiny.ini" --seed 9 --out a.h5 -q >/dev/null
mkdir -p again && (cd again && "$BIN/pack" --config "$scenes/tiny.ini" --seed 9 --out a.h5 -q >/dev/null)
cmp a.h5 again/a.h5
"$BIN/shear" --in a.h5 --out one.h5 --duration 0.05 --run.threads 1 -q >/dev/null
"$BIN/shear" --in a.h5 --out two.h5 --duration 0.05 --run.threads 2 -q >/dev/null
# Asked for 2 threads but granted 1 by the runtime: the same physics, not missing forces.
OMP_THREAD_LIMIT=1 "$BIN/shear" --in a.h5 --out limited.h5 --duration 0.05 --run.threads 2 -q >/dev/null
for object in /particles /gouge/contacts /gouge/drive /gouge/state /connectivity; do
  h5diff one.h5 two.h5 "$object" "$object" || { echo "1 and 2 threads differ in $object"; exit 1; }
  h5diff one.h5 limited.h5 "$object" "$object" || { echo "OMP_THREAD_LIMIT=1 with 2 threads differs in $object"; exit 1; }
done
echo "identical files for the same seed; identical physics on 1 and 2 threads"

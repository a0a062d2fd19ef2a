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
# The scalar reference against the SIMD lanes (contacts, bonds, orientations) the default takes.
"$BIN/shear" --in a.h5 --out scalar.h5 --duration 0.05 --run.kernel scalar -q >/dev/null
lanes=""
for kernel in avx2 avx512; do
  if "$BIN/shear" --in a.h5 --out $kernel.h5 --duration 0.05 --run.kernel $kernel -q >/dev/null 2>&1; then
    lanes="$lanes $kernel"
  fi
done
for object in /particles /gouge/contacts /gouge/drive /gouge/state /connectivity; do
  h5diff one.h5 two.h5 "$object" "$object" || { echo "1 and 2 threads differ in $object"; exit 1; }
  h5diff one.h5 limited.h5 "$object" "$object" || { echo "OMP_THREAD_LIMIT=1 with 2 threads differs in $object"; exit 1; }
  for kernel in $lanes; do
    h5diff scalar.h5 $kernel.h5 "$object" "$object" || { echo "run.kernel $kernel differs from scalar in $object"; exit 1; }
  done
  h5diff scalar.h5 one.h5 "$object" "$object" || { echo "the default kernel differs from scalar in $object"; exit 1; }
done
echo "identical files for the same seed; identical physics on 1 and 2 threads and on the kernels (scalar$lanes)"

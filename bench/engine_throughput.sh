#!/bin/bash
# Engine throughput on the dense confined shear scene of bench/peers (about 10,000 spheres,
# linear law with tangential history, friction 0.5, top wall moving in X, periodic X and Z):
# median particle-steps/s of 5 runs for each thread count.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
STEPS=${STEPS:-2000}
work=runs/bench && mkdir -p $work
[ -f bench/peers/scene.csv ] || (cd bench/peers && $PY make_scene.py)
$PY bench/csv_to_scene.py bench/peers/scene.csv bench/peers/scene.json $work/dense.h5 >/dev/null
n=$($PY -c "import h5py;print(len(h5py.File('$work/dense.h5')['particles/all/radius']))")
# One row: the median loop rate (as LAMMPS' "Loop time": no start-up or file I/O) of 5 runs.
#   row THREADS ORIENTATIONS LABEL [shear options...]   (LABEL: extra words for the row, or "")
row() {
  local threads=$1 orientations=$2 label=$3 rates=() median
  shift 3
  for rep in 1 2 3 4 5; do
    rates+=($(bin/shear --in $work/dense.h5 --out $work/dense-end.h5 --steps $STEPS --run.threads $threads \
                --run.orientations $orientations -q "$@" | sed -n 's/.*s: \([0-9.e+]*\) particle-steps\/s.*/\1/p'))
  done
  median=$(printf '%s\n' "${rates[@]}" | sort -g | sed -n 3p)
  printf 'gouge-dem threads=%d orientations=%s%s particles=%d steps=%d median_particle_steps_per_s=%.4g (runs: %s)\n' \
    "$threads" "$orientations" "$label" "$n" "$STEPS" "$median" "$(printf '%.3g ' "${rates[@]}")"
}
# orientations=all integrates every sphere's orientation (the default); =bonded only where bonds
# read it, which is what the peers do (LAMMPS' and LIGGGHTS' spheres carry no orientation).
for orientations in ${ORIENTATIONS:-all bonded}; do
  for threads in ${THREADS:-1 2}; do row $threads $orientations ""; done
done
# Sampling as the peers' inputs do it (thermo at the first and last step; the rows above
# sample the series every 0.002 t0, the tool's default): the like-for-like comparison.
dt=$(bin/shear --in $work/dense.h5 --out $work/dense-end.h5 --steps 1 -q | sed -n 's/.*(dt \([0-9.e+-]*\),.*/\1/p')
for threads in ${THREADS:-1 2}; do
  row $threads bonded " sampling=as-peers" --output.series_every "$(echo "$STEPS * $dt" | bc -l)"
done
# Peak memory of one run, per particle (includes the program's fixed ~15 MB).
if [ -x /usr/bin/time ]; then
  kb=$( { /usr/bin/time -f '%M' bin/shear --in $work/dense.h5 --out $work/dense-end.h5 --steps 200 -q >/dev/null; } 2>&1 | tail -1)
  printf 'gouge-dem memory: max_rss_mb=%.1f bytes_per_particle=%.0f\n' "$(echo "$kb / 1024" | bc -l)" "$(echo "$kb * 1024 / $n" | bc -l)"
fi

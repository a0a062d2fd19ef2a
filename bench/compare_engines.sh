#!/bin/bash
# Old against new engine, side by side: CPU seconds (user + system) of the same runs with two
# builds, interleaved (old, new, old, new, ...) so that the machine's load hits both alike.
# Prints every run and the medians; only the ratio of medians measured this way counts.
#   bench/compare_engines.sh OLD_BIN_DIR NEW_BIN_DIR [REPEATS] [EXTRA NEW-ONLY OPTIONS]
# CLOCK=wall takes elapsed seconds instead (for runs on more than one thread); OPTIONS="..."
# passes options to both engines (e.g. "--run.threads 2").
# Runs: a perturbed run of the prepared event2 checkpoint (the figures' workload, quick
# preset, 0.1 t0 of vibration at 1000 Hz) and the dense 10,000-sphere bench scene (300 steps).
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=$2 repeats=${3:-5}
shift $(( $# >= 3 ? 3 : $# ))
extra=("$@")
work=${WORK:-runs/compare} && mkdir -p $work
PY=/usr/bin/python3
[ -f runs/bench/dense.h5 ] || { mkdir -p runs/bench && $PY bench/csv_to_scene.py bench/peers/scene.csv bench/peers/scene.json runs/bench/dense.h5 >/dev/null; }

cpu_seconds() {  # command...: user + system seconds of one run (elapsed with CLOCK=wall)
  if [ "${CLOCK:-cpu}" = wall ]; then
    /usr/bin/time -o $work/time.txt -f '%e 0' "$@" >/dev/null 2>&1
  else
    /usr/bin/time -o $work/time.txt -f '%U %S' "$@" >/dev/null 2>&1
  fi
  awk '{printf "%.3f", $1 + $2}' $work/time.txt
}
read -r -a both <<< "${OPTIONS:-}"
perturb() {  # BIN_DIR TAG [options]
  local bin=$1 tag=$2; shift 2
  cpu_seconds $bin/perturb --in data/prepared/events/event2.h5 --amplitude 5e-6 --frequency 1000 \
    --max-duration ${PERTURB_TIME:-0.15} --out $work/p-$tag.h5 --series $work/p-$tag-series.h5 -q "${both[@]}" "$@"
}
dense() {
  local bin=$1 tag=$2; shift 2
  cpu_seconds $bin/shear --in runs/bench/dense.h5 --out $work/d-$tag.h5 --steps ${DENSE_STEPS:-300} -q "${both[@]}" "$@"
}
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

for scene in perturb dense; do
  olds=() news=()
  for r in $(seq $repeats); do
    olds+=($($scene $old old))
    news+=($($scene $new new "${extra[@]}"))
  done
  mo=$(median "${olds[@]}") mn=$(median "${news[@]}")
  printf '%s: old %s s (runs %s), new %s s (runs %s), old/new %.3f\n' $scene $mo "${olds[*]}" $mn "${news[*]}" \
    "$(echo "$mo / $mn" | bc -l)"
done

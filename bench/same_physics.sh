#!/bin/bash
# Old and new engine give the same bits on the real workload: bin/shear on the prepared quick
# state and bin/perturb on the prepared event2 checkpoint, with both builds (and the new one on
# 1 and 2 threads and on each kernel), compared dataset by dataset with h5diff (exact): the
# end state's particles, contacts, drive and state, and the whole series. Provenance differs.
#   bench/same_physics.sh OLD_BIN_DIR NEW_BIN_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=$2
work=${WORK:-runs/same-physics} && mkdir -p $work
shear_time=${SHEAR_TIME:-0.3} perturb_time=${PERTURB_TIME:-0.15}

shear() {  # BIN TAG [options]
  local bin=$1 tag=$2; shift 2
  $bin/shear --in data/prepared/quick-sheared.h5 --out $work/s-$tag.h5 --series $work/s-$tag-series.h5 \
    --duration $shear_time -q "$@" >/dev/null
}
perturb() {
  local bin=$1 tag=$2; shift 2
  $bin/perturb --in data/prepared/events/event2.h5 --amplitude 5e-6 --frequency 1000 --max-duration $perturb_time \
    --out $work/p-$tag.h5 --series $work/p-$tag-series.h5 -q "$@" >/dev/null
}
same() {  # A B: the physics datasets of two end states and their series
  local a=$1 b=$2 object
  for object in /particles /gouge/contacts /gouge/wall_contacts /gouge/drive /gouge/state; do
    h5diff $work/$a.h5 $work/$b.h5 $object $object || { echo "$a and $b differ in $object"; exit 1; }
  done
  h5diff $work/$a-series.h5 $work/$b-series.h5 /observables /observables ||
    { echo "$a and $b differ in the series"; exit 1; }
}

shear $old old
perturb $old old
for variant in "auto 1" "auto 2" "scalar 1" "avx2 1"; do
  set -- $variant
  tag=$1-$2
  shear $new $tag --run.kernel $1 --run.threads $2
  perturb $new $tag --run.kernel $1 --run.threads $2
  same s-old s-$tag
  same p-old p-$tag
  echo "shear ${shear_time} t0 and perturb ${perturb_time} t0: old == new (run.kernel $1, $2 threads)"
done

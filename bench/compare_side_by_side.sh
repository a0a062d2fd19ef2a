#!/bin/bash
# Old against new engine on the dense bench scene, run at the same time: each round runs old on
# core 0 and new on core 1 side by side, then the other way round, one thread each. The round's
# ratio is the geometric mean of new/old over the two placements, so both builds see the same
# spell of the machine and a difference between its two cores cancels. Prints every round, then
# the median and quartiles of the rounds' ratios. Use it where alternating runs
# (compare_rates.sh) are too noisy: on this VM one command's runs drift by 30 % between minutes.
# Both cores must be otherwise idle: a third job on one of them biases every round.
#   bench/compare_side_by_side.sh OLD_BIN_DIR NEW_BIN_DIR [ROUNDS] [STEPS] [options for both...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: bench/compare_side_by_side.sh OLD_BIN_DIR NEW_BIN_DIR [ROUNDS] [STEPS] [options...]" >&2; exit 2; }
old=$1 new=$2 rounds=${3:-9} steps=${4:-1000}
shift $(( $# >= 4 ? 4 : $# ))
[ "$(nproc)" -ge 2 ] || { echo "compare_side_by_side.sh: needs two cores (taskset -c 0 and 1)" >&2; exit 2; }
work=${WORK:-runs/compare} && mkdir -p $work
[ -f runs/bench/dense.h5 ] || { mkdir -p runs/bench && /usr/bin/python3 bench/csv_to_scene.py bench/peers/scene.csv \
    bench/peers/scene.json runs/bench/dense.h5 >/dev/null; }
rate() {  # CORE BIN_DIR [options]: the loop rate (particle-steps/s) into $work/rate-CORE
  local core=$1 bin=$2; shift 2
  taskset -c $core $bin/shear --in runs/bench/dense.h5 --out $work/side-$core.h5 --steps $steps -q \
    --run.threads 1 "$@" | sed -n 's/.*s: \([0-9.e+]*\) particle-steps\/s.*/\1/p' > $work/rate-$core
}
ratios=()
for r in $(seq $rounds); do
  rate 0 $old "$@" & rate 1 $new "$@" & wait
  old0=$(cat $work/rate-0) new1=$(cat $work/rate-1)
  rate 0 $new "$@" & rate 1 $old "$@" & wait
  new0=$(cat $work/rate-0) old1=$(cat $work/rate-1)
  ratio=$(awk -v a=$old0 -v b=$new1 -v c=$new0 -v d=$old1 'BEGIN {printf "%.4f", sqrt((b / a) * (c / d))}')
  ratios+=($ratio)
  echo "round $r: new/old $ratio (old $old0 on core 0, $old1 on core 1; new $new1 on core 1, $new0 on core 0)"
done
printf '%s\n' "${ratios[@]}" | sort -g |
  awk '{a[NR]=$1} END {printf "side by side, %d rounds: new/old median %s (q1 %s, q3 %s)\n", NR, a[int((NR+1)/2)], a[int((NR+3)/4)], a[int((3*NR+3)/4)]}'

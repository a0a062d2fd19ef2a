#!/bin/bash
# Old against new engine on the dense bench scene: the loop rate (particle-steps/s, as
# LAMMPS' "Loop time") of runs alternating old, new, old, new, ..., the ratio of medians and the
# median (and quartiles) of the ratios within each back-to-back pair.
#   bench/compare_rates.sh OLD_BIN_DIR NEW_BIN_DIR [REPEATS] [STEPS] [options for both...]
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=$2 repeats=${3:-7} steps=${4:-1000}
shift $(( $# >= 4 ? 4 : $# ))
work=${WORK:-runs/compare} && mkdir -p $work
[ -f runs/bench/dense.h5 ] || { mkdir -p runs/bench && /usr/bin/python3 bench/csv_to_scene.py bench/peers/scene.csv \
    bench/peers/scene.json runs/bench/dense.h5 >/dev/null; }
rate() {  # BIN_DIR TAG [options]
  local bin=$1 tag=$2; shift 2
  $bin/shear --in runs/bench/dense.h5 --out $work/rate-$tag.h5 --steps $steps -q "$@" |
    sed -n 's/.*s: \([0-9.e+]*\) particle-steps\/s.*/\1/p'
}
olds=() news=()
for r in $(seq $repeats); do
  olds+=($(rate $old old "$@"))
  news+=($(rate $new new "$@"))
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
mo=$(median "${olds[@]}") mn=$(median "${news[@]}")
# The ratio within each old/new pair, taken back to back, is what a VM whose speed flips
# between runs disturbs least: its median and quartiles.
pair_ratios=()
for r in $(seq 0 $((repeats - 1))); do
  pair_ratios+=($(awk -v a=${news[$r]} -v b=${olds[$r]} 'BEGIN {printf "%.4f", a / b}'))
done
quartiles=$(printf '%s\n' "${pair_ratios[@]}" | sort -g |
  awk '{a[NR]=$1} END {printf "%s %s %s", a[int((NR+3)/4)], a[int((NR+1)/2)], a[int((3*NR+3)/4)]}')
read -r q1 pm q3 <<<"$quartiles"
printf 'dense rate: old %s (runs %s), new %s (runs %s), new/old %s; pair ratios median %s (q1 %s, q3 %s)\n' \
  $mo "${olds[*]}" $mn "${news[*]}" "$(awk -v a=$mn -v b=$mo 'BEGIN {printf "%.3f", a / b}')" $pm $q1 $q3

#!/bin/bash
# make bench-accuracy, quick-preset part. From the prepared sheared state (all runs from the
# same start): bin/shear at each time.dt_fraction for QUICK_TIME t0; twins of the preset's
# dt_fraction changed by a few 1e-12 (relative), whose scatter about it is the chaotic spread
# no smaller step can remove; and the preset's dt at a few neighbor.skin values, repeated, timed.
# Writes OUT/quick/*.h5, *.log and runs.txt (one line per run: name, role, dt_fraction, skin,
# wall, user+sys CPU and loop seconds); bench/accuracy/quick_events.py reads them.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-runs/accuracy}/quick
FRACTIONS=${FRACTIONS:-0.2 0.1 0.05 0.025 0.0125}
QUICK_TIME=${QUICK_TIME:-1.0}
TWINS=${TWINS:--2 -1 1 2}  # twins of the preset's dt: dt_fraction x (1 + k 1e-12)
SKINS=${SKINS:-0.05 0.1 0.2 0.3}
SKIN_TIME=${SKIN_TIME:-0.3}
SKIN_REPEATS=${SKIN_REPEATS:-3}
in=data/prepared/quick-sheared.h5
preset_fraction=$(sed -n 's/^dt_fraction *= *//p' data/scenes/quick.ini)
preset_skin=$(sed -n 's/^skin *= *//p' data/scenes/quick.ini)
rm -rf "$out" && mkdir -p "$out"
runs=$out/runs.txt
echo "# name role dt_fraction skin wall_s cpu_s loop_s (bin/shear from $in; $(git describe --always --dirty))" >"$runs"

run() {  # run NAME ROLE FRACTION SKIN DURATION
  local name=$1 role=$2 f=$3 skin=$4 duration=$5 t
  TIMEFORMAT='%R %U %S'
  t=$( { time bin/shear --in $in --out $out/$name.h5 --series $out/$name-series.h5 --duration "$duration" \
           --time.dt_fraction "$f" --neighbor.skin "$skin" -q >$out/$name.log 2>$out/$name.err; } 2>&1 ) ||
    { echo "quick_runs.sh: $name failed: $(head -c 300 $out/$name.err)" >&2; exit 1; }
  read -r wall user sys <<<"$t"
  local loop=$(sed -n 's/.* in \([0-9.]*\) s: .*/\1/p' $out/$name.log)
  echo "$name $role $f $skin $wall $(echo "$user + $sys" | bc) $loop" >>"$runs"
  printf '%-14s dt_fraction=%-16s skin=%-5s %6.1f s wall, %6.1f s CPU\n' "$name" "$f" "$skin" "$wall" \
    "$(echo "$user + $sys" | bc)"
}

for f in $FRACTIONS; do run "dt$f" sweep $f $preset_skin $QUICK_TIME; done
for k in $TWINS; do
  twin=$(awk -v f=$preset_fraction -v k=$k 'BEGIN { printf "%.16g", f * (1 + k * 1e-12) }')
  run "twin$k" twin $twin $preset_skin $QUICK_TIME
done
for skin in $SKINS; do
  for rep in $(seq $SKIN_REPEATS); do run "skin$skin-$rep" skin $preset_fraction $skin $SKIN_TIME; done
done

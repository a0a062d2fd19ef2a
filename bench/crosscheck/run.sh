#!/usr/bin/env bash
# Physics cross-check of gouge-dem against LAMMPS and ESyS-Particle on the same inputs
# (docs/crosscheck.md):
#  (a) head-on impacts, two equal spheres and a sphere on a wall: restitution and contact
#      duration against the linear spring-dashpot closed form at dt = t_c/25 .. t_c/200;
#  (b) oblique frictional impacts (mu 0.5, kt/kn 2/7) over the normalised angle psi:
#      tangential velocity, spin, rebound angle, code against code and against the
#      sliding-regime closed form;
#  (c) the 10,000-sphere dense shear scene of bench/peers: top-wall shear and normal force,
#      bottom-wall load and contact counts, second-half means (relative differences; the
#      round-off-perturbed twins of our run show how little this loading transient is chaotic);
#  (e) ESyS-Particle, the paper's code: oblique frictional impacts of two equal spheres
#      without a dashpot, from sticking to gross sliding (esys_oblique.sh).
# Writes to OUT (runs/crosscheck); exits non-zero if a comparison fails its tolerance.
# Knobs: OUT, DENSE_STEPS (14000), TWINS (3: our dense runs, the first unperturbed),
#        PEERS_MAPPING (1: also run LAMMPS with bench/peers' gran/hooke/history mapping,
#        reported, not checked), NICE_LEVEL (10), LMP (lmp), CASES (a,b,c,e).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
OUT=${OUT:-$ROOT/runs/crosscheck}
PY=/usr/bin/python3
SHEAR=$ROOT/bin/shear
LMP=${LMP:-lmp}
DENSE_STEPS=${DENSE_STEPS:-14000}
TWINS=${TWINS:-3}
PEERS_MAPPING=${PEERS_MAPPING:-1}
CASES=${CASES:-a,b,c,e}
RUN=(nice -n "${NICE_LEVEL:-10}")
export OMP_NUM_THREADS=1

command -v "$LMP" >/dev/null || { echo "crosscheck: $LMP not found (apt-get install -y lammps)" >&2; exit 2; }
[ -x "$SHEAR" ] || { echo "crosscheck: $SHEAR missing (make)" >&2; exit 2; }
mkdir -p "$OUT"
start=$(date +%s)
status=0
lmp_version="lammps $(dpkg-query -W -f='${Version}' lammps 2>/dev/null || echo unknown)"
{
  echo "# gouge-dem $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown), $lmp_version"
  echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc --all) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$OUT/versions.txt"
cat "$OUT/versions.txt"

# ---------------------------------------------------------------- (a), (b) impacts
if [[ $CASES == *a* || $CASES == *b* ]]; then
  IMP=$OUT/impacts
  rm -rf "$IMP"
  "$PY" "$HERE/cc.py" impacts-prepare "$IMP"
  n=0
  while IFS=$'\t' read -r name steps; do
    d=$IMP/$name
    ( cd "$d"
      "${RUN[@]}" "$SHEAR" --in scene.h5 --out end.h5 --steps "$steps" -q > shear.log 2>&1
      "${RUN[@]}" "$LMP" -in "$HERE/in.impact.lmp" -var case case.lmp -log lammps.log -screen none )
    n=$((n + 1))
  done < "$IMP/cases.tsv"
  echo "# ran $n impacts in each code ($(( $(date +%s) - start )) s so far)"
  "$PY" "$HERE/cc.py" impacts-compare "$IMP" > /dev/null || status=1
  cat "$IMP/impacts.md"
fi

# ---------------------------------------------------------------- (c) dense shear scene
if [[ $CASES == *c* ]]; then
  DEN=$OUT/dense
  rm -rf "$DEN"
  mkdir -p "$DEN"
  PEERS=$ROOT/bench/peers
  "$PY" "$ROOT/bench/csv_to_scene.py" "$PEERS/scene.csv" "$PEERS/scene.json" "$DEN/scene.h5"
  dt=$(awk '$2=="dt"{print $4}' "$PEERS/params.inc")
  every=200                      # samples every 200 steps (0.02)
  sample=$("$PY" -c "print(repr($every * $dt))")
  "$PY" -c "print(repr($DENSE_STEPS * $dt))" > "$DEN/t_end"
  dx=(0 1e-12 -1e-12 2e-12 -2e-12)
  for ((k = 0; k < TWINS; k++)); do
    tag=ours-$k
    in=$DEN/scene.h5
    if [ "${dx[$k]}" != 0 ]; then
      in=$DEN/scene-$k.h5
      "$PY" "$HERE/cc.py" dense-perturb "$DEN/scene.h5" "$in" "${dx[$k]}"
    fi
    mkdir -p "$DEN/$tag"
    t0=$(date +%s)
    "${RUN[@]}" "$SHEAR" --in "$in" --out "$DEN/$tag/end.h5" --steps "$DENSE_STEPS" --series "$DEN/$tag/series.h5" \
      --output.series_every "$sample" --output.frame_every "$sample" -q > "$DEN/$tag/shear.log" 2>&1
    "$PY" "$HERE/cc.py" dense-ours "$DEN/$tag/series.h5" "$DEN/$tag" "$DEN/$tag.csv"
    rm -f "$DEN/$tag"/end.frame*.h5 "$DEN/$tag"/end.frame*.xdmf
    echo "# $tag (sphere 1 moved by ${dx[$k]} along x): $(( $(date +%s) - t0 )) s; $(grep -m1 integrated "$DEN/$tag/shear.log")"
  done
  laws=(tsuji)
  [ "$PEERS_MAPPING" = 1 ] && laws+=(peers)
  etsuji=$("$PY" "$HERE/cc.py" tsuji-argument 0.5)
  for law in "${laws[@]}"; do
    t0=$(date +%s)
    ( cd "$DEN" && "${RUN[@]}" "$LMP" -in "$HERE/in.dense.lmp" -var law "$law" -var etsuji "$etsuji" \
        -var datafile "$PEERS/scene.lammps.data" -var paramfile "$PEERS/params.inc" \
        -var nsteps "$DENSE_STEPS" -var every "$every" -log "lammps-$law.log" -screen none )
    "$PY" "$HERE/cc.py" dense-lammps "$DEN/lammps-$law.log" "$DEN/lammps-$law.csv"
    echo "# lammps ($law): $(( $(date +%s) - t0 )) s; $(grep -m1 '^Loop time' "$DEN/lammps-$law.log")"
  done
  "$PY" "$HERE/cc.py" dense-compare "$DEN" > /dev/null || status=1
  cat "$DEN/dense.md"
fi

# ---------------------------------------------------------------- (e) ESyS-Particle
if [[ $CASES == *e* ]]; then
  OUT=$OUT/esys bash "$HERE/esys_oblique.sh" | tee "$OUT/esys.md" || status=1
fi

echo "# crosscheck: $(( $(date +%s) - start )) s, $([ $status = 0 ] && echo 'all checks passed' || echo 'CHECKS FAILED') ($OUT)"
exit $status

#!/usr/bin/env bash
# gouge-dem against ESyS-Particle (the paper's code, Debian's esys-particle 2.3.5) on oblique
# frictional impacts of two equal spheres, from sticking to gross sliding (docs/crosscheck.md).
# Prints one row per tangential speed; exits 1 if a row fails its tolerance.
# Knobs: OUT (runs/crosscheck/esys), VTS (the tangential speeds, vn = 1).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
OUT=${OUT:-$ROOT/runs/crosscheck/esys}
PY=/usr/bin/python3
VTS=${VTS:-0.1 0.3 1.0 1.5 2.0 3.0 4.0 5.0}
if ! command -v esysparticle >/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    echo "# installing esys-particle" >&2
    apt-get update -q >/dev/null && apt-get install -y -q esys-particle >/dev/null
  else
    echo "esys_oblique.sh: esysparticle not found (apt-get install -y esys-particle)" >&2; exit 2
  fi
fi
mpirun=(mpirun -np 2)
[ "$(id -u)" = 0 ] && mpirun+=(--allow-run-as-root)
mkdir -p "$OUT"
echo "# vt | gouge-dem: vx vy wz dE/E | ESyS-Particle: vx vy wz dE/E | closed form (our value -> the form) | verdict"
status=0
for vt in $VTS; do
  d=$OUT/vt$vt
  mkdir -p "$d"
  "$PY" "$HERE/two_sphere_case.py" case "$vt" "$d/case.json" "$d/scene.h5"
  steps=$("$PY" -c "import json; print(json.load(open('$d/case.json'))['steps'])")
  "$ROOT/bin/shear" --in "$d/scene.h5" --out "$d/end.h5" --steps "$steps" -q > "$d/shear.log" 2>&1
  "${mpirun[@]}" esysparticle "$HERE/esys_oblique.py" "$d/case.json" "$d/esys.json" > "$d/esys.log" 2>&1
  "$PY" "$HERE/two_sphere_case.py" compare "$vt" "$d/case.json" "$d/end.h5" "$d/esys.json" || status=1
done
exit $status

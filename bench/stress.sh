#!/bin/bash
# make stress: the engine past its limits on the tiny gouge scene. Every case must either stay
# stable (bounded kinetic energy) or stop with a one-line error; none may run on with NaN or
# growing energy. Prints a markdown table (docs/stability.md holds the last one).
set -uo pipefail
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
work=runs/stress && rm -rf $work && mkdir -p $work && cd $work
B=../../bin
$B/pack --config ../../data/scenes/tiny.ini --seed 2 --out base.h5 -q >/dev/null
$B/shear --in base.h5 --out sheared.h5 --duration 0.3 --drive.velocity 0.04 -q >/dev/null
edit() {  # edit OUT PYTHON: copy sheared.h5 to OUT and run PYTHON with f open (r+), np, gouge mask g
  cp sheared.h5 "$1"
  $PY -c "
import h5py, numpy as np
f = h5py.File('$1', 'r+')
P = f['particles/all']
names = [n.decode() for n in P['group'].attrs['names']]
grp = P['group'][...]
g = grp == names.index('gouge')
base = grp == names.index('substrate_base')
pos = P['position/value']
$2
f.close()"
}
ke_growth() {  # largest gouge kinetic energy and total energy, over their first samples
  $PY -c "
import h5py, numpy as np, sys
try:
    o = h5py.File('$1')['observables']
    ke = o['gouge_kinetic_energy/value'][...]; e = o['total_energy/value'][...]
except Exception:
    print('- | -'); sys.exit()
ok = np.isfinite(ke).all() and np.isfinite(e).all()
print(f'{ke.max() / max(ke[0], 1e-300):.3g} | {e.max() / e[0]:.4g}' + ('' if ok else ' (NaN)'))"
}
run() {  # run NAME INPUT ARGS...
  local name=$1 input=$2; shift 2
  rm -f out.h5 series.h5
  $B/shear --in "$input" --out out.h5 --series series.h5 -q "$@" >stdout.txt 2>stderr.txt
  local status=$?
  local outcome="stable"
  [ $status = 0 ] || outcome="stopped (exit $status): $(head -c 160 stderr.txt | tr '|' '/')"
  local growth="- | -"
  [ -f series.h5 ] && growth=$(ke_growth series.h5)
  printf '| %s | %s | %s | %s |\n' "$name" "$*" "$outcome" "$growth"
}
echo "| case | options | outcome | max gouge KE / initial | max total energy / initial |"
echo "|---|---|---|---|---|"
run "reference" sheared.h5 --steps 3000
for f in 0.5 1 2; do run "dt = $f x critical" sheared.h5 --steps 3000 --time.dt_fraction $f --time.allow_unstable true; done
run "dt = 0.6 x critical, no override" sheared.h5 --steps 3000 --time.dt_fraction 0.6
run "kn x 100 (dt follows)" sheared.h5 --steps 3000 --contact.kn 6e9 --contact.kt 6e9
dt=$($PY -c "print(h5py.File('sheared.h5')['parameters'].attrs.get('time.dt', b'0'))" 2>/dev/null)
run "kn x 100 at the old dt" sheared.h5 --steps 3000 --contact.kn 6e9 --contact.kt 6e9 --time.dt 1.64e-5 --time.allow_unstable true
edit overlap.h5 "i = np.flatnonzero(g)[:2]; p = pos[0]; r = P['radius'][...]; p[i[1]] = p[i[0]] + [0.6 * (r[i[0]] + r[i[1]]), 0, 0]; pos[0] = p"
run "injected overlap (40 % of r_i+r_j)" overlap.h5 --steps 3000
run "injected overlap, guard off" overlap.h5 --steps 3000 --guard.max_overlap 0.99
edit shock.h5 "p = pos[0]; p[base, 1] += 0.05; pos[0] = p"
run "shock: bottom row moved 0.05 up at once" shock.h5 --steps 3000
run "shock, guard off" shock.h5 --steps 3000 --guard.max_overlap 0.99
edit tiny_radius.h5 "i = np.flatnonzero(g)[0]; r = P['radius'][...]; m = P['mass'][...]; r[i] = 1e-6; m[i] = 0.98 * 4 / 3 * np.pi * 1e-18; P['radius'][...] = r; P['mass'][...] = m
c = f['gouge/contacts/ids'][...]; pid = P['id'][i]; keep = ~((c[:, 0] == pid) | (c[:, 1] == pid))
for name in ('ids', 'spring', 'sliding'):
    d = f['gouge/contacts/' + name][...][keep]; del f['gouge/contacts/' + name]; f['gouge/contacts/' + name] = d"
run "near-zero radius (1e-6), dt follows" tiny_radius.h5 --steps 300
run "near-zero radius at the old dt" tiny_radius.h5 --steps 3000 --time.dt 1.64e-5
edit swollen.h5 "r = P['radius'][...]; m = P['mass'][...]; r[g] *= 1.3; m[g] *= 1.3**3; P['radius'][...] = r; P['mass'][...] = m"
run "packing at huge overlap (gouge radii x 1.3)" swollen.h5 --steps 3000
run "huge overlap, guard off" swollen.h5 --steps 3000 --guard.max_overlap 0.99

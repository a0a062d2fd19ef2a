#!/bin/bash
# Issue 11: options and files that used to be accepted, echoed at length or mis-reported.
# Each case: the exit status (2 usage, 1 bad file), one line on stderr matching a pattern
# (naming the file where a file is at fault), and no output written.
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
data="$EXAMPLES/../data"

"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out good.h5 >/dev/null || { echo "cannot build the scene"; exit 1; }
cp "$data/prepared/quick-sheared.h5" sheared.h5

# expect NAME STATUS PATTERN COMMAND...: runs COMMAND in a fresh directory holding the *.h5
# and *.ini files made so far (under 5 s), then checks status, one line, pattern, no output.
expect() {
  local name=$1 want=$2 pattern=$3
  shift 3
  local dir="case-$name"
  mkdir "$dir" && cp ./*.h5 ./*.ini "$dir/" 2>/dev/null
  local before status=0
  before=$(cd "$dir" && ls -A | sort)
  (cd "$dir" && timeout 5 "$@" >"../$name.stdout" 2>"../$name.stderr") || status=$?
  [ "$status" = "$want" ] || fail "$name: exit status $status, expected $want: $(head -c 300 "$name.stderr")"
  [ "$(awk 'END { print NR }' "$name.stderr")" = 1 ] || fail "$name: stderr is not one line: $(head -c 600 "$name.stderr")"
  [ "$(wc -c <"$name.stderr")" -lt 1000 ] || fail "$name: stderr is $(wc -c <"$name.stderr") bytes long"
  grep -Eq -- "$pattern" "$name.stderr" || fail "$name: stderr does not match /$pattern/: $(head -c 600 "$name.stderr")"
  [ "$(cd "$dir" && ls -A | sort)" = "$before" ] || fail "$name: files appeared: $(cd "$dir" && ls -A)"
  rm -rf "$dir"
}
shear=("$BIN/shear" -q --in good.h5 --out out.h5 --duration 0.01)

# edit SOURCE TARGET PYTHON-STATEMENTS (h5py file f, numpy np)
source "$(dirname "${BASH_SOURCE[0]}")/h5_edit.sh"

# --- Defect 12: words that belong to no option, and abbreviations.
expect stray-file 2 "unexpected argument 'extra\.h5'" "${shear[@]}" extra.h5
expect spaced-list 2 "unexpected argument '0\.206'" "${shear[@]}" --output.checkpoint_times 0.203, 0.206
expect abbreviation 2 "'--dur'" "$BIN/shear" -q --in good.h5 --out out.h5 --dur 0.01

# --- --config that is not a small regular file.
mkdir somedir
expect config-directory 2 'somedir.*not a regular file' "${shear[@]}" --config ../somedir
expect config-device 2 '/dev/zero.*not a regular file' "${shear[@]}" --config /dev/zero
head -c 2000000 /dev/zero | tr '\0' '#' >huge.ini
expect config-too-large 2 'huge\.ini.*larger than' "${shear[@]}" --config huge.ini
rm huge.ini
# A bad value of 500 kB (under the bound) is quoted in part only.
{ printf '[contact]\nkn = '; head -c 500000 /dev/zero | tr '\0' 'a'; printf '\n'; } >long_value.ini
expect long-bad-value 2 "long_value\.ini.*'a+\.\.\..*500000 characters.*contact\.kn" "${shear[@]}" --config long_value.ini
rm long_value.ini

# --- Implausible physics values (defect 8, configuration half).
expect huge-kn 2 'contact\.kn.*1e300|1e300.*contact\.kn' "${shear[@]}" --contact.kn 1e300
expect tiny-dt-fraction 2 'time\.dt_fraction' "${shear[@]}" --time.dt_fraction 1e-300

# Intervals and run lengths whose step count does not fit a step counter (1e300 used to
# overflow llround to "every step": a frame, a sample or a restart at each step; or to no step
# at all: pack "did not come to rest" at once).
expect frame-every-huge 2 'output\.frame_every of 1e\+300 is .* steps' "${shear[@]}" --output.frame_every 1e300
expect series-every-huge 2 'output\.series_every of 1e\+300' "${shear[@]}" --output.series_every 1e300 --series s.h5
expect checkpoint-every-huge 2 'output\.checkpoint_every of 1e\+300' "${shear[@]}" --output.checkpoint_every 1e300
expect snapshot-every-huge 2 'output\.stick_snapshot_every of 1e\+300' "$BIN/shear" -q --in sheared.h5 --out out.h5 \
  --duration 0.002 --output.stick_snapshot_every 1e300
expect duration-huge 2 'duration of 1e\+19 is .* steps' "$BIN/shear" -q --in good.h5 --out out.h5 --duration 1e19
expect dt-tiny 2 'of 0\.01 is .* steps of dt 1e-300' "${shear[@]}" --time.dt 1e-300
cp "$data/scenes/tiny.ini" tiny.ini
expect pack-max-duration-huge 2 'pack\.max_duration of 1e\+300' "$BIN/pack" -q --config tiny.ini --out out.h5 \
  --pack.max_duration 1e300
expect pack-check-every-huge 2 'pack\.check_every of 1e\+300' "$BIN/pack" -q --config tiny.ini --out out.h5 \
  --pack.check_every 1e300
# Gouge larger than the block spheres: roughness bumps in neighbouring hollows overlapped,
# and pack stopped on its overlap guard at step 0 (radius_max 0.58 and up).
"$BIN/pack" -q --config tiny.ini --out wide-radii.h5 --scene.radius_max 0.6 >/dev/null 2>wide.stderr \
  || fail "pack with scene.radius_max 0.6: $(cat wide.stderr)"
rm -f tiny.ini wide-radii.h5 wide-radii.xdmf wide.stderr
# Checkpoint times outside the run used to be dropped without a word.
expect checkpoint-time-outside 2 'output\.checkpoint_times: 5 is outside the run' "${shear[@]}" --output.checkpoint_times 5
expect checkpoint-time-far-outside 2 'output\.checkpoint_times: 1e300 is outside the run' "${shear[@]}" \
  --output.checkpoint_times 1e300

# --- Bad checkpoints: exit 1, naming the file.
edit good.h5 kinematic5.h5 "f['particles/all/kinematic'] = np.array([5, 0], dtype=np.int8)"
expect flag-kinematic-5 1 'kinematic5\.h5.*kinematic.*5' "$BIN/shear" -q --in kinematic5.h5 --out out.h5 --duration 0.01
edit sheared.h5 sliding7.h5 "f['gouge/contacts/sliding'][0] = 7"
expect flag-sliding-7 1 'sliding7\.h5.*sliding.*7' "$BIN/shear" -q --in sliding7.h5 --out out.h5 --duration 0.002
edit sheared.h5 duplicate_contact.h5 "
ids = f['gouge/contacts/ids'][()]; spring = f['gouge/contacts/spring'][()]; sl = f['gouge/contacts/sliding'][()]
for name, v in (('ids', ids), ('spring', spring), ('sliding', sl)):
    del f['gouge/contacts/' + name]
    f['gouge/contacts/' + name] = np.concatenate([v, v[:1]])"
expect duplicate-contact 1 'duplicate_contact\.h5.*twice' "$BIN/shear" -q --in duplicate_contact.h5 --out out.h5 --duration 0.002
edit good.h5 mu_pair.h5 "f['parameters'].attrs['contact.mu_dynamic'] = '0.9'; f['parameters'].attrs['contact.mu_static'] = '0.5'"
expect stored-mu-pair 1 'mu_pair\.h5.*mu_dynamic' "$BIN/shear" -q --in mu_pair.h5 --out out.h5 --duration 0.01
# The same pair given on the command line stays a usage error.
expect given-mu-pair 2 'mu_dynamic' "${shear[@]}" --contact.mu_dynamic 0.9 --contact.mu_static 0.5
# Defect 11: a drive group named on the command line that the scene lacks is an error, not free mode.
expect bogus-drive-group 1 "sheared.h5: no group 'bogus' to drive" "$BIN/shear" -q --in sheared.h5 --out out.h5 --series s.h5 --duration 0.01 --drive.group bogus

# Defect 15: a series clock-advance reads is refused where mu's own clock is damaged (it used
# to be read with another observable's time), its time does not increase, or the kinetic
# energy the slip detector reads is not finite.
"$BIN/shear" -q --in sheared.h5 --out series-end.h5 --series series.h5 --duration 0.02 --output.series_every 0.002 >/dev/null 2>&1 ||
  fail "cannot make a series"
rm -f series-end.h5 series-end.xdmf
edit series.h5 mu_time_swapped.h5 "t = f['observables/mu/time']; v = t[()]; v[[3, 4]] = v[[4, 3]]; t[...] = v"
expect series-mu-own-time 1 'mu_time_swapped\.h5: observable mu has another time' "$BIN/clock-advance" --reference mu_time_swapped.h5
edit series.h5 time_backwards.h5 "
for name in f['observables']:
    t = f['observables/' + name + '/time']; v = t[()]; v[[3, 4]] = v[[4, 3]]; t[...] = v"
expect series-time-backwards 1 'time_backwards\.h5: time does not increase at sample 4' "$BIN/clock-advance" \
  --reference time_backwards.h5
edit series.h5 ke_nan.h5 "f['observables/gouge_kinetic_energy/value'][2] = np.nan"
expect series-ke-nan 1 'ke_nan\.h5: gouge_kinetic_energy is not finite' "$BIN/clock-advance" --reference ke_nan.h5
edit series.h5 mu_nan.h5 "f['observables/mu/value'][2] = np.nan"
expect series-mu-nan 1 'mu_nan\.h5: mu or time is not finite' "$BIN/clock-advance" --reference mu_nan.h5
rm series.h5 mu_time_swapped.h5 time_backwards.h5 ke_nan.h5 mu_nan.h5

# --resume true without the rolling restart it continues was a silent no-op.
expect resume-without-restarts 2 'resume true.*output\.checkpoint_every' "$BIN/shear" -q --in sheared.h5 --out out.h5 --duration 0.01 --resume true
expect resume-without-restarts-free 2 'resume true.*output\.checkpoint_every' "${shear[@]}" --resume true
# pack built any scene it was asked for: a box of 1e9 x 5 took 23 GB before the kernel killed
# it. A scene that cannot fit in memory is refused before anything is allocated (the 2 GB
# address-space limit makes a regression fail here instead of exhausting the machine).
cp "$data/scenes/tiny.ini" tiny.ini
limited=(bash -c 'ulimit -v 2000000 && exec "$@"' limited)
for big in "--scene.lx 1e9" "--scene.lx 3000 --scene.lz 3000" "--scene.block_radius 1e-5" \
           "--scene.gouge_particles 100000000"; do
  # shellcheck disable=SC2086
  expect "pack-too-big-${big// /}" 2 'make about .* spheres .* need at least .* GB; this machine has' \
    "${limited[@]}" "$BIN/pack" -q --config tiny.ini --out out.h5 $big
done
# ... and what every later tool would refuse in the stored configuration, or the box's edge.
expect pack-mu-rule 2 'contact\.mu_dynamic = 0\.5 must not exceed contact\.mu_static = 0\.3' "$BIN/pack" -q \
  --config tiny.ini --out out.h5 --contact.mu_static 0.3 --contact.mu_dynamic 0.5
expect pack-damping-group 2 "damping\.groups names group 'nosuch', which the gouge scene does not have" "$BIN/pack" -q \
  --config tiny.ini --out out.h5 --damping.groups nosuch
expect pack-short-edge 2 'scene\.lz = 2\.3 gives a periodic box edge of 2 .*contact cutoff' "$BIN/pack" -q \
  --config tiny.ini --out out.h5 --scene.lz 2.3
rm tiny.ini

# The good scene still runs through the same harness' commands.
"${shear[@]}" >/dev/null 2>good.stderr || fail "the good scene fails: $(cat good.stderr)"

echo "hostile-input checks: $failures failed"
[ "$failures" = 0 ]

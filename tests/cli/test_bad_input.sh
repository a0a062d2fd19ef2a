#!/bin/bash
# bin/shear on bad input: every problem with the input file exits 1 with exactly one line on
# stderr naming the file and the problem; usage errors exit 2; nothing is ever written to
# --out by a failed run, and an existing --out file is left exactly as it was.
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$PYTHON" "$EXAMPLES/two_sphere_scene.py" --out good.h5 >/dev/null || { echo "cannot build the scene"; exit 1; }
# An engine-written checkpoint (H5MD time-dependent elements, contact and bond tables).
"$BIN/shear" -q --in good.h5 --out checkpoint.h5 --series series.h5 --duration 0.1 || { echo "cannot run the good scene"; exit 1; }

# edit SOURCE TARGET PYTHON-STATEMENTS (h5py file f, numpy np)
source "$(dirname "${BASH_SOURCE[0]}")/h5_edit.sh"

printf 'precious output\n' >precious.ref

# run_case NAME STATUS INPUT PATTERN [ARGS...]: runs shear on INPUT (copied into a fresh
# directory) twice, once without and once with an existing --out file, and checks the exit
# status, that stderr is one line matching PATTERN (extended regex, case-insensitive) and,
# for status 1, naming INPUT (unless NAMES_INPUT=no), and that no output (or temporary
# output) appears. DURATION (default 0.01) is the --duration given.
run_case() {
  local name=$1 want=$2 input=$3 pattern=$4
  shift 4
  for existing in no yes; do
    local dir="case-$name-$existing"
    mkdir "$dir"
    [ -e "$input" ] && cp "$input" "$dir/"
    [ "$existing" = yes ] && cp precious.ref "$dir/out.h5"
    local before
    before=$(cd "$dir" && ls -A | sort)
    (cd "$dir" && "$BIN/shear" --in "$input" --out out.h5 --duration "${DURATION:-0.01}" "$@" >"../$dir.stdout" 2>"../$dir.stderr")
    local status=$?
    local err="$dir.stderr"
    [ "$status" = "$want" ] || fail "$name: exit status $status, expected $want ($(head -c 300 "$err"))"
    local lines
    lines=$(awk 'END { print NR }' "$err")
    [ "$lines" = 1 ] || fail "$name: $lines lines on stderr, expected 1: $(head -c 600 "$err")"
    grep -Eiq -- "$pattern" "$err" || fail "$name: stderr does not match /$pattern/: $(cat "$err")"
    if [ "$want" = 1 ] && [ "${NAMES_INPUT:-yes}" = yes ]; then
      grep -Fq -- "$input" "$err" || fail "$name: stderr does not name the file $input: $(cat "$err")"
    fi
    local after
    after=$(cd "$dir" && ls -A | sort)
    [ "$after" = "$before" ] || fail "$name: files changed in the run directory: [$before] -> [$after]"
    if [ "$existing" = yes ]; then
      cmp -s precious.ref "$dir/out.h5" || fail "$name: the existing --out file was overwritten"
    fi
    if [ -e "$input" ]; then
      cmp -s "$input" "$dir/$(basename "$input")" || fail "$name: the input file was modified"
    fi
  done
}

# --- Problems with the input file: exit status 1.
run_case missing-file 1 no_such_scene.h5 'missing|cannot open|no such|not found'

printf 'particles:\n  - {x: 1, y: 2, z: 3}\n' >notes.h5
run_case not-hdf5 1 notes.h5 'not an hdf5|hdf5'

size=$(stat -c %s checkpoint.h5)
head -c $((size / 2)) checkpoint.h5 >truncated.h5
run_case truncated 1 truncated.h5 'truncated|damaged|corrupt'

edit good.h5 no_radius.h5 "del f['particles/all/radius']"
run_case missing-dataset 1 no_radius.h5 'missing.*/particles/all/radius'

edit good.h5 negative_radius.h5 "f['particles/all/radius'][1] = -0.5"
run_case negative-radius 1 negative_radius.h5 'radius.*-0\.5|-0\.5.*radius'

edit good.h5 nan_plain.h5 "f['particles/all/position'][0, 1] = np.nan"
run_case nan-position 1 nan_plain.h5 'position.*(nan|non-finite)'
edit checkpoint.h5 nan_element.h5 "f['particles/all/position/value'][-1, 1, 2] = np.nan"
run_case nan-position-element 1 nan_element.h5 'position.*(nan|non-finite)'

edit good.h5 version99.h5 "f['h5md/modules/gouge'].attrs['version'] = '99'"
run_case schema-version 1 version99.h5 'version.*99|99.*version'

edit good.h5 duplicate_id.h5 "f['particles/all/id'][1] = f['particles/all/id'][0]"
run_case duplicate-id 1 duplicate_id.h5 'id 1\b.*(twice|duplicate|repeat)|(twice|duplicate|repeat).*id 1\b'

edit good.h5 dangling_bond.h5 "
f['connectivity/bonds'] = np.array([[1, 77]], dtype=np.int64)
f['gouge/bonds/rest_vector'] = np.array([[1.2, 0.0, 0.0]])
f['gouge/bonds/normal_stiffness'] = np.array([1e4])
f['gouge/bonds/shear_stiffness'] = np.array([1e4])"
run_case bond-to-missing-particle 1 dangling_bond.h5 'bond.*\b77\b'

# The two spheres start 0.2 apart: a tangential spring between them is impossible.
edit good.h5 phantom_contact.h5 "
f['gouge/contacts/ids'] = np.array([[1, 2]], dtype=np.int64)
f['gouge/contacts/spring'] = np.array([[0.0, 1e-3, 0.0]])
f['gouge/contacts/sliding'] = np.array([0], dtype=np.int8)"
run_case contact-not-touching 1 phantom_contact.h5 'contact.*\b1\b.*\b2\b'

edit good.h5 unknown_key.h5 "f['parameters'].attrs['contact.bogus'] = '1'"
run_case unknown-parameter 1 unknown_key.h5 'contact\.bogus'

# A stored value that does not parse is a bad file (1), not bad usage (2).
edit good.h5 bad_value.h5 "f['parameters'].attrs['contact.kn'] = 'abc'"
run_case bad-stored-value 1 bad_value.h5 'contact\.kn.*abc|abc.*contact\.kn'

edit good.h5 wrong_shape.h5 "
del f['particles/all/velocity']
f['particles/all/velocity'] = np.zeros((2, 2))"
run_case wrong-shape 1 wrong_shape.h5 'velocity.*shape'

# A run that fails part-way (a sphere leaves the closed box after some 14 steps) writes
# nothing either.
edit good.h5 escaping.h5 "f['particles/all/velocity'][1] = [1000.0, 0.0, 0.0]"
NAMES_INPUT=no DURATION=0.1 run_case run-time-failure 1 escaping.h5 'left the box|outside'
# Nor the checkpoints written on the way (frames, scheduled times): they used to stay behind.
NAMES_INPUT=no DURATION=0.1 run_case run-time-failure-frames 1 escaping.h5 'left the box|outside' \
  --output.frame_every 0.001 --output.checkpoint_times 0.002

# --- Usage errors: exit status 2.
# More hostile files: values, types, shapes and cross references.
edit good.h5 zero_radius.h5 "f['particles/all/radius'][0] = 0.0"
run_case zero-radius 1 zero_radius.h5 'radius'
edit good.h5 zero_mass.h5 "f['particles/all/mass'][0] = 0.0"
run_case zero-mass 1 zero_mass.h5 'mass'
edit good.h5 negative_mass.h5 "f['particles/all/mass'][1] = -2.0"
run_case negative-mass 1 negative_mass.h5 'mass'
edit good.h5 inf_velocity.h5 "f['particles/all/velocity'][0, 0] = np.inf"
run_case inf-velocity 1 inf_velocity.h5 'velocity.*(inf|non-finite)'
edit good.h5 string_mass.h5 "del f['particles/all/mass']; f['particles/all/mass'] = np.array([b'a', b'b'])"
run_case string-mass 1 string_mass.h5 'mass.*type'
edit good.h5 group_range.h5 "f['particles/all/group'] = np.array([0, 5], dtype=np.int32); f['particles/all/group'].attrs['names'] = np.array([b'all'])"
run_case group-out-of-range 1 group_range.h5 'group'
edit good.h5 bad_quat.h5 "f['particles/all/orientation'] = np.array([[2.0, 0, 0, 0], [1.0, 0, 0, 0]])"
run_case non-unit-quaternion 1 bad_quat.h5 'quaternion'
edit good.h5 negative_box.h5 "f['particles/all/box/edges'][1] = -10.0"
run_case negative-box 1 negative_box.h5 'box'
edit good.h5 bad_boundary.h5 "f['particles/all/box'].attrs['boundary'] = np.array([b'none', b'sticky', b'none'])"
run_case bad-boundary 1 bad_boundary.h5 'sticky'
edit good.h5 empty.h5 "del f['particles/all/position']; f['particles/all/position'] = np.zeros((0, 3)); del f['particles/all/velocity']; f['particles/all/velocity'] = np.zeros((0, 3)); del f['particles/all/radius']; f['particles/all/radius'] = np.zeros(0); del f['particles/all/mass']; f['particles/all/mass'] = np.zeros(0); del f['particles/all/id']"
run_case no-particles 1 empty.h5 'no particles'
edit good.h5 self_bond.h5 "f['connectivity/bonds'] = np.array([[1, 1]], dtype=np.int64); f['gouge/bonds/rest_vector'] = np.zeros((1, 3)); f['gouge/bonds/normal_stiffness'] = np.ones(1); f['gouge/bonds/shear_stiffness'] = np.ones(1)"
run_case self-bond 1 self_bond.h5 'itself'
edit good.h5 neg_bond.h5 "f['connectivity/bonds'] = np.array([[1, 2]], dtype=np.int64); f['gouge/bonds/rest_vector'] = np.array([[1.2, 0, 0]]); f['gouge/bonds/normal_stiffness'] = -np.ones(1); f['gouge/bonds/shear_stiffness'] = np.ones(1)"
run_case negative-bond-stiffness 1 neg_bond.h5 'stiffness'
edit good.h5 zero_wall.h5 "f['gouge/walls/point'] = np.zeros((1, 3)); f['gouge/walls/normal'] = np.zeros((1, 3)); f['gouge/walls/velocity'] = np.zeros((1, 3))"
run_case zero-wall-normal 1 zero_wall.h5 'normal'
edit good.h5 short_box.h5 "f['particles/all/box'].attrs['boundary'] = np.array([b'periodic', b'none', b'none']); f['particles/all/box/edges'][0] = 2.0; f['particles/all/position'][:, 0] = [0.5, 1.5]"
run_case periodic-box-too-short 1 short_box.h5 'periodic.*cutoff|cutoff'
edit good.h5 nan_parameter.h5 "f['parameters'].attrs['contact.kn'] = 'nan'"
run_case nan-parameter 1 nan_parameter.h5 'contact\.kn'
# Found by the fuzz targets (fuzz/, docs/fuzzing.md) or while writing them: each used to
# crash, read out of bounds, or fail with a message that named neither file nor problem.
edit checkpoint.h5 big_image.h5 "f['particles/all/image/value'][-1, 0, 0] = 2**40"
run_case image-out-of-range 1 big_image.h5 'image.*range'
edit checkpoint.h5 no_frame.h5 "del f['particles/all/velocity/value']; f['particles/all/velocity/value'] = np.zeros((0, 2, 3))"
run_case element-without-frame 1 no_frame.h5 'velocity.*no frame'
# 2^31 frames declared, none written: reading them would first allocate 100 GB.
edit checkpoint.h5 huge_declared.h5 "del f['particles/all/velocity/value']; f.create_dataset('particles/all/velocity/value', shape=(2**31, 2, 3), dtype='f8')"
run_case declared-but-not-stored 1 huge_declared.h5 'velocity.*declares.*holds only'
# The same for the positions, whose shape gives the particle count that sizes every array.
edit checkpoint.h5 huge_count.h5 "del f['particles/all/position/value']; f.create_dataset('particles/all/position/value', shape=(1, 2**30, 3), dtype='f8')"
run_case particle-count-not-stored 1 huge_count.h5 'position.*declares.*holds only'
edit checkpoint.h5 text_step.h5 "f['gouge/state'].attrs['step'] = 'abc'"
run_case step-not-a-number 1 text_step.h5 'step.*abc'
edit checkpoint.h5 nan_time.h5 "f['gouge/state'].attrs['time'] = np.nan"
run_case time-not-finite 1 nan_time.h5 'time.*finite'
# A provenance text of 64 strings: the reader's one-string buffer used to be overrun.
edit checkpoint.h5 many_strings.h5 "del f['gouge/provenance/config']; f['gouge/provenance/config'] = np.array([b'x' * 64] * 64)"
run_case provenance-not-one-string 1 many_strings.h5 'config.*one string'
# Numbers must be IEEE float32/64 or plain integers (a damaged float layout smashed HDF5's
# stack in conversion); float16, which h5py can write, stands in for any other layout.
edit checkpoint.h5 half_float.h5 "del f['particles/all/radius']; f['particles/all/radius'] = np.array([0.5, 0.5], dtype=np.float16)"
run_case unsupported-number-format 1 half_float.h5 'radius.*number format'

# Absurd configuration values on the command line: usage errors.
run_case negative-dt 2 good.h5 'time\.dt' --time.dt -1
run_case unstable-dt 2 good.h5 'critical|safety' --time.dt 1
run_case nan-option 2 good.h5 'contact\.kn.*nan|finite' --contact.kn nan
run_case restitution-zero 2 good.h5 'restitution' --contact.restitution 0
run_case mu-dynamic-above-static 2 good.h5 'mu_dynamic' --contact.mu_dynamic 0.9 --contact.mu_static 0.5
run_case unknown-option 2 good.h5 'contact\.bogus' --contact.bogus 1
# Another of the tools' files as --in: the error says which kind it is.
run_case series-as-input 1 series.h5 'a time series.*not a checkpoint'
run_case non-numeric-value 2 good.h5 'contact\.kn.*abc|abc.*contact\.kn' --contact.kn abc
# A blank value is no number (strtod skips blanks: it was once read as 0).
run_case blank-value 2 good.h5 "contact\.restitution.*not a number" --contact.restitution ' '
run_case blank-integer 2 good.h5 "neighbor\.sort_every.*not an integer" --neighbor.sort_every ' '
# A value may carry its key's model unit, as --help shows the defaults; another unit is refused.
run_case other-unit 2 good.h5 "output\.series_every.*not a number in t0" --output.series_every '0.002 s'
run_case other-unit-vector 2 good.h5 "body\.gravity.*in L0/t0\^2" --body.gravity '0,-9.8,0 m/s^2'

# A bad value in a --config file: a usage error whose one line names the file and the key.
mkdir case-bad-ini && cp good.h5 case-bad-ini/ && printf '[contact]\nkn = abc\n' >case-bad-ini/bad.ini
(cd case-bad-ini && "$BIN/shear" --config bad.ini --in good.h5 --out out.h5 --duration 0.01 >../bad-ini.stdout 2>../bad-ini.stderr)
status=$?
[ "$status" = 2 ] || fail "bad INI value: exit status $status, expected 2"
[ "$(awk 'END { print NR }' bad-ini.stderr)" = 1 ] || fail "bad INI value: stderr is not one line: $(cat bad-ini.stderr)"
grep -Eq 'bad\.ini.*(abc.*contact\.kn|contact\.kn.*abc)' bad-ini.stderr || fail "bad INI value: stderr does not name the file, key and value: $(cat bad-ini.stderr)"
[ ! -e case-bad-ini/out.h5 ] || fail "bad INI value: an output was written"

mkdir case-missing-in
(cd case-missing-in && "$BIN/shear" --out out.h5 --duration 0.01 >../missing-in.stdout 2>../missing-in.stderr)
status=$?
[ "$status" = 2 ] || fail "missing --in: exit status $status, expected 2"
[ "$(awk 'END { print NR }' missing-in.stderr)" = 1 ] || fail "missing --in: stderr is not one line: $(cat missing-in.stderr)"
grep -q -- '--in' missing-in.stderr || fail "missing --in: stderr does not mention --in: $(cat missing-in.stderr)"
[ -z "$(ls -A case-missing-in)" ] || fail "missing --in: files appeared: $(ls -A case-missing-in)"

# --- bin/analyze-contacts on bad input: exit 1, one line naming the file, no --network output.
# analyze_case NAME INPUT PATTERN [ARGS...]
analyze_case() {
  local name=$1 input=$2 pattern=$3
  shift 3
  local dir="analyze-$name"
  mkdir "$dir"
  [ -e "$input" ] && cp "$input" "$dir/"
  local before
  before=$(cd "$dir" && ls -A | sort)
  (cd "$dir" && "$BIN/analyze-contacts" --in "$input" --network net.h5 "$@" >"../$dir.stdout" 2>"../$dir.stderr")
  local status=$?
  [ "$status" = 1 ] || fail "analyze $name: exit status $status, expected 1 ($(head -c 300 "$dir.stderr"))"
  [ "$(awk 'END { print NR }' "$dir.stderr")" = 1 ] || fail "analyze $name: stderr is not one line: $(head -c 600 "$dir.stderr")"
  grep -Eiq -- "$pattern" "$dir.stderr" || fail "analyze $name: stderr does not match /$pattern/: $(cat "$dir.stderr")"
  grep -Fq -- "$input" "$dir.stderr" || fail "analyze $name: stderr does not name the file $input: $(cat "$dir.stderr")"
  [ "$(cd "$dir" && ls -A | sort)" = "$before" ] || fail "analyze $name: files appeared: $(ls -A "$dir")"
}
analyze_case truncated truncated.h5 'truncated|damaged|corrupt'
# The two-sphere scene has no group "gouge", the default selection.
analyze_case no-gouge-group good.h5 "group 'gouge'"
analyze_case contact-not-touching phantom_contact.h5 'contact.*\b1\b.*\b2\b' --groups ''

# --- --help and --version succeed, print to stdout only, and write nothing.
for option in --help --version; do
  mkdir "case$option"
  (cd "case$option" && "$BIN/shear" $option --out out.h5 >../info.stdout 2>../info.stderr)
  status=$?
  [ "$status" = 0 ] || fail "$option: exit status $status, expected 0"
  [ -s info.stdout ] || fail "$option: nothing on stdout"
  [ ! -s info.stderr ] || fail "$option: unexpected stderr: $(cat info.stderr)"
  [ -z "$(ls -A "case$option")" ] || fail "$option: files appeared: $(ls -A "case$option")"
done
grep -q 'shear' <<<"$("$BIN/shear" --version)" || fail "--version does not name the tool"
grep -q -- '--in ' <<<"$("$BIN/shear" --help)" || fail "--help does not list --in"

# --out naming the input: a usage error, and the input is not touched.
mkdir case-out-is-in && cp good.h5 case-out-is-in/
(cd case-out-is-in && "$BIN/shear" --in good.h5 --out good.h5 --duration 0.01 >../out-is-in.stdout 2>../out-is-in.stderr)
status=$?
[ "$status" = 2 ] || fail "--out = --in: exit status $status, expected 2"
[ "$(awk 'END { print NR }' out-is-in.stderr)" = 1 ] || fail "--out = --in: stderr is not one line: $(cat out-is-in.stderr)"
cmp -s good.h5 case-out-is-in/good.h5 || fail "--out = --in: the input was modified"
[ "$(ls -A case-out-is-in)" = good.h5 ] || fail "--out = --in: files appeared: $(ls -A case-out-is-in)"

# The good scene still runs (the failures above are not an artefact of the harness).
run_ok_dir=case-good
mkdir "$run_ok_dir" && cp good.h5 "$run_ok_dir/"
(cd "$run_ok_dir" && "$BIN/shear" -q --in good.h5 --out out.h5 --duration 0.01) || fail "the good scene fails"
[ -s "$run_ok_dir/out.h5" ] || fail "the good scene wrote no output"
ls "$run_ok_dir" | grep -q 'part-' && fail "a temporary file was left behind by a successful run"

# The key's own unit after a value, on the command line and in a --config file, is the value.
printf '[output]\nseries_every = 0.004 t0\n' >unit.ini
config=$("$BIN/shear" --in good.h5 --out unused.h5 --duration '0.01 t0' --body.gravity '0,-1,0 L0/t0^2' --config unit.ini --print-config)
grep -qx 'duration = 0.01' <<<"$config" || fail "'0.01 t0' is not read as 0.01: $(grep duration <<<"$config")"
grep -qx 'series_every = 0.004' <<<"$config" || fail "'0.004 t0' in an INI file is not read as 0.004"
grep -qx 'gravity = 0,-1,0' <<<"$config" || fail "'0,-1,0 L0/t0^2' is not read as 0,-1,0"
config=$("$BIN/shear" --in good.h5 --out unused.h5 --steps '5 ' --print-config)
grep -qx 'steps = 5' <<<"$config" || fail "'5 ' is not read as the integer 5"
# An INI file as Windows editors write it: a UTF-8 byte-order mark and CRLF line ends.
printf '\xef\xbb\xbf[contact]\r\nmu_static = 0.7\r\n' >windows.ini
config=$("$BIN/shear" --in good.h5 --out unused.h5 --duration 0.01 --config windows.ini --print-config 2>&1)
grep -qx 'mu_static = 0.7' <<<"$config" || fail "an INI file with a byte-order mark and CRLF is not read: $config"

echo "bad-input checks: $failures failed"
[ "$failures" = 0 ]

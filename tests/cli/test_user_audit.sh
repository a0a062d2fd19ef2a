#!/bin/bash
# The defects of the user audit, each as the user met it: one section per defect, numbered as
# in the audit. Each refusal: its exit status, one line on stderr, nothing written.
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
data="$EXAMPLES/../data"

"$BIN/pack" -q --config "$data/scenes/tiny.ini" --seed 1 --scene.gouge_particles 60 --out p.h5 >/dev/null &&
  "$BIN/shear" -q --in p.h5 --out s.h5 --duration 0.01 >/dev/null || { echo "cannot build the scene"; exit 1; }
cp "$data/prepared/events/event1.h5" stick.h5
"$BIN/perturb" -q --in stick.h5 --out zero.h5 --series zero-series.h5 --amplitude 0 --max-duration 0.03 \
  --vibration.duration 0.02 >/dev/null || { echo "cannot run perturb"; exit 1; }
# A reference series with one large slip written into it (as in test_perturb.sh).
"$PYTHON" - <<'PY' || exit 1
import h5py, shutil
shutil.copy("zero-series.h5", "ref.h5")
with h5py.File("ref.h5", "r+") as f:
    st = f["gouge/perturbation/reference"].attrs
    t = f["observables/mu/time"][()]
    peak, drop, at = float(st["mu_peak"]), float(st["mu_drop"]), t[0] + 0.01
    f["observables/mu/value"][...] = [peak if x < at else peak - drop / (2 if x > at + 0.01 else 1) for x in t]
PY

# expect NAME STATUS PATTERN COMMAND...: status, one line on stderr matching PATTERN, and no
# file appeared (COMMAND runs here; its stdout goes to NAME.stdout unless it redirects it).
expect() {
  local name=$1 want=$2 pattern=$3
  shift 3
  local before status=0
  before=$(ls -A | grep -v '^case\.' | sort)
  "$@" >"case.$name.stdout" 2>"case.$name.stderr" || status=$?
  [ "$status" = "$want" ] || fail "$name: exit status $status, expected $want: $(head -c 300 "case.$name.stderr")"
  [ "$(awk 'END { print NR }' "case.$name.stderr")" = 1 ] || fail "$name: stderr is not one line: $(head -c 600 "case.$name.stderr")"
  grep -Eq -- "$pattern" "case.$name.stderr" || fail "$name: stderr does not match /$pattern/: $(head -c 600 "case.$name.stderr")"
  [ "$(ls -A | grep -v '^case\.' | sort)" = "$before" ] || fail "$name: files appeared: $(diff <(echo "$before") <(ls -A | grep -v '^case\.' | sort))"
}
# full NAME COMMAND...: COMMAND with stdout on /dev/full fails with exit 1 and one line. The
# reason is known when the last flush fails (output shorter than stdio's buffer); stdio keeps
# none for an earlier write.
full() {
  local name=$1
  shift
  expect "$name" 1 '^[a-z-]+: error: standard output: write failed(: No space left on device)?$' bash -c '"$@" >/dev/full' _ "$@"
}

# --- 1. A failed write to stdout: every tool, through the shared front end.
full pack-print-config "$BIN/pack" --config "$data/scenes/tiny.ini" --print-config
full inspect-json "$BIN/inspect" --json s.h5
full inspect-text "$BIN/inspect" s.h5
full clock-advance-report "$BIN/clock-advance" --reference ref.h5
full analyze-contacts-lines "$BIN/analyze-contacts" --in s.h5
full shear-help "$BIN/shear" --help
full perturb-print-config "$BIN/perturb" --in stick.h5 --out x.h5 --series y.h5 --print-config
full probe-version "$BIN/probe-modulus" --version
grep -q 'No space left on device' case.inspect-json.stderr || fail "inspect --json: the reason is not given"
# The same commands on a writable stdout succeed (the failures are the device's).
"$BIN/inspect" --json s.h5 >ok.json && "$BIN/clock-advance" --reference ref.h5 >ok.txt ||
  fail "the commands fail on a writable stdout"
# A usage error keeps its status when stdout is full too.
status=0; "$BIN/shear" --dur 1 >/dev/full 2>/dev/null || status=$?
[ "$status" = 2 ] || fail "a usage error with stdout full: exit $status, expected 2"

# --- 2. --print-config output read back as --config, in all seven tools: the same settings
# again, and the command runs. Lists (--in of analyze-contacts, --reference, --perturbed) stay
# on the command line; scene.* comes from the input (both are comment lines in the file).
roundtrip() {  # NAME "ARGS" "COMMAND-LINE-ONLY ARGS" TOOL
  local name=$1 args=$2 cli_only=$3 tool=$4
  # shellcheck disable=SC2086
  "$BIN/$tool" $args --print-config >"rt-$name.ini" 2>"rt-$name.err" || { fail "$name: --print-config: $(cat "rt-$name.err")"; return; }
  # shellcheck disable=SC2086
  "$BIN/$tool" --config "rt-$name.ini" $cli_only --print-config >"rt-$name.again" 2>"rt-$name.err" ||
    { fail "$name: its --print-config is no --config file: $(cat "rt-$name.err")"; return; }
  diff "rt-$name.ini" "rt-$name.again" >/dev/null || fail "$name: the settings differ after the round trip: $(diff "rt-$name.ini" "rt-$name.again" | head -4)"
}
roundtrip pack "--config $data/scenes/tiny.ini --out p2.h5 --seed 3" "" pack
roundtrip shear "--in s.h5 --out q.h5 --duration 0.01 --series qs.h5" "" shear
roundtrip perturb "--in stick.h5 --out pe.h5 --series ps.h5 --amplitude 1e-6" "" perturb
roundtrip probe "--in s.h5 --out m.h5 --csv m.csv" "" probe-modulus
roundtrip analyze "--in s.h5 --out t.csv" "--in s.h5" analyze-contacts
roundtrip clock "--reference ref.h5 --slip.large_drop 0.03" "--reference ref.h5" clock-advance
roundtrip inspect "s.h5" "" inspect
grep -q '^# in = s.h5 ' rt-analyze.ini || fail "analyze-contacts: the list --in is not a comment line"
grep -q '^# lx = ' rt-shear.ini || fail "shear: scene.lx is not a comment line"
"$BIN/analyze-contacts" -q --config rt-analyze.ini --in s.h5 || fail "analyze-contacts --config (its --print-config) fails"
[ -s t.csv ] || fail "analyze-contacts --config: no t.csv"
"$BIN/clock-advance" --config rt-clock.ini --reference ref.h5 >rt-clock.txt || fail "clock-advance --config fails"
grep -q 'slip.large_drop 0.03' rt-clock.txt || fail "clock-advance --config: the file's slip.large_drop is not used"
"$BIN/shear" -q --config rt-shear.ini >/dev/null || fail "shear --config (its --print-config) fails"
[ -s q.h5 ] && [ -s qs.h5 ] || fail "shear --config: no q.h5 and qs.h5"
"$BIN/inspect" --config rt-inspect.ini >rt-inspect.txt && grep -q '^kind: checkpoint' rt-inspect.txt || fail "inspect --config fails"
rm -f t.csv q.h5 q.xdmf qs.h5

# --- 3. --duration with --steps.
expect duration-and-steps 2 '--duration 0\.02 and --steps 100' "$BIN/shear" -q --in s.h5 --out q.h5 --duration 0.02 --steps 100
printf 'duration = 0.02\nsteps = 100\n' >both.ini
expect duration-and-steps-ini 2 '--duration 0\.02 and --steps 100' "$BIN/shear" -q --in s.h5 --out q.h5 --config both.ini
rm both.ini

# --- 4. scene.* belongs to pack; other tools take it from their input and refuse it.
expect shear-scene 2 '--scene\.lx: only pack reads scene\.\* keys \(shear takes' "$BIN/shear" -q --in s.h5 --out z.h5 --scene.lx 99 --duration 0.01
expect perturb-scene 2 '--scene\.density: only pack reads' "$BIN/perturb" -q --in stick.h5 --out z.h5 --series zs.h5 --scene.density 2
expect probe-scene 2 '--scene\.block_radius: only pack reads' "$BIN/probe-modulus" -q --in s.h5 --out z.h5 --scene.block_radius 0.6
printf '[scene]\nlx = 99\n' >scene.ini
expect shear-scene-ini 2 'scene\.ini: scene\.lx: only pack reads' "$BIN/shear" -q --in s.h5 --out z.h5 --duration 0.01 --config scene.ini
"$BIN/pack" --config scene.ini --print-config >pack.ini && grep -qx 'lx = 99' pack.ini || fail "pack no longer reads scene.lx from --config"
rm scene.ini pack.ini

# --- 5. probe-modulus writes HDF5 to --out and CSV to --csv, and refuses other endings.
expect probe-out-csv 2 '--out x\.csv: .*\.h5' "$BIN/probe-modulus" -q --in s.h5 --out x.csv
expect probe-csv-h5 2 '--csv y\.h5: .*\.csv' "$BIN/probe-modulus" -q --in s.h5 --csv y.h5

# --- 6. The reference as a perturbed run, however spelled.
ln -s ref.h5 link.h5
n=0
for spelling in ref.h5 ./ref.h5 "$PWD/ref.h5" link.h5; do
  n=$((n + 1))
  expect "reference-as-perturbed-$n" 2 "given as --perturbed and as --reference ref\.h5 " \
    "$BIN/clock-advance" --reference ref.h5 --perturbed zero-series.h5 "$spelling" --out t.csv
done

# --- 7. The first large slip has no recurrence: "-" in text, not 0.0000.
"$BIN/clock-advance" --reference ref.h5 >report.txt
grep -Eq '^1 .* -$' report.txt || fail "the first slip's recurrence is not shown as '-': $(grep '^1 ' report.txt)"

# --- 8. Configuration files that are not UTF-8 text, and control characters in values.
printf '[contact]\nmu_static = 0.6\0junk\n' >nul.ini
expect ini-nul 2 '^shear: error: nul\.ini: not a UTF-8 text file \(NUL byte at line 2\)' "$BIN/shear" -q --in s.h5 --out n.h5 --duration 0.01 --config nul.ini
printf '\xff\xfe[\0c\0o\0n\0t\0a\0c\0t\0]\0\n\0' >utf16.ini
expect ini-utf16 2 'utf16\.ini: not a UTF-8 text file \(it starts with a UTF-16' "$BIN/shear" -q --in s.h5 --out n.h5 --duration 0.01 --config utf16.ini
printf '[contact]\nmu_static = \x1b[31mred\x07\n' >escape.ini
expect ini-escape 2 "bad value '\\\\x1b\[31mred\\\\x07' for contact\.mu_static" "$BIN/shear" -q --in s.h5 --out n.h5 --duration 0.01 --config escape.ini
expect cli-escape 2 "bad value '\\\\x1b\]0;title\\\\x07' for contact\.kn" "$BIN/shear" -q --in s.h5 --out n.h5 --duration 0.01 --contact.kn $'\e]0;title\a'
printf '[contact]\n\x1b[2Jjunk line\n' >line.ini
expect ini-escape-line 2 'line\.ini: .*\\x1b\[2Jjunk' "$BIN/shear" -q --in s.h5 --out n.h5 --duration 0.01 --config line.ini
for f in case.ini-*.stderr case.cli-escape.stderr; do
  LC_ALL=C grep -q $'[\x01-\x08\x0b-\x1f\x7f-\xff]' "$f" && fail "$f: raw control or non-text bytes on stderr: $(od -c "$f" | head -3)"
done

echo "user-audit checks: $failures failed"
[ "$failures" = 0 ]

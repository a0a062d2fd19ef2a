#!/bin/bash
# The front-end's file check (lib/cli/file_guard.hpp), before any work: an output never names
# an input however the path is spelled (./x, $PWD/x, a/../x, hard and symbolic links), two
# outputs of one command (derived names such as OUT.xdmf and OUT.restart.h5 included) never
# name the same file, an existing output that is not a regular file (device, directory, fifo)
# is refused, and every output's directory must exist. Each refusal: exit 2, one line on
# stderr naming the file, nothing written, the inputs untouched.
# Issue 11, defects 2-7 and 16, in every tool that writes (pack, shear, perturb, probe-modulus,
# analyze-contacts, clock-advance), an input's XDMF sidecar included.
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
data="$EXAMPLES/../data"

# refuse NAME PATTERN COMMAND...: runs COMMAND in the current directory and checks exit 2,
# one stderr line matching PATTERN (extended regex), and that no file appeared, vanished or
# changed (device nodes and fifos included).
snapshot() { find . -mindepth 1 -printf '%p %y %s %i\n' | sort; for f in $(find . -type f | sort); do md5sum "$f"; done; }
refuse() {
  local name=$1 pattern=$2
  shift 2
  local before after status=0
  before=$(snapshot)
  "$@" >"../$name.stdout" 2>"../$name.stderr" || status=$?
  [ "$status" = 2 ] || fail "$name: exit status $status, expected 2: $(head -c 300 "../$name.stderr")"
  [ "$(awk 'END { print NR }' "../$name.stderr")" = 1 ] || fail "$name: stderr is not one line: $(head -c 600 "../$name.stderr")"
  grep -Eq -- "$pattern" "../$name.stderr" || fail "$name: stderr does not match /$pattern/: $(cat "../$name.stderr")"
  after=$(snapshot)
  [ "$after" = "$before" ] || fail "$name: files changed: $(diff <(echo "$before") <(echo "$after") | head -5)"
}

# --- pack: --config is an input, --out an output with its sidecar OUT.xdmf (defect 4).
mkdir pack && cd pack || exit 1
cp "$data/scenes/tiny.ini" tiny.ini
mkdir sub somedir && mkfifo fifo && ln tiny.ini hard.ini && ln -s tiny.ini soft.ini
refuse pack-out-is-config 'tiny\.ini.*--out.*--config' "$BIN/pack" --config tiny.ini --out tiny.ini -q
refuse pack-dot-slash '\./tiny\.ini.*--config' "$BIN/pack" --config tiny.ini --out ./tiny.ini -q
refuse pack-absolute "$PWD/tiny\\.ini.*--config" "$BIN/pack" --config tiny.ini --out "$PWD/tiny.ini" -q
refuse pack-dot-dot 'sub/\.\./tiny\.ini.*--config' "$BIN/pack" --config tiny.ini --out sub/../tiny.ini -q
refuse pack-hard-link 'hard\.ini.*--config' "$BIN/pack" --config tiny.ini --out hard.ini -q
refuse pack-symlink 'soft\.ini.*--config' "$BIN/pack" --config tiny.ini --out soft.ini -q
# The sidecar of --out x.h5 is x.xdmf: an input of that name is protected too.
cp tiny.ini x.xdmf
refuse pack-sidecar-is-config 'x\.xdmf.*derived from --out.*--config' "$BIN/pack" --config x.xdmf --out x.h5 -q
rm x.xdmf
refuse pack-out-directory 'somedir.*directory' "$BIN/pack" --config tiny.ini --out somedir -q
refuse pack-out-fifo 'fifo.*fifo' "$BIN/pack" --config tiny.ini --out fifo -q
refuse pack-out-missing-dir 'nodir/x\.h5.*nodir.*does not exist' "$BIN/pack" --config tiny.ini --out nodir/x.h5 -q
# Defect 7: as root, /dev/null would have been replaced by a regular file.
status=0
"$BIN/pack" --config tiny.ini --out /dev/null -q 2>../devnull.stderr || status=$?
[ "$status" = 2 ] || fail "pack --out /dev/null: exit status $status, expected 2"
grep -q '/dev/null.*device' ../devnull.stderr || fail "pack --out /dev/null: $(cat ../devnull.stderr)"
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
# The check lets a good command through: this one fails later, in the compaction (status 1).
status=0
"$BIN/pack" --config tiny.ini --out ok.h5 --pack.max_duration 0.0001 -q 2>../pass.stderr || status=$?
[ "$status" = 1 ] && grep -q 'did not come to rest' ../pass.stderr ||
  fail "a good command was not let through: status $status, $(cat ../pass.stderr)"
cd ..

# --- shear, perturb, probe-modulus and analyze-contacts (defects 2, 3, 5, 6, 7, 16).
mkdir shear && cd shear || exit 1
cp "$data/prepared/quick-sheared.h5" sheared.h5
printf '<Xdmf/>\n' >sheared.xdmf  # the input's sidecar, as shear and pack write one
ln sheared.h5 hard.h5 && ln -s sheared.h5 soft.h5
refuse shear-out-dot-slash '\./sheared\.h5.*--in' "$BIN/shear" --in sheared.h5 --out ./sheared.h5 --duration 0.002 -q
refuse shear-out-absolute 'sheared\.h5.*--in' "$BIN/shear" --in sheared.h5 --out "$PWD/sheared.h5" --duration 0.002 -q
refuse shear-out-hard-link 'hard\.h5.*--in' "$BIN/shear" --in sheared.h5 --out hard.h5 --duration 0.002 -q
refuse shear-in-symlink 'sheared\.h5.*--in soft\.h5' "$BIN/shear" --in soft.h5 --out sheared.h5 --duration 0.002 -q
refuse shear-series-hard-link 'hard\.h5.*--series' "$BIN/shear" --in sheared.h5 --out out.h5 --series hard.h5 \
  --duration 0.002 -q
refuse shear-out-device '/dev/null.*device' "$BIN/shear" --in sheared.h5 --out /dev/null --duration 0.002 -q
refuse shear-series-device '/dev/null.*--series.*device' "$BIN/shear" --in sheared.h5 --out out.h5 --series /dev/null \
  --duration 0.002 -q
cp sheared.h5 out.restart.h5
refuse shear-restart-is-in 'out\.restart\.h5.*--in' "$BIN/shear" --in out.restart.h5 --out out.h5 \
  --output.checkpoint_every 0.002 --duration 0.002 -q
rm out.restart.h5
# A numbered family (stick checkpoints) is checked against the input too, naming the member.
cp sheared.h5 out.stick01.h5
refuse shear-stick-family-is-in '^shear: error: out\.stick01\.h5: .*--out.*--in out\.stick01\.h5' "$BIN/shear" \
  --in out.stick01.h5 --out out.h5 --output.stick_fraction 0.7 --duration 0.002 -q
rm out.stick01.h5
refuse shear-series-is-out 'out\.h5.*--series|out\.h5.*--out' "$BIN/shear" --in sheared.h5 --out out.h5 \
  --series out.h5 --duration 0.002 -q
refuse shear-series-is-restart 'out\.restart\.h5' "$BIN/shear" --in sheared.h5 --out out.h5 \
  --series out.restart.h5 --output.checkpoint_every 0.002 --duration 0.002 -q
refuse shear-series-is-sidecar 'out\.xdmf' "$BIN/shear" --in sheared.h5 --out out.h5 --series out.xdmf --duration 0.002 -q
refuse shear-series-no-dir 'nodir/s\.h5.*does not exist' "$BIN/shear" --in sheared.h5 --out out.h5 \
  --series nodir/s.h5 --duration 0.002 -q
# The input's XDMF sidecar belongs to it: no output of any tool replaces it.
refuse shear-out-is-in-sidecar 'sheared\.xdmf.*--out.*--in \(its sidecar\)' "$BIN/shear" --in sheared.h5 \
  --out sheared.xdmf --duration 0.002 -q
refuse shear-series-is-in-sidecar 'sheared\.xdmf.*--series.*--in \(its sidecar\)' "$BIN/shear" --in sheared.h5 \
  --out out.h5 --series ./sheared.xdmf --duration 0.002 -q
refuse perturb-series-is-in-sidecar 'sheared\.xdmf.*--series.*--in \(its sidecar\)' "$BIN/perturb" --in sheared.h5 \
  --out out.h5 --series sheared.xdmf -q
refuse perturb-out-is-modulus 'out\.h5.*--modulus' "$BIN/perturb" --in sheared.h5 --out out.h5 --series s.h5 \
  --modulus out.h5 -q
refuse probe-out-is-in-sidecar 'sheared\.xdmf.*--out.*--in \(its sidecar\)' "$BIN/probe-modulus" --in sheared.h5 \
  --out sheared.xdmf -q
refuse probe-csv-is-in 'hard\.h5.*--csv.*--in' "$BIN/probe-modulus" --in sheared.h5 --csv hard.h5 -q
refuse network-is-in '\./sheared\.h5.*--in' "$BIN/analyze-contacts" --in sheared.h5 --network ./sheared.h5 -q
refuse network-is-in-sidecar 'sheared\.xdmf.*--network.*--in \(its sidecar\)' "$BIN/analyze-contacts" \
  --in sheared.h5 --network sheared.xdmf -q
refuse table-is-network-sidecar 'net\.xdmf' "$BIN/analyze-contacts" --in sheared.h5 --network net.h5 --out net.xdmf -q
refuse clock-advance-out-device '/dev/null.*device' "$BIN/clock-advance" --reference sheared.h5 --perturbed sheared.h5 \
  --out /dev/null -q
# An input that is not a regular file: a fifo used to block the reader for ever (and the first
# SIGTERM only set the stop flag), a device or a directory is never a file the tools wrote.
mkfifo fifo.h5
refuse shear-in-fifo 'fifo\.h5: --in is a fifo' timeout -k 2 10 "$BIN/shear" --in fifo.h5 --out out.h5 --duration 0.002 -q
refuse inspect-fifo 'fifo\.h5: --in is a fifo' timeout -k 2 10 "$BIN/inspect" fifo.h5
refuse clock-advance-fifo 'fifo\.h5: --reference is a fifo' timeout -k 2 10 "$BIN/clock-advance" --reference fifo.h5
refuse analyze-device '/dev/zero: --in is a device' timeout -k 2 10 "$BIN/analyze-contacts" --in sheared.h5 /dev/zero -q
refuse probe-directory '\.: --in is a directory' timeout -k 2 10 "$BIN/probe-modulus" --in . -q
rm fifo.h5
cd ..

echo "file-guard checks: $failures failed"
[ "$failures" = 0 ]

#!/bin/bash
# A full disk (issue 11, defect 1): every writer of lib/io (checkpoint and sidecar, time
# series, contact network) ends with exit 1 and one line "no space left on MOUNT while
# writing FILE", and leaves no file, temporary or partial, on the full file system. Used to
# crash in H5Fclose (status 139) and leave FILE.part-PID behind. Runs on a small tmpfs the
# test mounts and unmounts (root only; skipped with a message elsewhere).
set -uo pipefail
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
data="$EXAMPLES/../data"

mkdir full
if ! mount -t tmpfs -o size=1m tmpfs full 2>/dev/null; then
  echo "SKIP: cannot mount a tmpfs here (needs root); the disk-full cases did not run"
  exit 0
fi
trap 'umount full 2>/dev/null' EXIT
cp "$data/prepared/quick-sheared.h5" sheared.h5

# fill: leaves the tmpfs with no free block (the filler stays).
fill() { rm -f full/filler; dd if=/dev/zero of=full/filler bs=4k 2>/dev/null; sync; }

# full_case NAME FILE COMMAND...: FILE is the output on the full disk.
full_case() {
  local name=$1 file=$2
  shift 2
  fill
  local status=0
  "$@" >"$name.stdout" 2>"$name.stderr" || status=$?
  [ "$status" = 1 ] || fail "$name: exit status $status, expected 1: $(head -c 300 "$name.stderr")"
  [ "$(awk 'END { print NR }' "$name.stderr")" = 1 ] || fail "$name: stderr is not one line: $(head -c 600 "$name.stderr")"
  # The disk is named, not the input (analyze-contacts used to put "sheared.h5: " in front).
  grep -q "^[a-z-]*: error: no space left on $PWD/full while writing $file\$" "$name.stderr" ||
    fail "$name: stderr does not say (only) that the disk is full: $(cat "$name.stderr")"
  [ "$(ls -A full)" = filler ] || fail "$name: files left on the full disk: $(ls -A full)"
}

full_case checkpoint full/out.h5 "$BIN/shear" -q --in sheared.h5 --out full/out.h5 --duration 0.002
full_case series full/series.h5 "$BIN/shear" -q --in sheared.h5 --out out.h5 --series full/series.h5 --duration 0.002
full_case network full/net.h5 "$BIN/analyze-contacts" -q --in sheared.h5 --network full/net.h5
# Text outputs go the same way (they used to say "cannot write (No space left on device)").
full_case table-csv full/table.csv "$BIN/analyze-contacts" -q --in sheared.h5 --out full/table.csv
full_case table-h5 full/table.h5 "$BIN/analyze-contacts" -q --in sheared.h5 --out full/table.h5

# All outputs of a command appear together or not at all, and a failure leaves the files of an
# earlier run as they were: the network (with room) is not published when the table (on the
# full disk) fails, and an existing --out survives a failed --series.
fill
printf 'earlier\n' >earlier.h5
status=0
"$BIN/analyze-contacts" -q --in sheared.h5 --network net.h5 --out full/table.csv 2>together.stderr || status=$?
[ "$status" = 1 ] && [ ! -e net.h5 ] && [ ! -e net.xdmf ] ||
  fail "a failed table left the network: status $status, $(ls net.* 2>/dev/null) $(cat together.stderr)"
status=0
"$BIN/shear" -q --in sheared.h5 --out earlier.h5 --series full/s.h5 --duration 0.002 2>together.stderr || status=$?
[ "$status" = 1 ] && [ "$(cat earlier.h5)" = earlier ] && [ ! -e earlier.xdmf ] ||
  fail "a failed --series replaced or removed the earlier --out: status $status, $(head -c 20 earlier.h5) $(cat together.stderr)"
[ "$(ls -A full)" = filler ] || fail "files left on the full disk: $(ls -A full)"
ls | grep -q 'part-' && fail "temporary files left: $(ls | grep part-)"

# With room to spare the same commands succeed (the failures above are the disk's).
rm -f full/filler
"$BIN/shear" -q --in sheared.h5 --out full/out.h5 --duration 0.002 >/dev/null || fail "the checkpoint does not fit an empty tmpfs"
[ -s full/out.h5 ] && [ -s full/out.xdmf ] || fail "no checkpoint and sidecar on the empty tmpfs"

echo "disk-full checks: $failures failed"
[ "$failures" = 0 ]

#!/bin/bash
# Runs one libFuzzer target for FUZZ_TIME seconds (as `make fuzz` does), then replays what it
# saved and prints executions, time, corpus size and the findings, split into our code and
# libhdf5. Exit status 1 when a finding is in our code (or in neither).
# Usage: fuzz/run.sh BUILD_DIR NAME   (NAME: checkpoint | config; runs BUILD_DIR/fuzz_NAME)
#
# -fork=1 runs the inputs in one child process at a time (the parent only waits) and starts a
# new child after a crash: libhdf5 1.10.8 crashes on some damaged files (docs/fuzzing.md), and
# without it the first such crash would end the run.
set -uo pipefail
build=$(cd "$1" && pwd) name=$2 seconds=${FUZZ_TIME:-60}
here=$(cd "$(dirname "$0")" && pwd)
bin=$build/fuzz_$name corpus=$build/corpus-$name seeds=$build/seed-$name
crashes=$build/crashes-$name work=$build/work-$name log=$build/fuzz-$name.log
mkdir -p "$corpus" "$crashes" "$work"
extra=()
[ -f "$build/$name.dict" ] && extra+=(-dict="$build/$name.dict")
before=$(ls "$corpus" | wc -l)
# The targets' scratch files: a crashing child cannot remove its own, so they all go in one
# directory removed at the end (tmpfs when there is one).
scratch=$(mktemp -d /dev/shm/gouge-fuzz.XXXXXX 2>/dev/null || mktemp -d)
export GOUGE_FUZZ_TMP=$scratch
trap 'rm -rf "$scratch"' EXIT
stamp=$(mktemp) && touch "$stamp"

# work-NAME is an empty directory: file names the config target makes up resolve there.
# -close_fd_mask=1 drops the target's stdout (--help text); reports go to stderr.
start=$(date +%s.%N)
(cd "$work" && ASAN_OPTIONS=allocator_may_return_null=1 "$bin" -fork=1 -ignore_crashes=1 -ignore_ooms=1 \
  -ignore_timeouts=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -close_fd_mask=1 \
  -artifact_prefix="$crashes/" "${extra[@]}" "$corpus" "$seeds") >"$log" 2>&1
elapsed=$(echo "$(date +%s.%N) - $start" | bc)

# Fork mode's progress lines: "#RUNS: cov: C ft: F corp: N exec/s E oom/timeout/crash: a/b/c ..."
execs=$(grep -oE '^#[0-9]+: cov' "$log" | tail -1 | tr -dc 0-9)
after=$(ls "$corpus" | wc -l)
rate=$(echo "scale=0; ${execs:-0} / $elapsed" | bc)
mapfile -t new < <(find "$crashes" -type f -newer "$stamp" | sort)
rm -f "$stamp"
triage=$build/triage-$name.txt
if [ "${#new[@]}" -gt 0 ]; then bash "$here/triage.sh" "$bin" "${new[@]}" >"$triage"; else : >"$triage"; fi
count() { grep -c "^$1 |" "$triage"; }
printf 'fuzz_%s: %s executions in %.0f s (%s exec/s), corpus %s -> %s inputs; ' \
  "$name" "${execs:-?}" "$elapsed" "$rate" "$before" "$after"
echo "findings saved: ${#new[@]} (our code: $(count ours), libhdf5: $(count libhdf5), other: $(count other), not reproducible alone: $(count none))"
# One line per distinct failure (place, kind, frame), with how many artifacts show it.
cut -d'|' -f1,3,4 "$triage" | sed -E 's/ \(BuildId: [0-9a-f]+\)//g; s/ +/ /g' | sort | uniq -c | sort -rn | sed 's/^/  /'
[ "${execs:-0}" -gt 0 ] || { echo "  no executions: see $log"; exit 1; }
[ "$(count ours)" = 0 ] && [ "$(count other)" = 0 ]

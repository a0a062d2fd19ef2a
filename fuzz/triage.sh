#!/bin/bash
# Replays libFuzzer artifacts (crash-*, leak-*, oom-*, timeout-*) one at a time and prints one
# line each: where it fails (ours | libhdf5 | other | none), the kind of failure, and the first
# stack frame past the sanitizer, libFuzzer, libc and libstdc++ frames. "ours" is a frame in
# lib/ or fuzz/, or a FUZZ FINDING (raised by the targets themselves); a crash inside libhdf5
# that our reader merely called into counts as libhdf5. Usage: fuzz/triage.sh BINARY FILE...
set -uo pipefail
bin=$1
shift
# Impossible mallocs return NULL, as glibc's do, so that HDF5's own handling of them is tested.
export ASAN_OPTIONS=allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1
runtime='in (__sanitizer|__asan|__lsan|__ubsan|__interceptor|___interceptor|fuzzer::|malloc|calloc|realloc|free|strdup|operator new|__libc|__GI|__pthread|__mem|raise|abort|__fortify|__stack_chk|_start|main |std::|__gnu_cxx::|__cxa|__cxx)|libc\.so|libstdc\+\+|sysdeps/|<signal handler'

first_frame() { grep -E '^ *#[0-9]+ ' | grep -vE "$runtime" | head -1 | sed -E 's/^ *#[0-9]+ +(0x[0-9a-f]+ )?(in )?//' | cut -c1-120; }

for artifact in "$@"; do
  # A malloc limit below the RSS limit makes a huge allocation report the stack that made it.
  log=$(timeout 120 "$bin" -timeout=10 -rss_limit_mb=4096 -malloc_limit_mb=2048 "$artifact" 2>&1)
  status=$?
  kind=$(grep -m1 -oE 'FUZZ FINDING: .{0,100}|ERROR: AddressSanitizer: [A-Za-z-]+|ERROR: LeakSanitizer: [a-z ]+|runtime error: .{0,80}|ERROR: libFuzzer: [a-z-]+' <<<"$log")
  frame=$(first_frame <<<"$log")
  # libhdf5 has no frame pointers: a hang or a smashed stack often leaves no usable frame, so
  # ask gdb where the program was when the alarm (or the fault) came.
  if [ "$status" != 0 ] && [ -z "$frame" ] && command -v gdb >/dev/null; then
    frame=$(timeout 120 gdb -batch -ex 'handle SIGALRM stop nopass' -ex run -ex bt \
              --args "$bin" -timeout=10 -rss_limit_mb=2048 "$artifact" 2>/dev/null | first_frame)
  fi
  if [ "$status" = 0 ]; then where=none kind="passes when replayed alone"
  elif grep -q 'FUZZ FINDING' <<<"$log"; then where=ours
  elif grep -qE '^(/[^ ]*/)?(lib|fuzz)/[^ ]*:[0-9]+:[0-9]+: runtime error' <<<"$log"; then where=ours
  elif grep -q 'libhdf5' <<<"$frame"; then where=libhdf5
  elif grep -qE '(^|[ /])(lib|fuzz)/[a-z_/]+\.(cpp|hpp)' <<<"$frame"; then where=ours
  else where=other
  fi
  echo "$where | $(basename "$artifact") $(stat -c %s "$artifact") B | ${kind:-?} | ${frame:-?}"
done

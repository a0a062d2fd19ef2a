#!/bin/bash
# headless.sh COMMAND...: runs COMMAND (pvpython ...) with DISPLAY on a private virtual X
# server (Xvfb), started here and stopped afterwards; Debian's ParaView needs an X server even
# to render offscreen.
#
# -noreset: by default an X server resets when its last client disconnects and drops
# connections meanwhile; pvpython connects more than once, and 2 of about 30 runs aborted
# with "bad X server connection ... Aborting" (a bare XOpenDisplay loop: 41 of 1000 failed
# without -noreset, 0 of 3000 with it). -displayfd: the server picks a free display and
# reports it once it is ready, where xvfb-run -a guesses a number (two at once can collide).
set -u
dir=$(mktemp -d)
: >"$dir/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/xvfb.log" &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null; wait "$xvfb" 2>/dev/null; rm -rf "$dir"' EXIT
for _ in $(seq 300); do
  [ "$(wc -l <"$dir/display")" -ge 1 ] && break
  kill -0 "$xvfb" 2>/dev/null || break
  sleep 0.1
done
if [ "$(wc -l <"$dir/display")" -lt 1 ]; then
  echo "headless.sh: cannot start Xvfb: $(tr '\n' ' ' <"$dir/xvfb.log")" >&2
  exit 1
fi
DISPLAY=":$(cat "$dir/display")" "$@"

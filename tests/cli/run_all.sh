#!/bin/bash
# Runs every command-line test script tests/cli/test_*.sh with BIN pointing at the tools.
set -u
here=$(cd "$(dirname "$0")" && pwd)
export BIN=$(cd "${BIN:-bin}" && pwd) PYTHON=/usr/bin/python3 EXAMPLES=$(cd "$here/../../examples" && pwd)
failed=0 count=0
for t in "$here"/test_*.sh; do
  [ -e "$t" ] || continue
  count=$((count + 1))
  work=$(mktemp -d)
  if (cd "$work" && bash "$t") >"$work/log" 2>&1; then
    echo "[cli ok  ] $(basename "$t")"
  else
    echo "[cli FAIL] $(basename "$t")"; sed 's/^/    /' "$work/log" | tail -30; failed=$((failed + 1))
  fi
  rm -rf "$work"
done
echo "cli tests: $count run, $failed failed"
[ "$failed" = 0 ]

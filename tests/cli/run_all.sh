#!/bin/bash
# Runs every command-line test script tests/cli/test_*.sh with BIN pointing at the tools, or
# only those named (run_all.sh test_perturb.sh ...).
set -u
here=$(cd "$(dirname "$0")" && pwd)
export BIN=$(cd "${BIN:-bin}" && pwd) PYTHON=/usr/bin/python3 EXAMPLES=$(cd "$here/../../examples" && pwd)
failed=0 count=0
scripts=("$here"/test_*.sh)
[ $# -gt 0 ] && scripts=("${@/#/$here/}")
for t in "${scripts[@]}"; do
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

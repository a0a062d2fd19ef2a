#!/bin/bash
# `make help` lists every target the README names (`make TARGET` in its text and tables) that
# the Makefile defines; prepare-paper was missing.
set -euo pipefail
root="$EXAMPLES/.."
help=$(make -s -C "$root" help)
targets=$(grep -o '`make [a-zA-Z][a-zA-Z0-9-]*' "$root/README.md" | sed 's/`make //' | sort -u)
missing=()
for t in $targets; do
  # Only names the build defines as targets (README prose such as "make stops" is not one).
  grep -Eq "^(\.PHONY:.*[[:space:]]$t([[:space:]]|$)|$t:)" "$root/Makefile" "$root"/mk/*.mk "$root"/pipelines/*.mk || continue
  grep -Eq "^make $t( |$)" <<<"$help" || missing+=("$t")
done
[ ${#missing[@]} = 0 ] || { echo "make help does not list: ${missing[*]}"; exit 1; }
echo "make help lists every target the README names ($(wc -w <<<"$targets") names checked)"

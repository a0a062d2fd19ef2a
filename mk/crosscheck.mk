# Physics cross-check against LAMMPS (bench/crosscheck/run.sh, docs/crosscheck.md): binary
# impacts (restitution, contact duration, oblique frictional impacts) and the dense shear
# scene of bench/peers, into runs/crosscheck/. Installs Debian's lammps when `lmp` is
# missing and make runs as root (as bench/peers/peer_lib.sh does); fails otherwise.
.PHONY: bench-crosscheck
bench-crosscheck: all
	@if ! command -v lmp >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "# installing missing package: lammps" >&2; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps >/dev/null || exit 1; \
	  else \
	    echo "missing: lammps (apt-get install -y lammps)" >&2; exit 1; \
	  fi; \
	fi
	OUT=runs/crosscheck bash bench/crosscheck/run.sh

#!/usr/bin/env bash
# Peer throughput benchmark: LAMMPS and LIGGGHTS on the confined-shear scene.
#
# Usage: bench/peers/run_peers.sh            (defaults below)
#   NSTEPS=12000 REPS=5 CODES="lammps liggghts" NPROCS="1 2" bench/peers/run_peers.sh
#
# Env knobs:
#   NSTEPS   steps per run (default 14000 -> >= 10 s per run on this 2-core box)
#   REPS     repetitions per (code, procs) (default 5); the median is reported
#   CODES    subset of "lammps liggghts"
#   NPROCS   MPI rank counts to try (default "1 2"; 1 = plain serial launch)
#   REGEN=1  force regeneration of the scene (make_scene.py + csv_to_lammps.py)
#   SEED     scene seed (default 1), only used when the scene is (re)generated
#   INSTALL=0 do not apt-get install missing peers/tools (default: install if root)
#   QUIET_MAX   before each run, wait until other processes would take less than
#               this share of the run's cores (default 0.10) ...
#   QUIET_WAIT  ... but at most this many seconds (default 120), then run anyway
#   NICE        run the peers under `nice -n NICE` and set the session's
#               autogroup nice to NICE (default 0; e.g. -15 as root to keep a
#               concurrent build from stealing the benchmark's cores)
#
# Contention check: for every run the CPU time used by *other* processes during
# the run is measured (/proc/stat minus the run's own user+sys time); what
# exceeds the NCPU-NP cores the run leaves idle is reported as other_cpu_pct
# (share of the run's own cores, median over reps); more than 10 % is flagged
# "CONTENDED" -- such numbers are not trustworthy on a 2-core box.
#
# Output: one line per (code, procs), e.g.
#   lammps threads=1 mode=serial median_particle_steps_per_s=... ...
# plus a summary file runs/<stamp>/summary.txt and all logs in runs/<stamp>/.
# "threads" = number of cores used; both peers are MPI-only in Debian's build
# (no OPENMP/OMP package), so threads=2 means 2 MPI ranks.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PY=/usr/bin/python3
NSTEPS="${NSTEPS:-14000}"
REPS="${REPS:-5}"
CODES="${CODES:-lammps liggghts}"
NPROCS="${NPROCS:-1 2}"
# install step, scene files, launch and contention check (shared with bench/head_to_head.sh)
source "$HERE/peer_lib.sh"
peers_session_nice

# ------------------------------------------------------------------ tools
peers_tools

# ------------------------------------------------------------------ scene
peers_scene

STAMP="$(date -u +%Y%m%dT%H%M%SZ)"
RUNDIR="$HERE/runs/$STAMP"
mkdir -p "$RUNDIR"
cd "$RUNDIR"   # peers drop log/restart files into the cwd
{
  echo "# date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "# host: nproc=$(nproc --all) cpu=\"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')\""
  echo "# lammps: $(dpkg-query -W -f='${Version}' lammps 2>/dev/null || echo '?')  liggghts: $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null || echo '?')"
  echo "# nsteps=$NSTEPS reps=$REPS lammps_newton=$LAMMPS_NEWTON nice=$NICE"
} | tee "$RUNDIR/header.txt" >&2

for code in $CODES; do
  for np in $NPROCS; do
    if [ "$np" != 1 ] && [ "$HAVE_MPIRUN" = 0 ]; then
      echo "# $code np=$np skipped: no mpirun" >&2; continue
    fi
    for rep in $(seq 1 "$REPS"); do
      tag="$code.np$np.r$rep"
      wait_quiet "$np"
      b0=$(busy_jiffies); t0=$(now)
      if ! run_one "$code" "$np" "$tag" "$NSTEPS"; then
        echo "# $code np=$np rep=$rep FAILED, see $RUNDIR/out.$tag" >&2
        continue
      fi
      b1=$(busy_jiffies); t1=$(now)
      # share of the run's NP cores taken by other processes (beyond the NCPU-NP idle ones)
      other=$(other_cpu_pct "$np" "$b0" "$b1" "$t0" "$t1" "$tag")
      echo "$other" > "other_cpu.$tag"
      lt=$(grep -m1 'Loop time of' "log.$tag" || true)
      echo "# $code np=$np rep=$rep: ${lt%%, finish time*} (others took ${other}% of its cores)" >&2
    done
  done
done

# ------------------------------------------------------------------ summary
"$PY" - "$RUNDIR" "$CODES" "$NPROCS" "$REPS" <<'EOF' | tee "$RUNDIR/summary.txt"
import glob, os, re, statistics, sys
rundir, codes, nprocs, reps = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), int(sys.argv[4])
loop_re = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")

def thermo_last(text):
    """(contacts/particle at step 0, at last step) from the thermo block."""
    rows = []
    lines = text.splitlines()
    for i, l in enumerate(lines):
        f = l.split()
        if f and f[0] == "Step" and ("c_cnavg" in f or "cnavg" in f):
            col = f.index("c_cnavg") if "c_cnavg" in f else f.index("cnavg")
            for m in lines[i + 1:]:
                g = m.split()
                if not g or not g[0].isdigit():
                    break
                rows.append((int(g[0]), float(g[col])))
    return (rows[0][1], rows[-1][1]) if rows else (float("nan"), float("nan"))

host = open(os.path.join(rundir, "header.txt")).read()
print(host, end="")
for code in codes:
    for np_ in nprocs:
        rates, loops, rss, cn0, cn1, other = [], [], [], [], [], []
        for rep in range(1, reps + 1):
            tag = f"{code}.np{np_}.r{rep}"
            try:
                text = open(os.path.join(rundir, f"log.{tag}")).read()
            except OSError:
                continue
            m = loop_re.search(text)
            if not m:
                continue
            t, p, n, a = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
            rates.append(n * a / t)
            loops.append(t)
            c0, c1 = thermo_last(text)
            cn0.append(c0); cn1.append(c1)
            kb = 0
            for fn in glob.glob(os.path.join(rundir, f"rss.{tag}.*")):
                try:
                    kb += int(open(fn).read().strip().splitlines()[-1].split()[0])
                except (ValueError, IndexError):
                    pass
            rss.append(kb)
            try:
                other.append(float(open(os.path.join(rundir, f"other_cpu.{tag}")).read()))
            except (OSError, ValueError):
                pass
        if not rates:
            print(f"{code} threads={np_} FAILED (no 'Loop time' line)")
            continue
        mode = "serial" if np_ == "1" else f"mpi{np_}"
        print(f"{code} threads={np_} mode={mode} runs={len(rates)} "
              f"median_particle_steps_per_s={statistics.median(rates):.4g} "
              f"min={min(rates):.4g} max={max(rates):.4g} "
              f"median_loop_s={statistics.median(loops):.3f} "
              f"max_rss_mb={max(rss) / 1024:.1f} "
              f"contacts_per_particle_start={statistics.median(cn0):.3f} "
              f"end={statistics.median(cn1):.3f}"
              + (f" other_cpu_pct={statistics.median(other):.1f}" if other else "")
              + (" CONTENDED" if other and statistics.median(other) > 10 else ""))
EOF
echo "# logs: $RUNDIR" >&2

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
SEED="${SEED:-1}"
INSTALL="${INSTALL:-1}"
LAMMPS_NEWTON="${LAMMPS_NEWTON:-off}"
QUIET_MAX="${QUIET_MAX:-0.10}"
QUIET_WAIT="${QUIET_WAIT:-120}"
NICE="${NICE:-0}"
# with autogroup scheduling (sched_autogroup_enabled=1) nice values only act
# inside a session; raise this session's group too so NICE has an effect
if [ "$NICE" != 0 ] && [ -w "/proc/$$/autogroup" ]; then
  OLD_AG_NICE="$(awk '{print $NF}' "/proc/$$/autogroup")"
  if echo "$NICE" > "/proc/$$/autogroup" 2>/dev/null; then
    trap 'echo "$OLD_AG_NICE" > "/proc/$$/autogroup" 2>/dev/null || true' EXIT
  fi
fi
NCPU="$(nproc --all)"
HZ="$(getconf CLK_TCK)"

# ------------------------------------------------------------------ tools
need_pkgs=()
command -v lmp >/dev/null 2>&1 || need_pkgs+=(lammps)
command -v liggghts >/dev/null 2>&1 || need_pkgs+=(liggghts)
[ -x /usr/bin/time ] || need_pkgs+=(time)
if [ ${#need_pkgs[@]} -gt 0 ]; then
  if [ "$INSTALL" = 1 ] && [ "$(id -u)" = 0 ]; then
    echo "# installing missing packages: ${need_pkgs[*]}" >&2
    apt-get update -q >/dev/null && apt-get install -y -q "${need_pkgs[@]}" >/dev/null
  else
    echo "missing: ${need_pkgs[*]} (apt-get install -y ${need_pkgs[*]})" >&2
    exit 1
  fi
fi
HAVE_MPIRUN=0
command -v mpirun >/dev/null 2>&1 && HAVE_MPIRUN=1
# Open MPI refuses to run as root without these
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# keep any OpenMP runtime in the MPI processes single-threaded
export OMP_NUM_THREADS=1

# ------------------------------------------------------------------ scene
if [ "${REGEN:-0}" = 1 ] || [ ! -f "$HERE/scene.csv" ] || [ ! -f "$HERE/scene.json" ]; then
  echo "# generating scene (seed $SEED, LAMMPS pre-compaction, ~30 s)" >&2
  "$PY" "$HERE/make_scene.py" --seed "$SEED" >&2
fi
if [ "${REGEN:-0}" = 1 ] || [ ! -f "$HERE/params.inc" ] || [ "$HERE/scene.csv" -nt "$HERE/params.inc" ] \
   || [ ! -f "$HERE/scene.lammps.data" ] || [ ! -f "$HERE/scene.liggghts.data" ]; then
  "$PY" "$HERE/csv_to_lammps.py" >&2
fi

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

# busy jiffies (user+nice+system+irq+softirq+steal) over all cpus
busy_jiffies() { awk '/^cpu /{print $2+$3+$4+$7+$8+$9}' /proc/stat; }
now() { date +%s.%N; }

# wait until other processes leave NP cores (nearly) free, at most QUIET_WAIT s:
# "busy" = share of the run's NP cores that the others would need, i.e.
# max(0, cores_used_by_others - (NCPU - NP)) / NP
wait_quiet() {
  local np=$1 start b0 b1 frac
  start=$(date +%s)
  while :; do
    b0=$(busy_jiffies); sleep 2; b1=$(busy_jiffies)
    frac=$(awk -v d=$((b1 - b0)) -v hz="$HZ" -v n="$NCPU" -v np="$np" \
      'BEGIN{o = d/hz/2 - (n - np); if (o < 0) o = 0; printf "%.3f", o/np}')
    if awk -v f="$frac" -v m="$QUIET_MAX" 'BEGIN{exit !(f <= m)}'; then return 0; fi
    if [ $(( $(date +%s) - start )) -ge "$QUIET_WAIT" ]; then
      echo "# WARNING: others still need ${frac} of the run's $np core(s); running anyway" >&2
      return 0
    fi
  done
}

# run_one CODE NP REP  -> writes log.CODE.npNP.rREP and rss.CODE.npNP.rREP.<rank>
run_one() {
  local code=$1 np=$2 rep=$3
  local tag="$code.np$np.r$rep"
  local exe infile data extra=()
  case $code in
    lammps)   exe=lmp;      infile="$HERE/in.lammps.shear";   data="$HERE/scene.lammps.data"
              extra=(-var newtonflag "$LAMMPS_NEWTON") ;;
    liggghts) exe=liggghts; infile="$HERE/in.liggghts.shear"; data="$HERE/scene.liggghts.data" ;;
  esac
  local args=(-nocite -log "log.$tag" -screen none -in "$infile"
              -var datafile "$data" -var paramfile "$HERE/params.inc"
              -var nsteps "$NSTEPS" "${extra[@]}")
  if [ "$np" = 1 ]; then
    nice -n "$NICE" /usr/bin/time -f '%M %U %S' -o "rss.$tag.0" "$exe" "${args[@]}" >"out.$tag" 2>&1
  else
    # per-rank max RSS: each rank runs under its own /usr/bin/time
    nice -n "$NICE" mpirun -np "$np" --bind-to core sh -c \
      '/usr/bin/time -f "%M %U %S" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' \
      "rss.$tag" "$exe" "${args[@]}" >"out.$tag" 2>&1
  fi
}

for code in $CODES; do
  for np in $NPROCS; do
    if [ "$np" != 1 ] && [ "$HAVE_MPIRUN" = 0 ]; then
      echo "# $code np=$np skipped: no mpirun" >&2; continue
    fi
    for rep in $(seq 1 "$REPS"); do
      tag="$code.np$np.r$rep"
      wait_quiet "$np"
      b0=$(busy_jiffies); t0=$(now)
      if ! run_one "$code" "$np" "$rep"; then
        echo "# $code np=$np rep=$rep FAILED, see $RUNDIR/out.$tag" >&2
        continue
      fi
      b1=$(busy_jiffies); t1=$(now)
      # CPU seconds of all processes, wall seconds, own CPU seconds (all ranks)
      own=$(cat rss."$tag".* | awk '{s += $2 + $3} END {print s + 0}')
      # share of the run's NP cores taken by other processes (beyond the NCPU-NP idle ones)
      other=$(awk -v d=$((b1 - b0)) -v hz="$HZ" -v n="$NCPU" -v np="$np" -v t0="$t0" -v t1="$t1" -v own="$own" \
        'BEGIN{o = (d/hz - own) / (t1 - t0) - (n - np); if (o < 0) o = 0; printf "%.1f", 100*o/np}')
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

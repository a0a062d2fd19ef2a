# Shared by bench/peers/run_peers.sh and bench/head_to_head.sh (sourced, not run): the peers'
# install step, scene files, launch (serial, or mpirun -np N --bind-to core) and the /proc/stat
# check of how much CPU other processes took during a run.
#
# Set before sourcing: HERE (this folder) and PY. The knobs documented in run_peers.sh take
# their defaults here unless set.
SEED="${SEED:-1}"
INSTALL="${INSTALL:-1}"
LAMMPS_NEWTON="${LAMMPS_NEWTON:-off}"
QUIET_MAX="${QUIET_MAX:-0.10}"
QUIET_WAIT="${QUIET_WAIT:-120}"
NICE="${NICE:-0}"

NCPU="$(nproc --all)"
HZ="$(getconf CLK_TCK)"

# with autogroup scheduling (sched_autogroup_enabled=1) nice values only act
# inside a session; raise this session's group too so NICE has an effect
peers_session_nice() {
  if [ "$NICE" != 0 ] && [ -w "/proc/$$/autogroup" ]; then
    OLD_AG_NICE="$(awk '{print $NF}' "/proc/$$/autogroup")"
    if echo "$NICE" > "/proc/$$/autogroup" 2>/dev/null; then
      trap 'echo "$OLD_AG_NICE" > "/proc/$$/autogroup" 2>/dev/null || true' EXIT
    fi
  fi
}

# install missing peers and /usr/bin/time (apt-get, as root, unless INSTALL=0); set the MPI
# environment
peers_tools() {
  local need_pkgs=()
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
}

# scene.csv (make_scene.py) and the peers' data files and params.inc (csv_to_lammps.py), when
# missing, older than scene.csv or REGEN=1
peers_scene() {
  if [ "${REGEN:-0}" = 1 ] || [ ! -f "$HERE/scene.csv" ] || [ ! -f "$HERE/scene.json" ]; then
    echo "# generating scene (seed $SEED, LAMMPS pre-compaction, ~30 s)" >&2
    "$PY" "$HERE/make_scene.py" --seed "$SEED" >&2
  fi
  if [ "${REGEN:-0}" = 1 ] || [ ! -f "$HERE/params.inc" ] || [ "$HERE/scene.csv" -nt "$HERE/params.inc" ] \
     || [ ! -f "$HERE/scene.lammps.data" ] || [ ! -f "$HERE/scene.liggghts.data" ]; then
    "$PY" "$HERE/csv_to_lammps.py" >&2
  fi
}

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

# run_one CODE NP TAG NSTEPS  (in the current folder) -> log.TAG, out.TAG and rss.TAG.<rank>
# (peak RSS in kB, user and system seconds of each rank)
run_one() {
  local code=$1 np=$2 tag=$3 nsteps=$4
  local exe infile data extra=()
  case $code in
    lammps)   exe=lmp;      infile="$HERE/in.lammps.shear";   data="$HERE/scene.lammps.data"
              extra=(-var newtonflag "$LAMMPS_NEWTON") ;;
    liggghts) exe=liggghts; infile="$HERE/in.liggghts.shear"; data="$HERE/scene.liggghts.data" ;;
  esac
  local args=(-nocite -log "log.$tag" -screen none -in "$infile"
              -var datafile "$data" -var paramfile "$HERE/params.inc"
              -var nsteps "$nsteps" "${extra[@]}")
  if [ "$np" = 1 ]; then
    nice -n "$NICE" /usr/bin/time -f '%M %U %S' -o "rss.$tag.0" "$exe" "${args[@]}" >"out.$tag" 2>&1
  else
    # per-rank max RSS: each rank runs under its own /usr/bin/time
    nice -n "$NICE" mpirun -np "$np" --bind-to core sh -c \
      '/usr/bin/time -f "%M %U %S" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' \
      "rss.$tag" "$exe" "${args[@]}" >"out.$tag" 2>&1
  fi
}

# other_cpu_pct NP B0 B1 T0 T1 TAG: share (%) of the run's NP cores taken by other processes
# (busy jiffies from B0 to B1 over the wall time T0..T1, minus the run's own user+sys seconds
# in rss.TAG.*, minus the NCPU-NP cores the run leaves idle)
other_cpu_pct() {
  local np=$1 b0=$2 b1=$3 t0=$4 t1=$5 tag=$6 own
  own=$(cat rss."$tag".* | awk '{s += $2 + $3} END {print s + 0}')
  awk -v d=$((b1 - b0)) -v hz="$HZ" -v n="$NCPU" -v np="$np" -v t0="$t0" -v t1="$t1" -v own="$own" \
    'BEGIN{o = (d/hz - own) / (t1 - t0) - (n - np); if (o < 0) o = 0; printf "%.1f", 100*o/np}'
}

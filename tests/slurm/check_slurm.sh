#!/usr/bin/env bash
# check_slurm.sh SCRATCH: proves that the triggering sweeps run on a real Slurm cluster.
#
# Starts a private one-node cluster on this machine (munged, slurmctld, slurmd, all in a
# temporary folder, on free localhost ports, with their own key and configuration, so that
# nothing of a system Slurm or munge is used or disturbed), runs a reduced fig3a through
# LAUNCH="srun -n1 -c1" and then the same sweep without Slurm, and checks that the two
# clock-advance tables hold the same numbers byte for byte (the physics is deterministic).
# Every daemon it started is stopped again, on success and on failure, and only those.
#
# Run from the repository root as root (the daemons run as root, munged as the munge user), with
# bin/perturb, bin/probe-modulus, bin/clock-advance built and slurm-wlm and munge installed:
# `make check-slurm` does all of that. MAKE, if set, names the make to use.
set -euo pipefail

scratch=${1:?usage: check_slurm.sh SCRATCH-FOLDER}
make_cmd=${MAKE:-make}
python=${PYTHON:-/usr/bin/python3}
here=$(cd "$(dirname "$0")" && pwd)

# The reduced fig3a: one event, three amplitudes, one jitter null member and no dt members.
# The sweep's own folders are relative and the same for both runs, so the tables' path columns
# and commands can only differ if something is wrong.
sweep=$scratch/sweep
table=$sweep/figures/fig3a.csv
sweep_vars=(FIG3_EVENTS=event1 "AMPLITUDES=1e-6 5e-6 1e-5" NULL_SEEDS=1 NULL_DT=
            TRIG_RUN="$sweep/triggering" FIG_DIR="$sweep/figures")

die() { echo "check-slurm: $*" >&2; exit 1; }

# Inside a job of some other cluster (sbatch, salloc) srun would take its SLURM_JOB_ID and the
# like as the job to run in, and in_job.sh would believe any run was a Slurm job: forget them.
while read -r v; do unset "$v"; done < <(compgen -e | grep '^SLURM_' || true)

[ "$(id -u)" = 0 ] || die "must run as root (it starts slurmctld and slurmd as root)"
for t in munged slurmctld slurmd srun sinfo squeue; do
  command -v "$t" >/dev/null || die "$t not found; install slurm-wlm and munge (make slurm-deps)"
done
for t in perturb probe-modulus clock-advance; do
  [ -x "bin/$t" ] || die "bin/$t not built (run make)"
done

tmp=$(mktemp -d /tmp/check-slurm.XXXXXX)
# Only the PIDs recorded here are ever signalled: the daemons run in the foreground as our
# children, so $! is the daemon itself and a system munged or slurmd is never touched.
daemon_pids=()
daemon_names=()

stop_daemons() {
  local i pid n
  # Jobs still running (an interrupted sweep) live in slurmstepd processes that slurmd leaves
  # behind when it stops: cancel them first, while the controller still answers.
  if [ -n "${SLURM_CONF:-}" ] && [ ${#daemon_pids[@]} -gt 1 ] && kill -0 "${daemon_pids[1]}" 2>/dev/null; then
    if [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
      squeue -h -o %i | xargs -r scancel 2>/dev/null || true
      for ((n = 0; n < 60; n++)); do
        [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
        sleep 0.25
      done
    fi
  fi
  # Reverse order of start: slurmd, slurmctld, then munged, which the other two need to the end.
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do
    pid=${daemon_pids[i]}
    kill -0 "$pid" 2>/dev/null || continue
    kill -TERM "$pid" 2>/dev/null || true
    for ((n = 0; n < 100; n++)); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
      echo "check-slurm: ${daemon_names[i]} (pid $pid) ignored SIGTERM for 10 s; killing it" >&2
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
  done
  daemon_pids=()
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_daemons
  if [ "$rc" != 0 ] && [ -d "$tmp/log" ]; then
    # The daemons' logs are the only clue to a cluster that did not come up; keep their tails.
    for f in "$tmp"/log/* "$tmp/munge/munged.log"; do
      [ -s "$f" ] || continue
      echo "---- last lines of $(basename "$f") ----" >&2
      tail -n 15 "$f" >&2
    done
  fi
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# start NAME COMMAND...: runs a daemon in the foreground as a background child, logging to
# $tmp/log/NAME.out (the daemons' own log files are named in their configuration).
start() {
  local name=$1
  shift
  "$@" >"$tmp/log/$name.out" 2>&1 &
  daemon_pids+=($!)
  daemon_names+=("$name")
}

# wait_for SECONDS WHAT COMMAND...: polls COMMAND until it succeeds; fails naming WHAT.
wait_for() {
  local limit=$1 what=$2 n
  shift 2
  for ((n = 0; n < limit * 4; n++)); do
    "$@" >/dev/null 2>&1 && return 0
    for pid in "${daemon_pids[@]}"; do
      kill -0 "$pid" 2>/dev/null || die "a daemon exited while waiting for $what"
    done
    sleep 0.25
  done
  die "timed out after $limit s waiting for $what"
}

# free_ports: prints a controller port, a slurmd port and the first of 100 ports for srun, at
# random in 20000..59999, each free on 127.0.0.1 (a bind succeeds) right now. The daemons bind
# a moment later: a race lost only when another program takes the same random port in between.
free_ports() {
  "$python" - <<'PY' || die "no free ports found in 20000..59999"
import random, socket
def free(p):
    s = socket.socket()
    try:
        s.bind(("127.0.0.1", p))
        return True
    except OSError:
        return False
    finally:
        s.close()
for _ in range(200):
    ctld, slurmd, srun = random.sample(range(20000, 59900, 100), 3)
    if free(ctld) and free(slurmd) and all(free(srun + i) for i in range(100)):
        print(ctld, slurmd, srun)
        break
else:
    raise SystemExit(1)
PY
}

mkdir -p "$tmp/log" "$tmp/state" "$tmp/spool" "$tmp/munge"

# --- munge: its own key and socket -------------------------------------------------------------
# munged refuses a key, socket or log folder that other users can write to, and a socket folder
# that not everyone can traverse; it runs as Debian runs it, as the munge user. So the munge
# folder belongs to that user, mode 0711, as does the temporary folder above it.
munge_user=root
getent passwd munge >/dev/null && munge_user=munge
munge_group=$(id -gn "$munge_user")
chmod 0711 "$tmp"
chmod 0711 "$tmp/munge"
if command -v mungekey >/dev/null; then
  mungekey --create --keyfile="$tmp/munge/munge.key" --bits=1024
else
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=128 count=1 status=none
fi
chown -R "$munge_user:$munge_group" "$tmp/munge"
chmod 0400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
run_as_munge=()
[ "$munge_user" = root ] || run_as_munge=(setpriv --reuid="$munge_user" --regid="$munge_group" --init-groups)
start munged "${run_as_munge[@]}" munged --foreground --key-file="$tmp/munge/munge.key" \
  --socket="$socket" --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed"
wait_for 20 "munged" bash -c "munge --socket='$socket' -n | unmunge --socket='$socket'"

# --- slurm.conf ----------------------------------------------------------------------------------
# The node as slurmd itself measures it (CPUs, sockets, cores, threads, memory), renamed
# localhost: configuring more than the machine has would drain the node.
hardware=$(slurmd -C | head -n 1)
node_line=$(echo "$hardware" | sed -E 's/^NodeName=[^ ]+/NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost/')
cpus=$(echo "$hardware" | sed -nE 's/.*CPUs=([0-9]+).*/\1/p')
[ -n "$cpus" ] || die "slurmd -C did not report CPUs: $hardware"
# srun listens for its tasks' output and for step messages too: a range of its own.
read -r ctld_port slurmd_port srun_lo < <(free_ports) || true
[ -n "${srun_lo:-}" ] || die "no free ports found in 20000..59999"
: >"$tmp/plugstack.conf"
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<EOF
# Private one-node cluster of tests/slurm/check_slurm.sh; removed when the check ends.
ClusterName=gougecheck
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SrunPortRange=$srun_lo-$((srun_lo + 99))
# Listen on the configured addresses (127.0.0.1) instead of every interface: NoInAddrAny for
# slurmd and srun, NoCtldInAddrAny for slurmctld.
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$tmp/plugstack.conf
MailProg=/bin/true
# No cgroups in a container: track processes through /proc, no task binding, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
# One CPU per srun -c1, so as many runs side by side as the node has CPUs.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
$node_line State=UNKNOWN
PartitionName=check Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

# --- slurmctld and slurmd ------------------------------------------------------------------------
start slurmctld slurmctld -D -i
wait_for 30 "slurmctld" scontrol ping
start slurmd slurmd -D -N localhost
wait_for 60 "the node to be idle in sinfo" \
  bash -c '[ "$(sinfo -h -N -n localhost -o %t)" = idle ]'
echo "check-slurm: cluster up (slurmctld port $ctld_port, slurmd port $slurmd_port, $cpus CPUs): $(sinfo -h -N -o '%N %t %c')"
job_test=$(timeout 60 srun -n1 -c1 bash -c 'echo $SLURM_JOB_ID') || die "srun of a trivial job failed"
echo "check-slurm: trivial job $job_test ran"

# --- the reduced sweep through Slurm -------------------------------------------------------------
# LAUNCH wraps srun around in_job.sh, which records the Slurm job and step of every run in
# JOB_RECORD before it execs the run: a run that did not go through Slurm has no job ID and fails.
rm -rf "$scratch"
mkdir -p "$scratch"
record=$(cd "$scratch" && pwd)/jobs.txt
: >"$record"
first_job=$((job_test + 1))
echo "check-slurm: reduced fig3a through Slurm: $make_cmd -j4 $table LAUNCH=\"srun -n1 -c1 ...\""
t0=$(date +%s)
JOB_RECORD=$record "$make_cmd" --no-print-directory -j4 "$table" "${sweep_vars[@]}" \
  LAUNCH="srun -n1 -c1 --job-name=gouge-check bash $here/in_job.sh" >"$scratch/slurm-make.log" 2>&1 \
  || { tail -n 30 "$scratch/slurm-make.log" >&2; die "the sweep through Slurm failed (log: $scratch/slurm-make.log)"; }
t_slurm=$(($(date +%s) - t0))
mv "$sweep" "$scratch/slurm"
cp "$tmp/log/slurmctld.log" "$scratch/slurmctld.log"

# Every simulation recipe of the sweep, counted from make's own dry run: each must have run as
# its own Slurm job, and the controller must have allocated each of those jobs.
expected=$("$make_cmd" --no-print-directory -n -B "$table" "${sweep_vars[@]}" LAUNCH=LAUNCHED \
           | grep -c '^LAUNCHED ' || true)
jobs_recorded=$(wc -l <"$record")
jobs_distinct=$(cut -d' ' -f1 "$record" | sort -u | wc -l)
allocated=$(grep -oE '_slurm_rpc_allocate_resources JobId=[0-9]+' "$tmp/log/slurmctld.log" \
            | sed 's/.*JobId=//' | awk -v f="$first_job" '$1 >= f' | sort -u | wc -l)
[ "$expected" -gt 0 ] || die "make -n lists no launched recipe for $table"
[ "$jobs_recorded" = "$expected" ] && [ "$jobs_distinct" = "$expected" ] ||
  die "$expected runs expected as Slurm jobs, $jobs_recorded recorded ($jobs_distinct distinct job IDs): $record"
[ "$allocated" = "$expected" ] ||
  die "slurmctld's log shows $allocated allocations after job $job_test, $expected expected"
# The cluster is done with: stop it before the run without Slurm, which then has the CPUs alone
# as the Slurm run had.
stop_daemons

# --- the same sweep without Slurm ----------------------------------------------------------------
echo "check-slurm: the same sweep without Slurm: $make_cmd -j4 $table LAUNCH="
t0=$(date +%s)
"$make_cmd" --no-print-directory -j4 "$table" "${sweep_vars[@]}" LAUNCH= >"$scratch/local-make.log" 2>&1 \
  || { tail -n 30 "$scratch/local-make.log" >&2; die "the sweep without Slurm failed (log: $scratch/local-make.log)"; }
t_local=$(($(date +%s) - t0))
mv "$sweep" "$scratch/local"

# --- compare -------------------------------------------------------------------------------------
# Comment lines carry provenance (command lines, times, hashes of inputs that name LAUNCH);
# every other line, the header and the numbers, must be equal byte for byte.
strip() { grep -v '^#' "$1"; }
a=$scratch/slurm/figures/fig3a.csv
b=$scratch/local/figures/fig3a.csv
rows=$(strip "$a" | wc -l)
[ "$rows" -gt 1 ] || die "$a has no data rows"
if diff <(strip "$a") <(strip "$b") >"$scratch/fig3a.diff"; then
  verdict="identical ($rows lines without comments)"
else
  verdict="DIFFERENT:"$'\n'"$(cat "$scratch/fig3a.diff")"
fi

echo "check-slurm: summary (load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
echo "  Slurm jobs:        $expected runs, each its own job (IDs $(cut -d' ' -f1 "$record" | sort -n | paste -sd' ')), all allocated by slurmctld"
echo "  wall time, Slurm:  $t_slurm s (make -j4, srun -n1 -c1 on $cpus CPUs)"
echo "  wall time, local:  $t_local s (make -j4)"
echo "  fig3a tables:      $verdict"
echo "  outputs:           $scratch/slurm, $scratch/local, $record, $scratch/slurmctld.log"
[ "${verdict%% *}" = identical ]

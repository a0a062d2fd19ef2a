#!/bin/bash
# gouge-dem against LAMMPS (and LIGGGHTS) under the same machine state: on the dense scene of
# bench/peers, for each core count, ROUNDS rounds of one gouge-dem run and one run of each
# peer, back to back, the order reversed every other round (A B C, C B A, ...: a drift of the
# VM's speed that is linear over two rounds cancels), each run about RUN_S seconds of loop.
# The ratio is taken within each round; the summary gives its median and range.
#
#   bench/head_to_head.sh                      # 1 and 2 cores, 7 rounds, LAMMPS and LIGGGHTS
#   ROUNDS=5 CORES=1 PEERS=lammps RUN_S=3 bench/head_to_head.sh
#
# gouge-dem: bin/shear --run.threads C --run.orientations bonded (the peers' spheres carry no
# orientation), series sampled as the peers sample (output.series_every = the run's
# duration: the "sampling=as-peers" row of engine_throughput.sh); its rate is the report's
# particle-steps/s. Peers: serial for 1 core, mpirun -np 2 --bind-to core for 2, launched as
# run_peers.sh launches them (bench/peers/peer_lib.sh); rate = steps x atoms / "Loop time".
# Both exclude start-up and file I/O. Step counts come from one pilot run of each code per
# core count (not counted), so that every run takes about RUN_S seconds.
#
# Knobs: ROUNDS (7), RUN_S (4), CORES ("1 2"), PEERS ("lammps liggghts"), PILOT_STEPS (1000),
# and run_peers.sh's INSTALL, NICE, QUIET_MAX, QUIET_WAIT, LAMMPS_NEWTON, SEED, REGEN.
# Before each round it waits (at most QUIET_WAIT s) until other processes leave the round's
# cores free; a round in which they took more than 10 % of a run's cores (/proc/stat, as
# run_peers.sh) is marked CONTENDED.
#
# Output (stdout; progress on stderr; everything in runs/head_to_head/<stamp>/):
#   head-to-head-round cores=1 round=1 order=gouge-dem,lammps,liggghts gouge_dem=... lammps=...
#       ratio_lammps=... liggghts=... ratio_liggghts=... other_cpu_pct=a/b/c [CONTENDED]
#   head-to-head cores=1 peer=lammps rounds=7 median_ratio=1.85 range=1.71..1.99
#       gouge_dem_median=1.2e+07 lammps_median=6.6e+06 steps=... contended_rounds=0
#   (with contended rounds: ... contended_rounds=N uncontended_median_ratio=X CONTENDED, X the
#   median over the other rounds)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
HERE=$ROOT/bench/peers
PY=/usr/bin/python3
ROUNDS="${ROUNDS:-7}"
RUN_S="${RUN_S:-4}"
CORES="${CORES:-1 2}"
PEERS="${PEERS:-lammps liggghts}"
PILOT_STEPS="${PILOT_STEPS:-1000}"
die() { echo "head_to_head.sh: $*" >&2; exit 1; }
for p in $PEERS; do
  case $p in lammps|liggghts) ;; *) die "unknown peer '$p' (PEERS: lammps, liggghts)" ;; esac
done
[ "$ROUNDS" -ge 1 ] 2>/dev/null || die "ROUNDS must be a positive integer, not '$ROUNDS'"

source "$HERE/peer_lib.sh"
peers_session_nice
peers_tools
peers_scene
[ -x bin/shear ] || die "bin/shear is missing (make bin/shear)"
for c in $CORES; do
  [ "$c" = 1 ] || [ "$HAVE_MPIRUN" = 1 ] || die "no mpirun: the peers cannot run on $c cores"
done
# the dense scene as engine_throughput.sh makes it, when missing or older than scene.csv/json
dense=$ROOT/runs/bench/dense.h5
if [ ! -f "$dense" ] || [ "$HERE/scene.csv" -nt "$dense" ] || [ "$HERE/scene.json" -nt "$dense" ]; then
  mkdir -p runs/bench
  $PY bench/csv_to_scene.py bench/peers/scene.csv bench/peers/scene.json "$dense" >/dev/null
fi

STAMP="$(date -u +%Y%m%dT%H%M%SZ)"
RUNDIR=$ROOT/runs/head_to_head/$STAMP
mkdir -p "$RUNDIR"
cd "$RUNDIR"   # the peers drop log files into the cwd
{
  echo "# head-to-head $(date -u +%FT%TZ) host: nproc=$NCPU cpu=\"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')\" load=\"$(cut -d' ' -f1-3 /proc/loadavg)\""
  echo "# gouge-dem $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo '?')  lammps: $(dpkg-query -W -f='${Version}' lammps 2>/dev/null || echo '?')  liggghts: $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null || echo '?')"
  echo "# rounds=$ROUNDS run_s=$RUN_S peers=\"$PEERS\" nice=$NICE lammps_newton=$LAMMPS_NEWTON logs: $RUNDIR"
} | tee header.txt

dt=$("$ROOT/bin/shear" --in "$dense" --out "$RUNDIR/gouge-end.h5" --steps 1 -q | sed -n 's/.*(dt \([0-9.e+-]*\),.*/\1/p')
[ -n "$dt" ] || die "bin/shear reported no time step for $dense"

# one run of CODE on CORES cores: run CODE CORES TAG NSTEPS (in RUNDIR; out.TAG, rss.TAG.*)
run() {
  local code=$1 cores=$2 tag=$3 nsteps=$4
  rm -f out."$tag" log."$tag" rss."$tag".*
  if [ "$code" = gouge-dem ]; then
    nice -n "$NICE" /usr/bin/time -f '%M %U %S' -o "rss.$tag.0" "$ROOT/bin/shear" --in "$dense" \
      --out "$RUNDIR/gouge-end.h5" --steps "$nsteps" --run.threads "$cores" --run.orientations bonded \
      --output.series_every "$(awk -v n="$nsteps" -v dt="$dt" 'BEGIN {printf "%.12g", n * dt}')" -q \
      >"out.$tag" 2>&1
  else
    run_one "$code" "$cores" "$tag" "$nsteps"
  fi
}
# "RATE LOOP_S" of a finished run (particle-steps/s over the loop, excluding start-up and I/O);
# empty when the run reported none
rate_of() {
  local code=$1 tag=$2
  if [ "$code" = gouge-dem ]; then
    sed -n 's/^integrated \([0-9]*\) steps of \([0-9]*\) particles in \([0-9.e+-]*\) s: \([0-9.e+]*\) particle-steps\/s.*/\4 \3/p' \
      "out.$tag" 2>/dev/null | head -1 || true
  else
    sed -n 's/^Loop time of \([0-9.eE+-]*\) on [0-9]* procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3/p' \
      "log.$tag" 2>/dev/null | head -1 | awk '$1 > 0 {printf "%.6g %s\n", $2 * $3 / $1, $1}' || true
  fi
}
# measured: run, check for a rate, contention; sets RATE, LOOP, WALL, OTHER
measured() {
  local code=$1 cores=$2 tag=$3 nsteps=$4 b0 b1 t0 t1 r
  b0=$(busy_jiffies); t0=$(now)
  run "$code" "$cores" "$tag" "$nsteps" || die "$code on $cores core(s) ($tag) failed, see $RUNDIR/out.$tag"
  b1=$(busy_jiffies); t1=$(now)
  r=$(rate_of "$code" "$tag")
  [ -n "$r" ] || die "$code on $cores core(s) ($tag) reported no rate, see $RUNDIR/out.$tag"
  RATE=${r% *} LOOP=${r#* }
  awk -v x="$RATE" 'BEGIN {exit !(x > 0)}' || die "$code ($tag) gave rate '$RATE', see $RUNDIR/out.$tag"
  WALL=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}')
  OTHER=$(other_cpu_pct "$cores" "$b0" "$b1" "$t0" "$t1" "$tag")
}
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
minimum() { printf '%s\n' "$@" | sort -g | head -1; }
maximum() { printf '%s\n' "$@" | sort -g | tail -1; }
n=$($PY -c "import h5py; print(len(h5py.File('$dense', 'r')['particles/all/radius']))")

codes=(gouge-dem $PEERS)
for cores in $CORES; do
  # pilot runs (not counted): steps for about RUN_S s of loop per run
  declare -A steps=()
  wait_quiet "$cores"
  for code in "${codes[@]}"; do
    measured "$code" "$cores" "$code.c$cores.pilot" "$PILOT_STEPS"
    steps[$code]=$(awk -v s="$RUN_S" -v r="$RATE" -v n="$n" \
      'BEGIN {k = int(s * r / n / 100 + 0.5) * 100; print (k < 200) ? 200 : k}')
    echo "# cores=$cores pilot $code: $RATE particle-steps/s -> ${steps[$code]} steps per run" >&2
  done
  declare -A rates=() ratios=() quiet_ratios=()
  for code in "${codes[@]}"; do rates[$code]="" ratios[$code]="" quiet_ratios[$code]=""; done
  contended=0
  for round in $(seq 1 "$ROUNDS"); do
    if [ $((round % 2)) = 1 ]; then order=("${codes[@]}"); else order=(); for ((i = ${#codes[@]} - 1; i >= 0; i--)); do order+=("${codes[i]}"); done; fi
    wait_quiet "$cores"
    declare -A rate=() other=()
    team=""
    for code in "${order[@]}"; do
      tag="$code.c$cores.r$round"
      measured "$code" "$cores" "$tag" "${steps[$code]}"
      rate[$code]=$RATE other[$code]=$OTHER
      echo "# cores=$cores round=$round $code: ${steps[$code]} steps, loop ${LOOP} s, wall ${WALL} s, $RATE particle-steps/s (others took ${OTHER}% of its cores)" >&2
      if [ "$code" = gouge-dem ]; then
        team=$(sed -n 's/^team: \([0-9]*\) of \([0-9]*\) steps on more than one thread.*/\1\/\2/p' "out.$tag")
      fi
    done
    # contended: other processes took more than 10 % of the cores of one of the round's runs
    worst=0 others=""
    for code in "${codes[@]}"; do
      others+="${others:+/}${other[$code]}"
      worst=$(awk -v a="$worst" -v b="${other[$code]}" 'BEGIN {print (b > a) ? b : a}')
    done
    busy=0; awk -v w="$worst" 'BEGIN {exit !(w > 10)}' && busy=1
    line="head-to-head-round cores=$cores round=$round order=$(IFS=,; echo "${order[*]}") gouge_dem=$(printf '%.4g' "${rate[gouge-dem]}")"
    rates[gouge-dem]+=" ${rate[gouge-dem]}"
    for p in $PEERS; do
      ratio=$(awk -v a="${rate[gouge-dem]}" -v b="${rate[$p]}" 'BEGIN {printf "%.4f", a / b}')
      rates[$p]+=" ${rate[$p]}" ratios[$p]+=" $ratio"
      [ $busy = 1 ] || quiet_ratios[$p]+=" $ratio"
      line+=" $p=$(printf '%.4g' "${rate[$p]}") ratio_$p=$(printf '%.2f' "$ratio")"
    done
    line+=" other_cpu_pct=$others"
    [ -z "$team" ] || line+=" gouge_team_steps=$team"
    if [ $busy = 1 ]; then line+=" CONTENDED"; contended=$((contended + 1)); fi
    echo "$line" | tee -a rounds.txt
  done
  for p in $PEERS; do
    # with contended rounds: the median over the others too, then the flag
    tail=""
    if [ "$contended" != 0 ]; then
      # shellcheck disable=SC2086
      [ -z "${quiet_ratios[$p]}" ] || tail=$(printf ' uncontended_median_ratio=%.2f' "$(median ${quiet_ratios[$p]})")
      tail+=" CONTENDED"
    fi
    # shellcheck disable=SC2086
    printf 'head-to-head cores=%d peer=%s rounds=%d median_ratio=%.2f range=%.2f..%.2f gouge_dem_median=%.4g %s_median=%.4g steps=%d/%d contended_rounds=%d%s\n' \
      "$cores" "$p" "$ROUNDS" "$(median ${ratios[$p]})" "$(minimum ${ratios[$p]})" "$(maximum ${ratios[$p]})" \
      "$(median ${rates[gouge-dem]})" "$p" "$(median ${rates[$p]})" "${steps[gouge-dem]}" "${steps[$p]}" \
      "$contended" "$tail" | tee -a summary.txt
  done
  unset steps rates ratios quiet_ratios rate other
done
echo "# head-to-head logs: $RUNDIR" >&2

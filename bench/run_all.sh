#!/bin/bash
# make bench: engine throughput (median of 5 runs each) on the quick preset while shearing and
# on the dense confined shear scene of bench/peers, at 1 and 2 threads, beside LAMMPS and
# LIGGGHTS on the same particles (medians of separate blocks of runs: unpaired), then
# bench/head_to_head.sh (gouge-dem and the peers alternating, the ratio taken within each
# round: paired); prints the ratios, paired first, and writes runs/bench/results.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
out=runs/bench && mkdir -p $out
results=$out/results.txt
{
  echo "# $(date -u +%FT%TZ) host: nproc=$(nproc --all) cpu=\"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')\""
  echo "# gouge-dem $(git describe --always --dirty 2>/dev/null)"
  for threads in 1 2; do
    rates=()
    for rep in 1 2 3 4 5; do
      rates+=($(bin/shear --in data/prepared/quick-sheared.h5 --out $out/quick-end.h5 --duration 0.2 \
                  --run.threads $threads -q | sed -n 's/.*s: \([0-9.e+]*\) particle-steps\/s.*/\1/p'))
    done
    printf 'quick-shearing threads=%d median_particle_steps_per_s=%.4g\n' $threads \
      "$(printf '%s\n' "${rates[@]}" | sort -g | sed -n 3p)"
  done
  # Rotations skipped where nothing can turn a sphere: a frictionless compaction of the quick
  # scene, sheared frictionless, with the skip on and off (the numbers are the same), the two
  # back to back in each of 7 rounds: the ratio within a round is what the VM's speed flips
  # disturb least (all runs of one setting, then all of the other, once gave 0.74x for a skip
  # that saves 8 % paired).
  [ -e $out/frictionless.h5 ] || bin/pack --config data/scenes/quick.ini --seed 1 --pack.friction 0 \
      --out $out/frictionless.h5 -q >/dev/null
  frictionless_rate() {
    bin/shear --in $out/frictionless.h5 --out $out/frictionless-end.h5 --duration 0.1 \
      --contact.mu_static 0 --contact.mu_dynamic 0 --run.skip_idle_rotations $1 -q |
      sed -n 's/.*s: \([0-9.e+]*\) particle-steps\/s.*/\1/p'
  }
  skip_ratios=()
  for rep in 1 2 3 4 5 6 7; do
    on=$(frictionless_rate true) off=$(frictionless_rate false)
    skip_ratios+=($(awk -v a=$on -v b=$off 'BEGIN {printf "%.3f", a / b}'))
  done
  printf 'quick-frictionless rotation_skip_paired_ratio=%s (rounds: %s)\n' \
    "$(printf '%s\n' "${skip_ratios[@]}" | sort -g | sed -n 4p)" "${skip_ratios[*]}"
  bash bench/engine_throughput.sh
  bash bench/peers/run_peers.sh 2>/dev/null | grep -E "^(lammps|liggghts) "
  # gouge-dem and the peers alternating under the same machine state: the ratios to read
  bash bench/head_to_head.sh 2>$out/head_to_head.log | grep -v '^#' ||
    { echo "head_to_head.sh failed: $(tail -1 $out/head_to_head.log)" >&2; exit 1; }
} | tee $results
/usr/bin/python3 - "$results" <<'PY'
import re, sys
rate = {}
for line in open(sys.argv[1]):
    m = re.match(r"(\S+) threads=(\d)(?: orientations=(\w+))?(?: sampling=(\S+))?.*median_particle_steps_per_s=([0-9.e+]+)", line)
    if m:
        name = m.group(1) + (f" orientations={m.group(3)}" if m.group(3) and m.group(3) != "all" else "")
        name += f" sampling={m.group(4)}" if m.group(4) else ""
        rate[(name, int(m.group(2)))] = float(m.group(5))
paired = re.findall(r"^head-to-head cores=(\d) peer=(\w+) rounds=(\d+) median_ratio=([0-9.]+) range=(\S+)"
                    r".*?contended_rounds=(\d+)(?: uncontended_median_ratio=([0-9.]+))?", open(sys.argv[1]).read(), re.M)
for cores, peer, rounds, ratio, span, contended, quiet in paired:
    busy = f"; {contended} rounds CONTENDED" + (f", the others {quiet}" if quiet else "") if contended != "0" else ""
    print(f"paired ratio gouge-dem/{peer} cores={cores}: {ratio} (range {span}, median of {rounds} alternating rounds, "
          f"orientations=bonded, sampled as the peers{busy})")
for t in (1, 2):
    for ours_name in ("gouge-dem", "gouge-dem orientations=bonded", "gouge-dem orientations=bonded sampling=as-peers"):
        ours = rate.get((ours_name, t))
        for peer in ("lammps", "liggghts"):
            if ours and rate.get((peer, t)):
                print(f"unpaired ratio {ours_name}/{peer} threads={t}: {ours / rate[(peer, t)]:.2f}")
skip = re.search(r"quick-frictionless rotation_skip_paired_ratio=([0-9.]+)", open(sys.argv[1]).read())
if skip:
    print(f"rotation skip on a frictionless run: {skip.group(1)}x (median of 7 paired rounds)")
if rate.get(("gouge-dem", 1)) and rate.get(("gouge-dem", 2)):
    print(f"gouge-dem speed-up 1 -> 2 threads: {rate[('gouge-dem', 2)] / rate[('gouge-dem', 1)]:.2f}")
PY

#!/bin/bash
# fig2's contact statistics (and probes) take the frames of the run that made their input, and
# no others. The contacts rule took every aA-end.frame*.h5 there was: after a run with
# FIG2_WINDOW=0.05 and another with 0.02 (its series removed), the table listed the earlier
# run's five frames. Now the run's rule removes the frames (and the rolling restart) of a run
# of another command before it starts, and keeps those of an interrupted run of the same
# command, which --resume continues without writing them again. The runs here are a stand-in
# for perturb (PERTURB=fake) that writes the frames perturb would (copies of its input, so that
# bin/analyze-contacts reads them) and can stop half-way as perturb does when interrupted.
set -euo pipefail
root=$(cd "$EXAMPLES/.." && pwd)
unset SCENE MAKEFLAGS MFLAGS
cat > fake-perturb <<'FAKE'
#!/bin/bash
# fake-perturb --in IN ... --output.frame_every F --output.frame_end E --out OUT --series S
set -eu
while [ $# -gt 0 ]; do
  case $1 in
    --in) in=$2; shift ;; --output.frame_every) every=$2; shift ;; --output.frame_end) end=$2; shift ;;
    --out) out=$2; shift ;; --series) series=$2; shift ;;
  esac
  shift
done
stem=${out%.h5}
t=$(/usr/bin/python3 -c "import h5py; print(float(h5py.File('$in', 'r')['gouge/stick'].attrs['time']))")
n=$(awk "BEGIN { print int(($end - $t) / $every + 1e-9) }")
first=1
[ -e "$stem.restart.h5" ] && first=$(( $(cat "$stem.restart.h5") + 1 ))   # resumes after the restart's frame
for ((k = first; k <= n; k++)); do
  if [ "${FAKE_STOP_AFTER:-0}" -gt 0 ] && [ "$k" -gt "$FAKE_STOP_AFTER" ]; then
    echo $((k - 1)) > "$stem.restart.h5"; exit 130                       # interrupted: restart kept
  fi
  cp "$in" "$(printf '%s.frame%05d.h5' "$stem" "$k")"
done
cp "$in" "$out" && cp "$in" "$series"
FAKE
chmod +x fake-perturb
trig=$PWD/trig
mkdir -p "$trig/event1" && touch "$trig/event1/modulus.h5"   # newer than the event: not remade
run=$trig/event1/fig2
contacts=$run/a5e-6-contacts.csv
fig2() { make -s -C "$root" "$contacts" TRIG_RUN="$trig" FIG2_EVENT=event1 FIG2_AMPLITUDES=5e-6 PERTURB="$PWD/fake-perturb" "$@"; }
# rows CSV: the frames a contacts table lists (the start checkpoint is its first row).
rows() { grep -v '^#' "$1" | tail -n +2 | wc -l; }

fig2 FIG2_WINDOW=0.05
[ "$(rows "$contacts")" = 6 ] || { echo "window 0.05: $(rows "$contacts") rows, expected 6 (start + 5 frames)"; exit 1; }
rm "$run/a5e-6.h5"
fig2 FIG2_WINDOW=0.02 FIG2_PROBE_STRIDE=2
[ "$(rows "$contacts")" = 3 ] ||
  { echo "window 0.02 after 0.05: $(rows "$contacts") rows, expected 3 (start + 2 frames): $(ls "$run")"; exit 1; }

# Interrupted after two frames, then resumed: the two frames of the interrupted run stay.
rm "$run/a5e-6.h5"
status=0
FAKE_STOP_AFTER=2 fig2 FIG2_WINDOW=0.04 2> /dev/null || status=$?
[ "$status" != 0 ] && [ ! -e "$run/a5e-6.h5" ] && [ -e "$run/a5e-6-end.frame00002.h5" ] || { echo "the interrupted run: $(ls "$run")"; exit 1; }
fig2 FIG2_WINDOW=0.04
[ "$(rows "$contacts")" = 5 ] || { echo "resumed: $(rows "$contacts") rows, expected 5 (start + 4 frames): $(ls "$run")"; exit 1; }
echo "fig2 takes only the frames of the run that made its input"

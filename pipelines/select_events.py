#!/usr/bin/python3
"""Chooses the reference events of the triggering figures from the stick-phase checkpoints of a
reference run, and copies them as event1.h5, event2.h5, ... into --out with a table events.csv.

usage: select_events.py SERIES.h5 STICK.h5... --out DIR [--count 3] [--release 0.3] [--margin 0.01]

An event qualifies when every microslip between its checkpoint and its onset stays clear of
the match rule (perturb's default: a drop of at least release * drop, down to mu_peak - release *
drop) by --margin, either in the level it reaches or in its drop, so that no round-off
perturbation can turn one of them into "the" slip; of those, the longest stick phases
(recurrence) are kept, since the 30 % of the phase left after the checkpoint must stand well
above the noise floor.
"""
import argparse
import os
import re
import shutil

import h5py

from atomic_outputs import Outputs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("series")
    ap.add_argument("sticks", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--count", type=int, default=3)
    ap.add_argument("--release", type=float, default=0.3)
    ap.add_argument("--margin", type=float, default=0.01)
    a = ap.parse_args()
    with h5py.File(a.series, "r") as f:
        ev = {k: f["gouge/slip_events"][k][:] for k in ("t_start", "t_end", "mu_start", "mu_end", "drop")}
    rows = []
    for path in a.sticks:
        with h5py.File(path, "r") as f:
            g = {k: float(v) for k, v in f["gouge/stick"].attrs.items()}
        level = g["mu_peak"] - a.release * g["mu_drop"]
        min_drop = a.release * g["mu_drop"]
        margins = [max(m1 - level, min_drop - d) for t0, m1, d in zip(ev["t_start"], ev["mu_end"], ev["drop"])
                   if g["time"] <= t0 < g["slip_onset"] - 1e-9]
        worst = min(margins) if margins else float("inf")
        rows.append(dict(path=path, time=g["time"], onset=g["slip_onset"], recurrence=g["recurrence"],
                         drop=g["mu_drop"], level=level, microslips=len(margins), worst_margin=worst,
                         ok=worst >= a.margin and g["recurrence"] > 0))
    chosen = sorted([r for r in rows if r["ok"]], key=lambda r: -r["recurrence"])[: a.count]
    chosen.sort(key=lambda r: r["time"])
    os.makedirs(a.out, exist_ok=True)
    table = os.path.join(a.out, "events.csv")
    # The checkpoints and the table appear together, the table last (pipelines/atomic_outputs.py);
    # an eventN.h5 of an earlier selection beyond this one's count goes (the figures take every
    # event*.h5 of the folder).
    with Outputs(target=table) as outputs:
        outputs.check(table, *(os.path.join(a.out, f"event{k}.h5") for k in range(1, len(chosen) + 1)))
        write(a, rows, chosen, table, outputs)
        chosen_names = {f"event{k}.h5" for k in range(1, len(chosen) + 1)}
        for name in os.listdir(a.out):
            if re.fullmatch(r"event[0-9]+\.h5", name) and name not in chosen_names:
                outputs.discard(os.path.join(a.out, name))
    for r in rows:
        print(f"{r['path']}: t {r['time']:.2f}, onset {r['onset']:.2f}, recurrence {r['recurrence']:.2f}, drop "
              f"{r['drop']:.3f}, {r['microslips']} microslips (worst margin {r['worst_margin']:.3f})"
              + (f" -> {r['name']}" if "name" in r else ""))


def write(a, rows, chosen, table, outputs):
    for k, r in enumerate(chosen, 1):
        r["name"] = f"event{k}"
        shutil.copyfile(r["path"], outputs.part(os.path.join(a.out, f"event{k}.h5")))
    with outputs.open(table) as out:
        out.write(f"# chosen from {a.series}: qualifying microslip margin >= {a.margin} at release {a.release}, "
                  f"longest recurrence first\n")
        out.write("# units: name [label]; source [file]; checkpoint_time [t0]; slip_onset [t0]; recurrence [t0]; "
                  "drop [1]; match_level [1]; microslips [1]; worst_margin [1]; qualifies [flag]\n")
        out.write("name,source,checkpoint_time,slip_onset,recurrence,drop,match_level,microslips,worst_margin,qualifies\n")
        for r in rows:
            out.write(f"{r.get('name', '')},{r['path']},{r['time']:.6g},{r['onset']:.6g},{r['recurrence']:.6g},"
                      f"{r['drop']:.4g},{r['level']:.4g},{r['microslips']},{r['worst_margin']:.4g},{r['ok']}\n")


if __name__ == "__main__":
    main()

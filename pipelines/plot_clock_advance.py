#!/usr/bin/python3
"""Plots a clock-advance table (clock-advance --out TABLE.csv) as the paper's Fig. 3.

usage: plot_clock_advance.py fig3a|fig3b|figS-vibration|figS-directions|figS-stick-fraction TABLE.csv OUT.png

fig3a: normalised clock advance against strain, one symbol per event, the noise floor of each
event shaded. fig3b: one curve per frequency, and an inset of the threshold strain against
frequency with the wavelength over the mean gouge grain diameter on its top axis.
figS-vibration: one curve per direction and duration. Runs without a slip by their end are drawn
as open symbols at their lower bound of delay. Writes OUT.png, OUT.pdf, and OUT-points.csv with
the plotted numbers under the table's provenance lines, all three renamed into place together,
OUT.png (the make target) last (pipelines/atomic_outputs.py).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy  # noqa: E402

from atomic_outputs import Outputs  # noqa: E402

MARKERS = "o^sDvP*X"


def read_table(path):
    header, rows = [], []
    with open(path) as f:
        lines = f.read().splitlines()
    header = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    for r in csv.DictReader(body):
        rows.append(r)
    return header, rows


def num(text):
    return float(text) if text not in ("", None) else math.nan


def is_twin(r):
    """A vibrated twin: a jittered start timed against its own null member (clock-advance's twin_jitter)."""
    return num(r.get("twin_jitter", "")) > 0


def curve_key(figure, r, with_twin=True):
    if figure == "fig3a":
        return r["event"]
    if figure == "fig3b":
        return f"{float(r['frequency_hz']):g} Hz"
    if figure == "figS-stick-fraction":
        # A twin is its seed and jitter (clock-advance's twin_seed, twin_jitter; 0 for other runs).
        at = f"from {float(r['vibration_stick_fraction']):.2f} of the stick phase"
        if with_twin and is_twin(r):
            return at + f", twin {int(num(r['twin_seed']))} (jitter {num(r['twin_jitter']):g})"
        return at
    if figure == "figS-directions":
        return f"{r['event']} {r['direction'].upper()}"
    return f"{r['direction'].upper()}, {float(r['duration_t0']):g} t0"


NUMBERS = ["no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]


def count(n, noun, plural=None):
    """'one reference event', 'three reference events'."""
    return f"{NUMBERS[n] if n < len(NUMBERS) else n} {noun if n == 1 else plural or noun + 's'}"


def describe(figure, rows):
    """The title: what the table holds (its events, frequencies, directions), not what the
    full figure target would run."""
    events = sorted({r["event"] for r in rows})
    names = f" ({', '.join(events)})" if len(events) < 4 else ""
    hz = sorted({float(r["frequency_hz"]) for r in rows})
    freq = f"{hz[0]:g} Hz" if len(hz) == 1 else count(len(hz), "frequency", "frequencies")
    dirs = sorted({r["direction"].upper() for r in rows})
    durs = sorted({float(r["duration_t0"]) for r in rows})
    dur = ", ".join(f"{d:g}" for d in durs) + " t0"
    if figure == "fig3a":
        return f"Fig. 3a: {count(len(events), 'reference event')}{names}, {freq}, {', '.join(dirs)}"
    if figure == "fig3b":
        return f"Fig. 3b: {count(len(events), 'event')}{names}, {freq}"
    if figure == "figS-vibration":
        return f"{count(len(events), 'event')}{names}: directions and durations, {freq}"
    if figure == "figS-directions":
        return f"{', '.join(dirs)} for {count(len(events), 'event')}{names}, {freq}, {dur}"
    if figure == "figS-stick-fraction":
        return f"{count(len(events), 'event')}{names}, vibration later in the stick phase, {freq}, {', '.join(dirs)}"
    return figure


def main():
    figure, table, out = sys.argv[1:4]
    header, rows = read_table(table)
    if not rows:
        sys.exit(f"{table}: no runs in the table")
    curves = {}
    for r in rows:
        curves.setdefault(curve_key(figure, r), []).append(r)
    if figure == "fig3b":  # the paper's inset, drawn beside the main panel so it hides no data
        fig, (ax, inset) = plt.subplots(1, 2, figsize=(10, 4.6), gridspec_kw={"width_ratios": [2.2, 1]})
    else:
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
    floors = {}
    points = []
    start_colours, labelled_twins = {}, set()
    for k, (name, rs) in enumerate(sorted(curves.items(), key=lambda kv: (len(kv[0]), kv[0]))):
        rs.sort(key=lambda r: num(r["strain"]))
        marker = MARKERS[k % len(MARKERS)]
        xs = [num(r["strain"]) for r in rs]
        ys = [num(r["clock_advance"]) for r in rs]
        # A vibrated twin (a jittered start, timed against its own null member) is drawn thin,
        # in its start's colour; the legend names the twins of a start once.
        style = {"marker": marker, "linestyle": "-", "label": name}
        if is_twin(rs[0]):
            start = curve_key(figure, rs[0], with_twin=False)
            style = {"marker": ".", "linestyle": "--", "linewidth": 0.8, "alpha": 0.7,
                     "color": start_colours.setdefault(start, f"C{len(start_colours)}"),
                     "label": f"{start}: jittered twins" if start not in labelled_twins else None}
            labelled_twins.add(start)
        elif figure == "figS-stick-fraction":
            style["color"] = start_colours.setdefault(name, f"C{len(start_colours)}")
        line, = ax.plot([x for x, y in zip(xs, ys) if not math.isnan(y)], [y for y in ys if not math.isnan(y)],
                        **style)
        censored = [(x, -num(r["delay_at_least"])) for x, r in zip(xs, rs) if math.isnan(num(r["clock_advance"]))]
        if censored:
            ax.plot(*zip(*censored), marker=marker, linestyle="none", markerfacecolor="none", color=line.get_color())
        for r in rs:
            floors[r["event"]] = num(r["noise_floor"])
            points.append((name, r["strain"], r["clock_advance"], r["delay_at_least"], r["significant"],
                           r["threshold_strain"]))
    # Each event has its own null ensemble and floor: the band is the lowest, and an event whose
    # floor lies above it gets dotted lines of its own (one band would hide its neighbours'
    # significant runs, or show the noisy event's runs as significant).
    floor = min(floors.values())
    ax.axhspan(-floor, floor, color="0.85", zorder=0, label=f"noise floor (±{floor:.2g})")
    for k, (event, f) in enumerate(sorted(floors.items())):
        if f > floor * (1 + 1e-9):
            style = {"color": "0.35", "linestyle": (0, (1, 2 + k)), "linewidth": 1.0}
            ax.axhline(f, label=f"{event} noise floor (±{f:.2g})", **style)
            ax.axhline(-f, **style)
    ax.axhline(0, color="0.5", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("vibration strain ε = A / λ")
    ax.set_ylabel("normalised clock advance (t_ref − t_pert) / T_rec")
    title = describe(figure, rows)
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper left")
    if figure == "fig3b":
        pts = []
        for name, rs in curves.items():
            t = num(rs[0]["threshold_strain"])
            f = num(rs[0]["frequency_hz"])
            ratio = num(rs[0]["wavelength_L0"]) / num(rs[0]["mean_diameter_L0"])
            largest = max(num(r["strain"]) for r in rs)
            pts.append((f, t, ratio, largest))
        pts.sort()
        found = [(f, t * 1e6) for f, t, _, _ in pts if not math.isnan(t)]
        if found:
            inset.plot(*zip(*found), "ko-", markersize=3)
        # A frequency without a threshold in range: its threshold lies above the largest strain
        # tried, an open triangle there (left out, it would look like a gap in the sweep).
        above = [(f, largest * 1e6) for f, t, _, largest in pts if math.isnan(t)]
        if above:
            inset.plot(*zip(*above), "k^", markerfacecolor="none", markersize=6, linestyle="none",
                       label="none up to this strain")
            inset.legend(fontsize=7, loc="best")
        inset.set_xlabel("frequency (Hz)", fontsize=9)
        inset.set_ylabel("threshold strain ε (10⁻⁶)", fontsize=9)
        inset.tick_params(labelsize=7)
        # λ/d = c / f both ways; matplotlib also passes 0 and the far ends of the axis, where the
        # quotient is infinite: that is the right value there, not a warning.
        product = pts[0][2] * pts[0][0] if pts else 1.0

        def reciprocal(v):
            with numpy.errstate(divide="ignore"):
                return product / numpy.asarray(v, dtype=float)

        top = inset.secondary_xaxis("top", functions=(reciprocal, reciprocal))
        top.set_xlabel("λ / mean grain diameter", fontsize=9)
        top.set_xticks([10, 5, 3, 2, 1.5, 1.25])  # λ/d falls as 1/f: spread the labels over the high frequencies
        top.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        top.tick_params(labelsize=7)
    fig.tight_layout()
    stem = os.path.splitext(out)[0]
    csv_path = stem + "-points.csv"
    # OUT.png is the make target: written last (pipelines/atomic_outputs.py).
    with Outputs(target=out) as outputs:
        outputs.check(csv_path, stem + ".pdf", out)
        with outputs.open(csv_path) as f:
            f.write("\n".join(header) + "\n" + f"# figure: {figure} from {table}\n")
            f.write(f"# title: {title}\n")
            f.write("# units: curve [label]; strain [1]; clock_advance [1 (of the recurrence interval T_rec)]; "
                    "delay_at_least [1 (of T_rec)]; significant [flag]; threshold_strain [1]\n")
            f.write("curve,strain,clock_advance,delay_at_least,significant,threshold_strain\n")
            for p in points:
                f.write(",".join(str(v) for v in p) + "\n")
        outputs.savefig(fig, stem + ".pdf", dpi=150)
        outputs.savefig(fig, out, dpi=150)


if __name__ == "__main__":
    main()

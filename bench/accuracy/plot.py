#!/usr/bin/python3
"""make bench-accuracy: work-precision plot and tables from RUN/{impact,packing,quick,skin}.csv
(and the quick runs' series in RUN/quick/). Draws RUN/work_precision.png (error on x, CPU
time on y, each point labelled with its dt as a fraction of the critical step) and prints the
tables as markdown (docs/accuracy.md holds the last ones).

usage: plot.py RUN
"""
import csv
import math
import statistics
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    try:
        lines = [l for l in open(path) if not l.startswith("#")]
    except FileNotFoundError:
        return []
    rows = list(csv.DictReader(lines))
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except (TypeError, ValueError):
                pass
    return rows


def label(f):
    return f"1/{round(1 / f)}"


def finite_nonzero(x):
    return isinstance(x, float) and math.isfinite(x) and x != 0


def curve(ax, rows, xkey, ykey, name, style="o-"):
    """One work-precision line of |x| against y; points with zero or undefined error (the
    reference run itself) are left out."""
    pts = [(abs(r[xkey]), r[ykey], r["dt_fraction"]) for r in rows if finite_nonzero(r.get(xkey))]
    if not pts:
        return
    line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=name)
    for x, y, f in pts:
        ax.annotate(label(f), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6, color=line.get_color())


def spread(ax, values, name, color):
    """Dotted vertical line at the largest twin difference: the chaotic spread of a quantity
    (differences of dt runs left of it are resolved, right of it they are not)."""
    vals = [v for v in values if finite_nonzero(v)]
    if vals:
        ax.axvline(max(vals), color=color, ls=":", lw=1.2)
        ax.text(max(vals), 0.98, " " + name, rotation=90, va="top", fontsize=6, color=color,
                transform=ax.get_xaxis_transform())


def fmt(x, digits=2):
    if not isinstance(x, float) or not math.isfinite(x):
        return "-"
    return f"{x:.{digits}g}" if x != 0 else "0"


def table(title, head, rows):
    print(f"\n{title}\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")


def series(run, name):
    f = h5py.File(f"{run}/quick/{name}-series.h5")
    return f["observables/mu/time"][...], f["observables/mu/value"][...]


def main():
    run = sys.argv[1]
    impact, packing = read(run + "/impact.csv"), read(run + "/packing.csv")
    quick, skin = read(run + "/quick.csv"), read(run + "/skin.csv")
    for r in impact:
        r["us"] = 1e6 * r["cpu_s_per_impact"]
    fig, axes = plt.subplots(3, 3, figsize=(16, 14))

    ax = axes[0, 0]
    for e in (0.3, 0.7, 1.0):
        curve(ax, [r for r in impact if r["law"] == "linear" and r["e"] == e], "e_err_rms", "us",
              f"linear e={e}")
    for e in (0.3, 0.7):
        curve(ax, [r for r in impact if r["law"] == "linear_overlap" and r["e"] == e], "e_err_rms", "us",
              f"linear e={e}, overlap dashpot", "x:")
    curve(ax, [r for r in impact if r["law"] == "hertz"], "e_err_rms", "us", "Hertz, elastic", "s--")
    ax.set(title="two-sphere impact: restitution", xlabel="relative error (rms over 16 touch phases)",
           ylabel="CPU time per impact (us)")

    ax = axes[0, 1]
    for e in (0.3, 0.7, 1.0):
        curve(ax, [r for r in impact if r["law"] == "linear" and r["e"] == e], "tc_err_rms", "us",
              f"linear e={e}: t_c")
    hz = [r for r in impact if r["law"] == "hertz"]
    curve(ax, hz, "tc_err_rms", "us", "Hertz: t_c", "s--")
    curve(ax, hz, "peak_err_rms", "us", "Hertz: peak overlap", "^--")
    ax.set(title="two-sphere impact: contact duration", xlabel="relative error (rms over touch phases)",
           ylabel="CPU time per impact (us)")

    ax = axes[0, 2]
    sweep = [r for r in packing if r["role"] == "sweep"]
    twins = [r for r in packing if r["role"] == "twin"]
    for r in sweep + twins:
        same = [s for s in sweep if s["packing"] == r["packing"]]
        finest = min(same, key=lambda s: s["dt_fraction"])
        partner = min(same, key=lambda s: abs(s["dt_fraction"] - r["dt_fraction"]))
        r["drift_abs"] = abs(r["drift_rel_KE"])
        r["vs_finest"] = abs(r["drift_rel_KE"] - finest["drift_rel_KE"])
        r["vs_partner"] = abs(r["drift_rel_KE"] - partner["drift_rel_KE"])
    fl = [r for r in sweep if r["packing"] == "frictionless"]
    fr = [r for r in sweep if r["packing"] != "frictionless"]
    curve(ax, fl, "drift_abs", "cpu_s", "frictionless: |drift| / mean KE")
    curve(ax, fl, "fluct_rel_E", "cpu_s", "frictionless: rms fluctuation / E", "o:")
    curve(ax, fr, "vs_finest", "cpu_s", "frictional: |drift - drift(finest)| / mean KE", "s-")
    spread(ax, [t["vs_partner"] for t in twins if t["packing"] == "frictionless"], "frictionless: twin", "C0")
    spread(ax, [t["vs_partner"] for t in twins if t["packing"] != "frictionless"], "frictional: twin", "C2")
    ax.set(title="undamped jammed packing (256 spheres): energy", xlabel="energy error",
           ylabel="CPU time (s, median of runs)")

    qs = [r for r in quick if r["role"] == "sweep"]
    qt = [r for r in quick if r["role"] == "twin"]
    ax = axes[1, 0]
    curve(ax, qs, "s1_t_diff", "cpu_s", "slip 1 (first slip): onset")
    curve(ax, qs, "s2_t_diff", "cpu_s", "slip 2 (largest after it): onset", "s-")
    spread(ax, [r["s1_t_diff"] for r in qt], "slip 1: twins", "C0")
    spread(ax, [r["s2_t_diff"] for r in qt], "slip 2: twins", "C1")
    ax.set(title="quick preset: slip time against the finest run", xlabel="|onset difference| (t0; sampled every 0.002)",
           ylabel="CPU time (s, one run)")

    ax = axes[1, 1]
    curve(ax, qs, "s1_drop_diff", "cpu_s", "slip 1: mu drop")
    curve(ax, qs, "s2_drop_diff", "cpu_s", "slip 2: mu drop", "s-")
    curve(ax, qs, "mean_mu_diff", "cpu_s", "mean mu over the run", "^-")
    spread(ax, [r["s1_drop_diff"] for r in qt], "slip 1 drop: twins", "C0")
    spread(ax, [r["mean_mu_diff"] for r in qt], "mean mu: twins", "C2")
    ax.set(title="quick preset: friction against the finest run", xlabel="|difference| (mu)",
           ylabel="CPU time (s, one run)")

    ax = axes[1, 2]
    curve(ax, qs, "mu_rms_diff_0.01", "cpu_s", "mu(t), first 0.01 t0")
    curve(ax, qs, "mu_rms_diff_0.05", "cpu_s", "mu(t), first 0.05 t0", "s-")
    spread(ax, [r["mu_rms_diff_0.01"] for r in qt], "0.01 t0: twins", "C0")
    spread(ax, [r["mu_rms_diff_0.05"] for r in qt], "0.05 t0: twins", "C1")
    ax.set(title="quick preset: mu(t) before the first slip", xlabel="rms difference from the finest run (mu)",
           ylabel="CPU time (s, one run)")

    for ax in list(axes[0]) + list(axes[1]):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7, loc="lower left")

    # mu(t) of every run, and its distance from the reference: the sweep against the finest
    # dt, the twins against the preset's dt.
    if qs:
        finest = min(qs, key=lambda r: r["dt_fraction"])
        partner = min(qs, key=lambda r: abs(r["dt_fraction"] - (qt[0]["dt_fraction"] if qt else 0.2)))
        t_ref, mu_ref = series(run, finest["name"])
        t_par, mu_par = series(run, partner["name"])
        for r in qs + qt:
            t, mu = series(run, r["name"])
            twin = r["role"] == "twin"
            name = r["name"] if twin else label(r["dt_fraction"])
            axes[2, 0].plot(t, mu, lw=0.7, ls="--" if twin else "-", label=name)
            if r is finest:
                continue
            tr, mr = (t_par, mu_par) if twin else (t_ref, mu_ref)
            d = np.abs(mu - np.interp(t, tr, mr))
            axes[2, 1].semilogy(t, np.maximum(d, 1e-16), lw=0.7, ls="--" if twin else "-",
                                label=f"{name} - {label(partner['dt_fraction']) if twin else label(finest['dt_fraction'])}")
        axes[2, 0].set(title="quick preset: mu(t) of every run", xlabel="t (t0)", ylabel="mu")
        axes[2, 1].set(title="|mu - mu_ref|: dt runs against the finest, twins (dashed) against theirs",
                       xlabel="t (t0)", ylabel="|difference| (mu)")
        for ax in axes[2, :2]:
            ax.grid(True, lw=0.3)
            ax.legend(fontsize=6, ncol=2)

    ax = axes[2, 2]
    if skin:
        names = [fmt(r["skin"]) for r in skin]
        ax.bar(names, [r["cpu_s"] for r in skin], color="C0", alpha=0.7, label="process CPU (median)")
        ax.plot(names, [r["loop_s"] for r in skin], "ko-", label="shear loop, wall (median)")
        for k, r in enumerate(skin):
            ax.text(k, r["cpu_s"] / 2, "bit-identical" if r["bit_identical"] == "yes" else "differs", ha="center",
                    fontsize=7, rotation=90)
        ax.legend(fontsize=7)
    ax.set(title="quick preset at the preset dt: neighbour skin", xlabel="neighbor.skin", ylabel="time (s)")
    # CPU time, not wall time, on the work axes: on the shared machine the wall time of a
    # single-threaded run mostly measures the other jobs (the CSV files carry both).
    fig.suptitle("gouge-dem work-precision (make bench-accuracy). Labels: dt as a fraction of the critical step; "
                 "dotted: chaotic spread from twins with dt x (1 + k 1e-12)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(run + "/work_precision.png", dpi=100)

    # Tables.
    rows = []
    for f in sorted({r["dt_fraction"] for r in impact}, reverse=True):
        at = {(r["law"], r["e"]): r for r in impact if r["dt_fraction"] == f}
        cells = [label(f), fmt(at[("linear", 1.0)]["steps_per_contact"], 3)]
        for e in (0.3, 0.7, 1.0):
            r = at[("linear", e)]
            cells.append(f"{fmt(r['e_err_mean'])} / {fmt(r['e_err_rms'])} / {fmt(r['e_err_max'])}")
        for e in (0.3, 0.7, 1.0):
            cells.append(fmt(at[("linear", e)]["tc_err_rms"]))
        h = at[("hertz", 1.0)]
        cells += [fmt(h["steps_per_contact"], 3), fmt(h["tc_err_rms"]), fmt(h["peak_err_rms"]),
                  fmt(at[("linear", 1.0)]["us"])]
        rows.append(cells)
    table("two-sphere impact (relative errors against the closed form)",
          ["dt", "linear: steps/contact", "e=0.3: e err mean / rms / max", "e=0.7: e err", "e=1: e err",
           "t_c err e=0.3 (rms)", "t_c err e=0.7", "t_c err e=1", "Hertz: steps/contact", "Hertz t_c err",
           "Hertz peak err", "CPU us/impact (linear e=1)"], rows)

    # Damped restitution by dashpot scheme (contact.damping_scheme): the largest error over the
    # touch phases, the number docs/physics.md promises below 0.5 % at the default step.
    rows = []
    for f in sorted({r["dt_fraction"] for r in impact}, reverse=True):
        at = {(r["law"], r["e"]): r for r in impact if r["dt_fraction"] == f}
        cells = [label(f)]
        cells += [f"{fmt(at[('linear_overlap', e)]['e_err_mean'])} / {fmt(at[('linear_overlap', e)]['e_err_max'])}"
                  for e in (0.3, 0.5, 0.7, 0.9) if ("linear_overlap", e) in at]
        cells += [f"{fmt(at[('linear', e)]['e_err_mean'])} / {fmt(at[('linear', e)]['e_err_max'])}"
                  for e in (0.3, 0.5, 0.7, 0.9) if ("linear", e) in at]
        rows.append(cells)
    table("damped restitution, relative error mean / max over the touch phases",
          ["dt", "overlap e=0.3", "overlap e=0.5", "overlap e=0.7", "overlap e=0.9", "velocity e=0.3",
           "velocity e=0.5", "velocity e=0.7", "velocity e=0.9"], rows)

    table("undamped jammed packing, 256 spheres (drift = fitted slope x run time)",
          ["dt", "packing", "steps", "drift / E", "drift / mean KE", "differs from finest (twin: from its partner) / KE",
           "rms fluct / E", "sliding fraction", "wall s", "CPU s"],
          [[label(r["dt_fraction"]) + (" x(1+1e-12)" if r["role"] == "twin" else ""),
            r["packing"] + (" (twin)" if r["role"] == "twin" else ""), str(int(r["steps"])), fmt(r["drift_rel_E"]),
            fmt(r["drift_rel_KE"]), fmt(r["vs_partner" if r["role"] == "twin" else "vs_finest"]), fmt(r["fluct_rel_E"]), fmt(r["sliding_fraction"]),
            fmt(r["wall_s"], 3), fmt(r["cpu_s"], 3)] for r in packing])

    rows = []
    for r in quick:
        name = label(r["dt_fraction"]) + (" " + r["name"] if r["role"] == "twin" else "")
        rows.append([name, fmt(r["s1_t"], 5), fmt(r["s1_drop"], 3), fmt(r["s2_t"], 5), fmt(r["s2_drop"], 3),
                     str(int(r["n_large"])), fmt(r["mean_mu"], 4), fmt(r["s1_t_diff"]), fmt(r["s1_drop_diff"]),
                     fmt(r["s2_t_diff"]), fmt(r["s2_drop_diff"]), fmt(r["mean_mu_diff"]), fmt(r["mu_rms_diff_0.01"]),
                     fmt(r["mu_rms_diff_0.05"]), fmt(r["departure_t"], 3), fmt(r["wall_s"], 3), fmt(r["cpu_s"], 3)])
    table("quick preset from the prepared state (differences: sweep against the finest dt, twins against the preset dt)",
          ["dt", "slip 1 onset", "drop 1", "slip 2 onset", "drop 2", "large slips", "mean mu", "d onset 1",
           "d drop 1", "d onset 2", "d drop 2", "d mean mu", "mu rms diff 0.01 t0", "mu rms diff 0.05 t0",
           "mu departs by 0.01 after (t0)", "wall s", "CPU s"], rows)
    if qt:
        family = [partner] + qt
        cells = []
        for key, digits in (("s1_t", 4), ("s1_drop", 3), ("s2_t", 4), ("s2_drop", 3), ("mean_mu", 4)):
            # A run without that slip has NaN there; the scatter is over the runs that have it.
            vals = [r[key] for r in family if math.isfinite(r[key])]
            cells.append(f"{statistics.mean(vals):.{digits}f} +- {statistics.stdev(vals):.2g} ({len(vals)} runs)"
                         if len(vals) >= 2 else "-")
        table(f"the preset dt and its {len(qt)} twins: mean +- standard deviation (the chaotic scatter of one run)",
              ["slip 1 onset", "drop 1", "slip 2 onset", "drop 2", "mean mu"], [cells])

    table("neighbour skin at the preset dt (medians)",
          ["skin", "runs", "CPU s", "wall s", "shear loop s", "loop s of each run", "bit-identical to the preset skin"],
          [[fmt(r["skin"]), str(int(r["runs"])), fmt(r["cpu_s"], 3), fmt(r["wall_s"], 3), fmt(r["loop_s"], 3),
            str(r["loop_runs"]), r["bit_identical"]] for r in skin])
    print(f"\nwrote {run}/work_precision.png")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The paper's Fig. 2 from the fig2 runs (pipelines/fig2.mk): (a) mu, (b) shear modulus G,
(c) coordination number against time for the reference and the perturbed runs, the vibration
interval shaded; (d) total, (e) weak and (f) strong contacts of the gouge during the vibration.

usage: plot_fig2.py --run DIR --cases a0 a2e-6 ... --probes 0 5 10 ... --out FIGDIR

Each panel is written as FIGDIR/fig2X.png, .pdf and .csv (the plotted numbers under comment
lines naming every source file with its SHA-256 and the tool that wrote it). All 18 files are
written under temporary names and renamed into place together, fig2a.png (the make target)
last; a failure leaves none of them changed (pipelines/atomic_outputs.py).
"""
import argparse
import csv
import hashlib
import math
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_outputs import Outputs  # noqa: E402


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def read_csv(path):
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if l and not l.startswith("#")]
    return list(csv.DictReader(lines))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True)
    ap.add_argument("--cases", nargs="+", required=True)
    ap.add_argument("--probes", nargs="+", type=int, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    runs, sources = {}, []
    for case in a.cases:
        series = os.path.join(a.run, case + ".h5")
        sources.append(series)
        with h5py.File(series, "r") as f:
            p = f["gouge/perturbation"].attrs
            tv, dur = float(p["vibration_start"]), float(p["duration"])
            strain = float(p["strain"]) if str(p["strain"]) != "nan" else math.nan
            t = f["observables/mu/time"][:] - tv
            run = dict(t=t, mu=f["observables/mu/value"][:], cn=f["observables/coordination_number/value"][:],
                       strain=strain, duration=dur, amplitude=float(p["amplitude"]))
        contacts = os.path.join(a.run, case + "-contacts.csv")
        sources.append(contacts)
        rows = read_csv(contacts)
        run["frames"] = [dict(t=float(r["time"]) - tv, total=int(r["contacts"]), weak=int(r["weak"]),
                              strong=int(r["strong"])) for r in rows]
        g = []
        frame = None
        for k in a.probes:
            path = os.path.join(a.run, f"{case}-G", f"{k}.csv")
            sources.append(path)
            rows = read_csv(path)
            values = {r["quantity"]: float(r["value"]) for r in rows}
            if "shear_modulus" in values:
                # Frame k lies k frame intervals after the start (the vibration starts there).
                frame = run["frames"][1]["t"] if len(run["frames"]) > 1 else 0.01
                g.append((k * frame, values["shear_modulus"]))
        run["G"] = g
        name = "reference" if run["amplitude"] == 0 else f"ε = {strain:.2g}"
        runs[name] = run
    header = "".join(f"# source: {s} sha256 {sha(s)}\n" for s in sources)
    os.makedirs(a.out, exist_ok=True)
    with Outputs(target=os.path.join(a.out, "fig2a.png")) as outputs:
        outputs.check(*(os.path.join(a.out, f"fig2{letter}.{ext}") for letter in "abcdef" for ext in ("csv", "pdf", "png")))
        draw(a, runs, header, outputs)


def draw(a, runs, header, outputs):
    """The six panels, each under the temporary names of `outputs`."""
    dur = next(iter(runs.values()))["duration"]

    def panel(letter, ylabel, unit, curves, xlim=None, title=""):
        """curves: name -> (xs, ys); unit: of the values (model units, "1" for a number). One PNG,
        PDF and CSV per panel."""
        fig, ax = plt.subplots(figsize=(6, 3.6))
        for name, (xs, ys) in curves.items():
            style = dict(color="k", linewidth=1.6) if name == "reference" else dict(linewidth=1.0)
            ax.plot(xs, ys, label=name, marker="o" if len(xs) < 60 else None, markersize=3, **style)
        ax.axvspan(0, dur, color="0.88", zorder=0)
        ax.set_xlabel("t − t_v (t0)")
        ax.set_ylabel(ylabel)
        if xlim:
            ax.set_xlim(*xlim)
        ax.set_title(f"Fig. 2{letter} {title}", fontsize=10)
        ax.legend(fontsize=7)
        fig.tight_layout()
        stem = os.path.join(a.out, f"fig2{letter}")
        outputs.savefig(fig, stem + ".png", dpi=150)
        outputs.savefig(fig, stem + ".pdf", dpi=150)
        plt.close(fig)
        with outputs.open(stem + ".csv") as out:
            out.write(header + f"# fig2{letter}: {ylabel} against t - t_v (t0); vibration 0..{dur} t0\n")
            out.write(f"# units: curve [label]; t_minus_tv_t0 [t0]; value [{unit}]; model units L0 = 150e-6 m, "
                      "t0 = 1 s, M0 = 1 kg\n")
            out.write("curve,t_minus_tv_t0,value\n")
            for name, (xs, ys) in curves.items():
                for x, y in zip(xs, ys):
                    out.write(f"{name},{x:.6g},{y:.8g}\n")

    span = max(r["t"][-1] for r in runs.values())
    panel("a", "friction coefficient μ", "1", {n: (r["t"], r["mu"]) for n, r in runs.items()}, (-0.02, min(span, 0.6)))
    panel("b", "shear modulus G (model units; ×6667 Pa)", "M0/(L0 t0^2)",
          {n: ([x for x, _ in r["G"]], [y for _, y in r["G"]]) for n, r in runs.items()})
    panel("c", "coordination number of the gouge", "1", {n: (r["t"], r["cn"]) for n, r in runs.items()},
          (-0.02, min(span, 0.6)))
    inside = lambda r: [f for f in r["frames"] if -1e-9 <= f["t"] <= dur + 1e-9]  # noqa: E731
    for letter, key, label in (("d", "total", "contacts"), ("e", "weak", "weak contacts (fn < <fn>)"),
                               ("f", "strong", "strong contacts (fn ≥ <fn>)")):
        panel(letter, label, "1", {n: ([f["t"] for f in inside(r)], [f[key] for f in inside(r)]) for n, r in runs.items()},
              (-0.005, dur + 0.005), "during the vibration")


if __name__ == "__main__":
    main()

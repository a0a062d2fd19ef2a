#!/usr/bin/python3
"""Plots the friction coefficient mu(t) of a shear time series with its detected slip events.

usage: plot_friction.py SERIES.h5 OUT.png [--title TEXT]

Beside OUT.png it writes the plotted numbers: OUT.csv (time, mu, gouge kinetic energy) and
OUT-events.csv (the slip events; removed, if an earlier run left one, when the series has none),
each headed by comment lines naming the source file, its SHA-256 and the source's provenance.
All three are written under temporary names and renamed into place together, OUT.png (the make
target) last; a failure leaves none of them changed (pipelines/atomic_outputs.py).
"""
import argparse
import hashlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_outputs import Outputs  # noqa: E402


def provenance_header(path, f, figure):
    """Comment lines naming the figure, the source file with its hash, and how the source was made."""
    digest = hashlib.sha256(open(path, "rb").read()).hexdigest()
    lines = [f"# figure: {figure}", f"# source: {path} sha256 {digest}"]
    if "gouge/provenance" in f:
        attrs = f["gouge/provenance"].attrs
        for key in ("tool", "version", "command_line"):
            if key in attrs:
                value = attrs[key]
                value = value.decode() if isinstance(value, bytes) else str(value)
                lines.append(f"# source {key}: {value}")
    return "\n".join(lines) + "\n"


def unit_of(dataset):
    """The dataset's unit attribute as the tools write it (dimensionless ones carry none: "1")."""
    unit = dataset.attrs.get("unit", "1")
    return unit.decode() if isinstance(unit, bytes) else str(unit)


def write_csv(outputs, path, header, columns, units, rows):
    """Written under its temporary name (outputs.open); a '# units:' line names the unit of
    every column."""
    with outputs.open(path) as out:
        out.write(header)
        out.write("# units: " + "; ".join(f"{c} [{u}]" for c, u in zip(columns, units))
                  + "; model units L0 = 150e-6 m, t0 = 1 s, M0 = 1 kg\n")
        out.write(",".join(columns) + "\n")
        for row in rows:
            out.write(",".join(f"{v:.10g}" for v in row) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("series")
    parser.add_argument("out")
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    try:
        f = h5py.File(args.series, "r")
        t = f["observables/mu/time"][...]
        mu = f["observables/mu/value"][...]
        ke = f["observables/gouge_kinetic_energy/value"][...]
        units = [unit_of(f["observables/mu/time"]), unit_of(f["observables/mu/value"]),
                 unit_of(f["observables/gouge_kinetic_energy/value"])]
        events = f["gouge/slip_events"] if "gouge/slip_events" in f else None
    except (OSError, KeyError) as err:
        sys.exit(f"plot_friction.py: {args.series}: {err}")

    fig, (ax, ax_ke) = plt.subplots(2, 1, sharex=True, figsize=(9, 5.5), height_ratios=[3, 1])
    ax.plot(t, mu, lw=0.8, color="k", label="reference")
    n_large = 0
    if events is not None and len(events["t_start"]) > 0:
        large = events["large"][...].astype(bool)
        t0, t1 = events["t_start"][...], events["t_end"][...]
        m0, m1 = events["mu_start"][...], events["mu_end"][...]
        n_large = int(large.sum())
        ax.plot(t0[large], m0[large], "v", color="tab:red", ms=6, label=f"large slip onset ({n_large})")
        ax.plot(t1[large], m1[large], "^", color="tab:blue", ms=5, label="large slip end")
        if (~large).any():
            ax.plot(t0[~large], m0[~large], ".", color="tab:orange", ms=3, label=f"microslip ({int((~large).sum())})")
    ax.set_ylabel(r"friction coefficient $\mu$")
    ax.legend(loc="lower right", fontsize=8)
    if args.title:
        ax.set_title(args.title)
    ax_ke.semilogy(t, ke, lw=0.7, color="tab:gray")
    ax_ke.set_ylabel("gouge KE")
    ax_ke.set_xlabel(r"time [$t_0$]")
    fig.text(0.01, 0.01, f"source: {args.series}", fontsize=6, color="gray")
    fig.tight_layout()

    stem = args.out[:-4] if args.out.endswith(".png") else args.out
    header = provenance_header(args.series, f, args.out)
    with Outputs(target=args.out) as out:
        out.check(stem + ".csv", stem + "-events.csv", args.out)
        write_csv(out, stem + ".csv", header, ["time", "mu", "gouge_kinetic_energy"], units, zip(t, mu, ke))
        if events is not None:
            names = ["t_start", "t_end", "mu_start", "mu_end", "drop", "ke_peak", "recurrence", "large"]
            cols = [events[n][...] for n in names]
            event_units = ["flag (1 large slip, 0 microslip)" if n == "large" else unit_of(events[n]) for n in names]
            write_csv(out, stem + "-events.csv", header, names, event_units, zip(*cols))
        else:
            out.discard(stem + "-events.csv")
        out.savefig(fig, args.out, dpi=130)
    print(f"wrote {args.out} ({len(t)} samples, {n_large} large slips)")


if __name__ == "__main__":
    main()

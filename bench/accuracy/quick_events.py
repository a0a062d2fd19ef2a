#!/usr/bin/python3
"""make bench-accuracy, quick-preset part: reads the runs of bench/accuracy/quick_runs.sh
(RUN/quick/runs.txt and the series and end states it names) and writes

  RUN/quick.csv  per dt run: the first slip and the largest one after it (onset time, mu
                 drop), window statistics (mean and std of mu, number and mean drop of large
                 slips), and the differences from the reference run (the finest dt for the
                 sweep, the preset's dt for its twins): of those, of mu(t) over short horizons,
                 and the time at which mu(t) departs from the reference;
  RUN/skin.csv   per neighbour skin: median run times and whether the end state and mu(t) are
                 bit-identical to the run at the preset's skin.

usage: quick_events.py RUN
"""
import csv
import statistics
import subprocess
import sys

import h5py
import numpy as np


def read_runs(path):
    runs = []
    for line in open(path):
        if line.startswith("#"):
            continue
        name, role, f, skin, wall, cpu, loop = line.split()
        runs.append(dict(name=name, role=role, dt_fraction=float(f), skin=float(skin), wall_s=float(wall),
                         cpu_s=float(cpu), loop_s=float(loop)))
    return runs


def parameter(path, key):
    return float(h5py.File(path)["parameters"].attrs[key])


HORIZONS = (0.01, 0.05)  # t0 after the start: before the first slip, where mu(t) is still comparable


def summary(stem):
    """Slip events and mu(t) of one run (stem: RUN/quick/NAME). Slip 1 is the first event of
    any size: the prepared state is close to failure, so every run starts with a slip near
    t = 7.1, but its drop sits near the large-slip threshold and is large in some runs and a
    microslip in others. Slip 2 is the largest event after it in the window."""
    f = h5py.File(stem + "-series.h5")
    ev = f["gouge/slip_events"]
    t_start, drop = ev["t_start"][...], ev["drop"][...]
    large = ev["large"][...].astype(bool)
    t, mu = f["observables/mu/time"][...], f["observables/mu/value"][...]
    nan = float("nan")
    s = dict(t=t, mu=mu, n_events=len(drop), n_large=int(large.sum()), mean_mu=float(mu.mean()),
             std_mu=float(mu.std()), mean_drop_large=float(drop[large].mean()) if large.any() else nan)
    s["s1_t"], s["s1_drop"] = (float(t_start[0]), float(drop[0])) if len(drop) else (nan, nan)
    k = 1 + int(np.argmax(drop[1:])) if len(drop) > 1 else None
    s["s2_t"], s["s2_drop"] = (float(t_start[k]), float(drop[k])) if k else (nan, nan)
    return s


def departure_time(a, b, band):
    """First time after the start at which mu of run a differs from run b by more than band
    (b interpolated onto a's samples: the sampling interval is a whole number of steps, so the
    runs sample at slightly different times). nan if they never do."""
    mu_b = np.interp(a["t"], b["t"], b["mu"])
    off = np.flatnonzero(np.abs(a["mu"] - mu_b) > band)
    return float(a["t"][off[0]] - a["t"][0]) if len(off) else float("nan")


def rms_difference(a, b, horizon):
    """rms of mu_a - mu_b over the samples in (start, start + horizon]."""
    mu_b = np.interp(a["t"], b["t"], b["mu"])
    since = a["t"] - a["t"][0]
    m = (since > 0) & (since <= horizon + 1e-9)
    return float(np.sqrt(np.mean((a["mu"][m] - mu_b[m]) ** 2)))


def compare(s, ref, band):
    d = {k + "_diff": abs(s[k] - ref[k]) for k in ("s1_t", "s1_drop", "s2_t", "s2_drop", "mean_mu")}
    for h in HORIZONS:
        d[f"mu_rms_diff_{h}"] = rms_difference(s, ref, h)
    d["departure_t"] = departure_time(s, ref, band)
    return d


def identical(a, b):
    """(bit-identical?, largest position difference) of two end states. The position difference
    matches particles by id: two runs that differ at round-off may store them in other orders
    (the engine re-sorts its storage by position every neighbor.sort_every steps)."""
    fa, fb = h5py.File(a), h5py.File(b)
    names = ["particles/all/id"] + ["particles/all/" + n + "/value" for n in ("position", "velocity", "angular_velocity", "force")]
    names += ["gouge/contacts/ids", "gouge/contacts/spring"]
    same = all(fa[n].shape == fb[n].shape and np.array_equal(fa[n][...], fb[n][...]) for n in names)
    by_id = lambda f: f[names[1]][...][..., np.argsort(f[names[0]][...]), :]
    dx = np.abs(by_id(fa) - by_id(fb)).max()
    return same, float(dx)


def write_csv(path, header, rows, columns):
    with open(path, "w") as out:
        for h in header:
            out.write("# " + h + "\n")
        w = csv.DictWriter(out, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            # dt_fraction in full: the twins differ from the preset's only in the 13th digit
            w.writerow({k: (f"{v:.16g}" if k == "dt_fraction" else f"{v:.6g}" if isinstance(v, float) else v)
                        for k, v in r.items()})


def main():
    run_dir = sys.argv[1]
    qdir = run_dir + "/quick"
    runs = read_runs(qdir + "/runs.txt")
    version = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    sweep = [r for r in runs if r["role"] == "sweep"]
    twins = [r for r in runs if r["role"] == "twin"]
    start = qdir + "/" + sweep[0]["name"] + ".h5"
    band = parameter(start, "slip.noise")  # mu differences below the detector's noise band are noise
    preset_skin = sweep[0]["skin"]
    for r in sweep + twins:
        r.update(summary(qdir + "/" + r["name"]))
    ref = min(sweep, key=lambda r: r["dt_fraction"])
    # The twins perturb the preset's dt; their partner is the sweep run nearest to it.
    partner = min(sweep, key=lambda r: abs(r["dt_fraction"] - twins[0]["dt_fraction"])) if twins else None
    for r in sweep:
        r.update(compare(r, ref, band))
    for r in twins:
        r.update(compare(r, partner, band))
    cols = ["name", "role", "dt_fraction", "wall_s", "cpu_s", "loop_s", "n_events", "n_large", "s1_t", "s1_drop",
            "s2_t", "s2_drop", "mean_drop_large", "mean_mu", "std_mu", "s1_t_diff", "s1_drop_diff", "s2_t_diff",
            "s2_drop_diff", "mean_mu_diff"] + [f"mu_rms_diff_{h}" for h in HORIZONS] + ["departure_t"]
    t0 = sweep[0]["t"][0]
    write_csv(run_dir + "/quick.csv", [
        f"tool: bench/accuracy/quick_runs.sh + quick_events.py; gouge-dem {version}",
        f"bin/shear from data/prepared/quick-sheared.h5 (t = {t0:.4f}) for {sweep[0]['t'][-1] - t0:.3g} t0 at each "
        f"dt_fraction; skin {preset_skin}; 1 thread; times of one run each (wall; user+sys CPU; shear's own loop)",
        f"sweep rows: *_diff against the finest run (dt_fraction {ref['dt_fraction']}); twin rows: against the run "
        f"at dt_fraction {partner['dt_fraction'] if partner else '-'} (dt changed by k 1e-12 relative: chaotic spread)",
        f"s1: first slip of any size; s2: largest slip after it; t = onset (mu peak; sampled every 0.002 t0); "
        f"n_large: drops >= {parameter(start, 'slip.large_drop')}; mu_rms_diff_H: rms of mu - mu_ref over the "
        f"first H t0; departure_t: first time after the start with |mu - mu_ref| > {band} (slip.noise)",
        "units: *_t, *_t_diff, departure_t [t0]; wall_s, cpu_s, loop_s [s]; mu, drops and their diffs "
        "dimensionless",
    ], sweep + twins, cols)

    skins = {}
    for r in runs:
        if r["role"] == "skin":
            skins.setdefault(r["skin"], []).append(r)
    rows = []
    base = qdir + "/" + skins[preset_skin][0]["name"] if preset_skin in skins else None
    for skin, rs in sorted(skins.items()):
        same, dx = identical(qdir + "/" + rs[0]["name"] + ".h5", base + ".h5") if base else (False, float("nan"))
        mu_a = h5py.File(qdir + "/" + rs[0]["name"] + "-series.h5")["observables/mu/value"][...]
        mu_b = h5py.File(base + "-series.h5")["observables/mu/value"][...]
        rows.append(dict(skin=skin, runs=len(rs), wall_s=statistics.median(r["wall_s"] for r in rs),
                         cpu_s=statistics.median(r["cpu_s"] for r in rs),
                         loop_s=statistics.median(r["loop_s"] for r in rs),
                         loop_runs=" ".join(f"{r['loop_s']:.2f}" for r in rs),
                         bit_identical="yes" if same and np.array_equal(mu_a, mu_b) else "no",
                         max_position_diff=dx))
    if rows:
        write_csv(run_dir + "/skin.csv", [
            f"tool: bench/accuracy/quick_runs.sh + quick_events.py; gouge-dem {version}",
            f"bin/shear from data/prepared/quick-sheared.h5 at the preset dt_fraction for a fixed time; medians of "
            f"{rows[0]['runs']} runs; bit_identical: end state (positions, velocities, spins, forces, contact springs) "
            f"and mu(t) equal to the run at skin {preset_skin}",
            "units: skin, max_position_diff [L0]; wall_s, cpu_s, loop_s, loop_runs [s]",
        ], rows, ["skin", "runs", "wall_s", "cpu_s", "loop_s", "loop_runs", "bit_identical", "max_position_diff"])


if __name__ == "__main__":
    main()

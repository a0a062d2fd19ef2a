#!/usr/bin/python3
"""Draws the vibration envelopes of perturb (docs/envelopes.png): u(t) = A w(s) sin(2 pi F t'),
s = t' / D, for hann, tukey (taper 0.25) and flat, at F = 1000 Hz and D = 0.1 t0 as in the paper.

usage: plot_envelopes.py OUT.png
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_outputs import Outputs  # noqa: E402


def weight(kind, s, taper=0.25):
    """The same formulas as lib/drive/boundary_vibration.cpp, envelope_weight."""
    if s < 0 or s > 1:
        return 0.0
    if kind == "hann":
        return math.sin(math.pi * s) ** 2
    if kind == "tukey":
        edge, half = min(s, 1 - s), taper / 2
        return 1.0 if edge >= half else 0.5 * (1 - math.cos(math.pi * edge / half))
    return 1.0


def main():
    out = sys.argv[1]
    F, D = 1000.0, 0.1
    ts = [k * D / 4000 for k in range(-200, 4201)]
    fig, axes = plt.subplots(3, 1, figsize=(7, 5.5), sharex=True)
    for ax, kind in zip(axes, ("hann", "tukey", "flat")):
        ax.plot(ts, [weight(kind, t / D) * math.sin(2 * math.pi * F * t) for t in ts], linewidth=0.4, color="C0")
        ax.plot(ts, [weight(kind, t / D) for t in ts], color="C3", label="envelope w")
        ax.set_ylabel("u / A")
        ax.set_title(f"{kind}" + (" (taper 0.25)" if kind == "tukey" else ""), fontsize=9)
        ax.axvspan(0, D, color="0.9", zorder=0)
    axes[0].legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("t - t_v (t0), F = 1000 Hz, D = 0.1 t0")
    fig.tight_layout()
    with Outputs(target=out) as outputs:
        outputs.savefig(fig, out, dpi=130)


if __name__ == "__main__":
    main()

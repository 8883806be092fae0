#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot ptp_paper1 --sweep's robustness table (DIR/sweep1.csv) as DIR/sweep1.png [or OUT/sweep1.png].

    /usr/bin/python3 tools/plot_sweep1.py DIR [OUT]
"""
import sys

from ptp_plot import Figures  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402

CASES = [("base", "base"), ("c1", "case 1"), ("c2", "case 2"), ("c3a", "case 3a"), ("c3b", "case 3b")]


def main():
    figs = Figures(__doc__)
    rows = figs.rows("sweep1")
    names = [r["variant"] for r in rows]
    x = range(len(rows))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    # the first cycle meeting the ILC targets (-1: none in 40 cycles, drawn at 41)
    w = 0.38
    for i, (key, label) in enumerate([("ilc_met", "designed from the FRF"), ("fixed_met", "nominal design")]):
        vals = [float(r[key]) if float(r[key]) > 0 else 41.0 for r in rows]
        axes[0].bar([k + (i - 0.5) * w for k in x], vals, w, label=label)
    axes[0].axhline(10, color="red", lw=1, ls="--", label="goal: cycle 10")
    axes[0].set_title("ILC: first cycle meeting 8 um / 3 ms / 20 um (41: none)", fontsize=10)
    for ax, suffix, title, goal in [(axes[1], "over_um", "P + FIR + SMC: overshoot [um]", 12.0),
                                    (axes[2], "settle_ms", "P + FIR + SMC: 5 um settling [ms]", 5.0)]:
        w = 0.8 / len(CASES)
        for i, (key, label) in enumerate(CASES):
            vals = [float(r[key + "_" + suffix]) for r in rows]
            ax.bar([k + (i - (len(CASES) - 1) / 2) * w for k in x], vals, w, label=label)
        ax.axhline(goal, color="red", lw=1, ls="--", label="goal")
        ax.set_title(title, fontsize=10)
    for ax in axes:
        ax.set_xticks(list(x))
        ax.set_xticklabels(names, rotation=35, ha="right", fontsize=8)
        ax.legend(fontsize=7)
    figs.save(fig, "sweep1.png")
    return figs.done()


if __name__ == "__main__":
    sys.exit(main())

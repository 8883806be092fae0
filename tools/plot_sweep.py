#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot ptp_paper2 --sweep's robustness table (DIR/sweep.csv) as DIR/sweep.png [or OUT/sweep.png].

    /usr/bin/python3 tools/plot_sweep.py DIR [OUT]
"""
import sys

from ptp_plot import Figures  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def main():
    figs = Figures(__doc__)
    rows = figs.rows("sweep")
    names = [r["variant"] for r in rows]
    x = range(len(rows))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    panels = [
        ("5 mm circle, 0.5 Hz: radial error [um]",
         [("circle_cm_um", "CM-NCTF"), ("circle_conv_um", "conventional")]),
        ("input B (1 um circle): radial error [nm]",
         [("b_cm_um", "CM-NCTF"), ("b_pid_um", "PI-D (scaled)")]),
        ("step IV: notch vs nut mode [Hz]",
         [("mode_hz", "model's nut mode"), ("notch_hz", "designed notch")]),
    ]
    for ax, (title, series) in zip(axes, panels):
        w = 0.8 / len(series)
        for i, (key, label) in enumerate(series):
            scale = 1e3 if "[nm]" in title else 1.0
            ax.bar([k + (i - (len(series) - 1) / 2) * w for k in x], [float(r[key]) * scale for r in rows], w,
                   label=label)
        if "circle" in title:
            ax.set_yscale("log")
        ax.set_title(title, fontsize=10)
        ax.set_xticks(list(x))
        ax.set_xticklabels(names, rotation=35, ha="right", fontsize=8)
        ax.legend(fontsize=8)
    for k, r in enumerate(rows):
        if r["pass"] != "1":
            axes[0].annotate("FAIL", (k, 0), ha="center", color="red")
    figs.save(fig, "sweep.png")
    return figs.done()


if __name__ == "__main__":
    sys.exit(main())

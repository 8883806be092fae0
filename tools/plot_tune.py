#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot a ptp_tune report CSV (first column against the others) next to it as PNG.

    /usr/bin/python3 tools/plot_tune.py REPORT.md.csv
"""
import sys

from ptp_plot import read  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    d = read(sys.argv[1])
    keys = list(d)
    fig, ax = plt.subplots(figsize=(6, 4))
    for k in keys[1:]:
        ax.plot(d[keys[0]], d[k], "o-" if len(d[k]) < 40 else "-", label=k)
    ax.set_xlabel(keys[0])
    ax.legend()
    if keys[-1] == "ssd":
        ax.set_yscale("log")
    fig.tight_layout()
    out = sys.argv[1][:-4] + ".png"
    fig.savefig(out, dpi=100)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

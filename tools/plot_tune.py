#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot a ptp_tune report CSV (first column against the others) next to it as PNG.

    /usr/bin/python3 tools/plot_tune.py REPORT.md.csv
"""
import sys

from ptp_plot import read  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def bode(d, out):
    """ptp_tune frf: magnitude, phase and coherence over a log frequency axis; untrusted points hollow."""
    f = d["freq_hz"]
    ok = [t > 0.5 for t in d["trusted"]]
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [3, 2, 1.4]})
    for ax, key, label in zip(axes, ["magnitude_db", "phase_deg", "coherence"],
                              ["|G| dB", "phase deg", "coherence"]):
        y = d[key]
        ax.semilogx(f, y, "-", color="0.7", lw=0.8)
        ax.semilogx([a for a, g in zip(f, ok) if g], [b for b, g in zip(y, ok) if g], "o", ms=3,
                    label="trusted")
        ax.semilogx([a for a, g in zip(f, ok) if not g], [b for b, g in zip(y, ok) if not g], "o", ms=4,
                    mfc="none", label="coherence below the threshold")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
    axes[2].set_ylim(0, 1.05)
    axes[2].set_xlabel("frequency Hz")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    d = read(sys.argv[1])
    keys = list(d)
    out = sys.argv[1][:-4] + ".png"
    if keys[:3] == ["freq_hz", "magnitude_db", "phase_deg"]:
        bode(d, out)
        print("wrote", out)
        return 0
    fig, ax = plt.subplots(figsize=(6, 4))
    for k in keys[1:]:
        ax.plot(d[keys[0]], d[k], "o-" if len(d[k]) < 40 else "-", label=k)
    ax.set_xlabel(keys[0])
    ax.legend()
    if keys[-1] == "ssd":
        ax.set_yscale("log")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

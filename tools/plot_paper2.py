#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Render the ptp_paper2 CSV traces as PNG plots.

    /usr/bin/python3 tools/plot_paper2.py DIR [OUT]
"""
import math
import os
import sys

from ptp_plot import Figures  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def radial(d, r):
    return [math.hypot(x, y) - r for x, y in zip(d["x_um"], d["y_um"])]


def main():
    figs = Figures(__doc__)

    # Figs. 8-9: conventional vs CM on the 5 mm circle (radial error along the path)
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    for name, lab in (("circle_5mm_0.5Hz_nctf", "conventional NCTF"), ("circle_5mm_0.5Hz_cm_nctf", "CM-NCTF"),
                      ("circle_5mm_0.5Hz_pid", "PI-D")):
        d = figs.csv(name)
        ax[0].plot([t / 1e3 for t in d["t_ms"]], radial(d, 5000.0), label=lab)
    ax[0].set_title("5 mm / 0.5 Hz circle: radial error")
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("radial error [um]")
    ax[0].set_yscale("symlog", linthresh=1)
    ax[0].legend()
    # Fig. 11: input B, PI-D vs CM in nm
    for name, lab in (("B_pid", "PI-D"), ("B_cm_nctf", "CM-NCTF")):
        d = figs.csv(name)
        ax[1].plot([t / 1e3 for t in d["t_ms"]], [1e3 * v for v in radial(d, 1.0)], label=lab)
    ax[1].set_title("input B (1 um, 0.5 Hz): radial error")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("radial error [nm]")
    ax[1].legend()
    # Fig. 17: the 100 nm circle
    d = figs.csv("circle_100nm_0.25Hz_cm_nctf")
    n = len(d["t_ms"]) // 2
    ax[2].plot([1e3 * v for v in d["xr_um"][n:]], [1e3 * v for v in d["yr_um"][n:]], "k--", label="reference")
    ax[2].plot([1e3 * v for v in d["x_um"][n:]], [1e3 * v for v in d["y_um"][n:]], label="CM-NCTF")
    ax[2].set_aspect("equal")
    ax[2].set_title("100 nm / 0.25 Hz circle")
    ax[2].set_xlabel("x [nm]")
    ax[2].set_ylabel("y [nm]")
    ax[2].legend()
    figs.save(fig, "paper2_contours.png")

    # Figs. 14-15: steps
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for name, lab in (("step_1mm_x_pid", "PI-D, X"), ("step_1mm_x_cm_nctf", "CM-NCTF, X"),
                      ("step_1mm_y_cm_nctf", "CM-NCTF, Y")):
        d = figs.csv(name)
        ax[0].plot(d["t_ms"], d["x_um" if "_x_" in name else "y_um"], label=lab)
    ax[0].set_title("1 mm step (Fig. 15)")
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("position [um]")
    ax[0].legend()
    for name, lab in (("step_100nm_x_nctf", "conventional, X"), ("step_100nm_x_cm_nctf", "CM-NCTF, X"),
                      ("step_100nm_y_cm_nctf", "CM-NCTF, Y"), ("step_100nm_x_pid", "PI-D, X")):
        d = figs.csv(name)
        ax[1].plot(d["t_ms"], [1e3 * v for v in d["x_um" if "_x_" in name else "y_um"]], label=lab)
    ax[1].set_title("100 nm step (Fig. 14)")
    ax[1].set_xlabel("time [ms]")
    ax[1].set_ylabel("position [nm]")
    ax[1].legend()
    figs.save(fig, "paper2_steps.png")
    return figs.done()


if __name__ == "__main__":
    sys.exit(main())

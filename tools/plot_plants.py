#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot the open-loop plant responses written by `ptp_plants DIR`.

    /usr/bin/python3 tools/plot_plants.py DIR [OUT]
"""
import os
import sys

from ptp_plot import Figures  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def main():
    figs = Figures(__doc__)
    a = figs.csv("paper1_open_loop")
    b = figs.csv("paper2_open_loop")
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    ax[0].plot([t * 1e3 for t in a["t_s"]], a["v_m_s"])
    ax[0].axhline(0.1, color="grey", lw=0.5)
    ax[0].set_title("Paper 1 stage: drive loop, 0.1 m/s command step")
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("velocity [m/s]")
    ax[1].plot(b["t_s"], b["x_v_mm_s"], label="X axis")
    ax[1].plot(b["t_s"], b["y_v_mm_s"], label="Y axis")
    ax[1].set_title("Paper 2 ball screw: 1 A step, cut at 0.21 s")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("table velocity [mm/s]")
    ax[1].legend()
    # phase plane of the free deceleration: velocity vs distance still to go (the NCT)
    k0 = next(i for i, c in enumerate(b["current_A"]) if i > 60 and c == 0.0)
    for key, lab in (("x", "X axis"), ("y", "Y axis")):
        xs, vs = b[key + "_mm"][k0:], b[key + "_v_mm_s"][k0:]
        stop = xs[-1]
        ax[2].plot([x - stop for x in xs], vs, label=lab)
    ax[2].set_title("Free deceleration on the phase plane")
    ax[2].set_xlabel("position - stop position [mm]")
    ax[2].set_ylabel("velocity [mm/s]")
    ax[2].legend()
    figs.save(fig, "plants_open_loop.png")
    return figs.done()


if __name__ == "__main__":
    sys.exit(main())

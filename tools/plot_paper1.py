#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Render the ptp_paper1 CSV traces as PNG plots.

    /usr/bin/python3 tools/plot_paper1.py DIR [OUT]

DIR holds the CSV files written by `ptp_paper1 --csv DIR`; PNGs go to OUT (default DIR).
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import os
import sys

from ptp_plot import Figures  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def ms(t):
    return [v * 1e3 for v in t]


def main():
    figs = Figures(__doc__)

    # P only: the open-loop-like response of the P position loop
    p = figs.csv("p_only")
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax[0].plot(ms(p["t_s"]), [v / 1e3 for v in p["xr_um"]], "k--", label="reference (eq. 20)")
    ax[0].plot(ms(p["t_s"]), [v / 1e3 for v in p["x_um"]], label="P only")
    ax[0].set_ylabel("position [mm]")
    ax[0].legend()
    ax[0].set_title("Paper 1 stage, P position loop only (cycle 1)")
    ax[1].plot(ms(p["t_s"]), p["e_um"])
    ax[1].set_ylim(-80, 80)
    ax[1].axhline(5, color="grey", lw=0.5)
    ax[1].axhline(-5, color="grey", lw=0.5)
    ax[1].set_ylabel("error [um] (zoom)")
    ax[1].set_xlabel("time [ms]")
    figs.save(fig, "paper1_p_only.png")

    # Fig. 5: ILC cycles 1, 10, 40 and metrics per cycle
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for name, lab in (("p_only", "cycle 1 (P only)"), ("ilc_cycle10", "cycle 10"),
                      ("ilc_cycle40", "cycle 40")):
        d = figs.csv(name)
        ax[0].plot(ms(d["t_s"]), [v - 2000 for v in d["x_um"]], label=lab)
    ax[0].set_ylim(-80, 80)
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("x - 2 mm [um]")
    ax[0].set_title("Fig. 5(b): zoom around 2 mm")
    ax[0].legend()
    c = figs.csv("ilc_cycles")
    ax[1].semilogy(c["cycle"], [max(v, 0.1) for v in c["ours_over_um"]], "o-", label="overshoot, ours")
    ax[1].semilogy(c["cycle"], [max(v, 0.1) for v in c["ours_max_um"]], "s-", label="max error, ours")
    ax[1].semilogy(c["cycle"], [max(v, 0.1) for v in c["paper_gains_over_um"]], "o--",
                   label="overshoot, paper gains")
    ax[1].semilogy(c["cycle"], [max(v, 0.1) for v in c["paper_gains_max_um"]], "s--",
                   label="max error, paper gains")
    ax[1].axhline(8, color="grey", lw=0.5)
    ax[1].axhline(20, color="grey", lw=0.5)
    ax[1].set_xlabel("ILC cycle")
    ax[1].set_ylabel("um")
    ax[1].set_title("Fig. 5(d): per cycle")
    ax[1].legend(fontsize=8)
    figs.save(fig, "paper1_ilc.png")

    # Fig. 6(a) and Table 2
    s = figs.csv("fir_signals")
    w = figs.csv("fir_sweep")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(ms(s["t_s"]), s["ilc_U"], "k", label="ILC v^ (cycle 40)")
    ax[0].plot(ms(s["t_s"]), s["fir_n2_0_U"], label="FIR n2 = 0")
    ax[0].plot(ms(s["t_s"]), s["fir_n2_4_U"], label="FIR n2 = 4")
    ax[0].set_xlim(10, 70)
    ax[0].set_xlabel("time [ms]")
    ax[0].set_ylabel("velocity command [U = 2^-15 m/s]")
    ax[0].set_title("Fig. 6(a): ILC signal and FIR (n1 = 3, eq. 16)")
    ax[0].legend()
    ax[1].semilogy(w["n2"], w["paper"], "ko-", label="paper (hardware)")
    ax[1].semilogy(w["n2"], w["ours_eq15"], "o-", label="ours, eq. 15")
    ax[1].semilogy(w["n2"], w["ours_eq16"], "s-", label="ours, after eq. 16")
    ax[1].set_xlabel("look-ahead n2")
    ax[1].set_ylabel("SSD [1e5 U^2]")
    ax[1].set_title("Table 2")
    ax[1].legend()
    figs.save(fig, "paper1_fir_sweep.png")

    # FIR + SMC base move and the cases
    fig, ax = plt.subplots(2, 3, figsize=(13, 7))
    for a, (name, title) in zip(ax.flat, (("fir_smc_base_paper", "base, paper structure"),
                                          ("fir_smc_base", "base, ours"),
                                          ("case1", "case 1: 8 mm / 25 ms"), ("case2", "case 2"),
                                          ("case3b", "case 3b: stair"), ("case4", "case 4: hammer"))):
        d = figs.csv(name)
        a.plot(ms(d["t_s"]), d["e_um"])
        a.axhline(5, color="grey", lw=0.5)
        a.axhline(-5, color="grey", lw=0.5)
        a.set_ylim(-60, 60)
        a.set_title(title)
        a.set_xlabel("time [ms]")
        a.set_ylabel("error [um]")
    figs.save(fig, "paper1_fir_smc.png")
    return figs.done()


if __name__ == "__main__":
    sys.exit(main())

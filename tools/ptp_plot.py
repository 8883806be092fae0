# SPDX-License-Identifier: MIT
"""Shared helpers of the ptp plot scripts (Debian's python3-matplotlib)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    """A CSV written by the ptp demos as {column: [float, ...]}."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


class Figures:
    """`SCRIPT DIR [OUT]`: read CSVs from DIR, save PNGs to OUT (default DIR)."""

    def __init__(self, doc):
        if len(sys.argv) < 2:
            print(doc)
            sys.exit(2)
        self.src = sys.argv[1]
        self.out = sys.argv[2] if len(sys.argv) > 2 else self.src
        os.makedirs(self.out, exist_ok=True)
        self.saved = []

    def csv(self, name):
        return read(os.path.join(self.src, name + ".csv"))

    def rows(self, name):
        """The rows of DIR/name.csv as dicts of strings (for tables with text columns)."""
        with open(os.path.join(self.src, name + ".csv"), newline="") as f:
            return list(csv.DictReader(f))

    def save(self, fig, name):
        fig.tight_layout()
        p = os.path.join(self.out, name)
        fig.savefig(p, dpi=110)
        plt.close(fig)
        self.saved.append(p)

    def done(self):
        for p in self.saved:
            print("wrote", p)
        return 0

"""Shared helpers of the ptp plot scripts (Debian's python3-matplotlib)."""
import csv

import matplotlib

matplotlib.use("Agg")


def read(path):
    """A CSV written by the ptp demos as {column: [float, ...]}."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}

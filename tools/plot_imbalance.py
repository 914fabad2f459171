#!/usr/bin/env python3
"""Plots the load imbalance per rebuild (summary.json parallel.imbalance_history, E124) of runs.

    /usr/bin/python3 tools/plot_imbalance.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in runs:
        label, d = r.split("=", 1)
        p = json.load(open(d + "/summary.json"))["parallel"]
        ax.plot(p["imbalance_history"], label=f"{label}: measured load")
        ax.plot(p["count_imbalance_history"], "--", label=f"{label}: particle count")
    ax.set_xlabel("rebuild")
    ax.set_ylabel("max / mean over ranks")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()

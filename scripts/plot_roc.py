#!/usr/bin/python3
"""ROC plot of a cylhon roc.csv (method,split,setting,threshold,fpr,tpr): one curve per method+setting.
Usage: plot_roc.py ROC.csv OUT.png [TITLE]   (Debian's python3-matplotlib; no display needed)"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    curves = {}
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            label = row["method"] if row["setting"] in ("", "views") else f"{row['method']} {row['setting']}"
            curves.setdefault(label, ([], []))
            curves[label][0].append(float(row["fpr"]))
            curves[label][1].append(float(row["tpr"]))
    fig, ax = plt.subplots(figsize=(5.5, 5))
    for label, (fpr, tpr) in curves.items():
        ax.plot(fpr, tpr, label=label, linewidth=1.5)
    ax.plot([0, 1], [0, 1], color="0.8", linestyle="--", linewidth=0.8)
    ax.set_xlabel("false positive rate")
    ax.set_ylabel("true positive rate")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.01)
    ax.set_title(sys.argv[3] if len(sys.argv) > 3 else "ROC")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = sys.argv[2] + ".tmp.png"
    # Same data, same bytes: no creation date in the PNG metadata.
    fig.savefig(tmp, dpi=110, metadata={"Software": None})
    import os

    os.replace(tmp, sys.argv[2])


if __name__ == "__main__":
    main()

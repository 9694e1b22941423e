#!/usr/bin/python3
"""PR curves of a cylhon detection pr.csv (dataset,method,setting,threshold,precision,recall): one
panel per dataset, one curve per method + setting (step plot: the curve only moves at a score).
Usage: plot_pr.py PR.csv OUT.png   (Debian's python3-matplotlib; no display needed)"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    panels = {}  # dataset -> label -> (recall, precision), in file order
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            label = row["method"] if row["setting"] in ("", "svm", "nms merged") else f"{row['method']} {row['setting']}"
            curve = panels.setdefault(row["dataset"], {}).setdefault(label, ([], []))
            curve[0].append(float(row["recall"]))
            curve[1].append(float(row["precision"]))
    if not panels:
        panels = {"(no detections)": {}}
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.8), squeeze=False)
    for ax, (dataset, curves) in zip(axes[0], panels.items()):
        for label, (recall, precision) in curves.items():
            ax.step([0.0] + recall, [precision[0] if precision else 1.0] + precision, where="pre",
                    label=label, linewidth=1.3)
        ax.set_xlabel("recall")
        ax.set_ylabel("precision")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1.02)
        ax.set_title(f"detection: {dataset}")
        if curves:
            ax.legend(loc="lower left", fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = sys.argv[2] + ".tmp.png"
    # Same data, same bytes: no creation date in the PNG metadata.
    fig.savefig(tmp, dpi=110, metadata={"Software": None})
    os.replace(tmp, sys.argv[2])


if __name__ == "__main__":
    main()

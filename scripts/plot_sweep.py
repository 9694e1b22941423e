#!/usr/bin/python3
"""plot.png of a cylhon sweep: F and AUC against each axis, the bootstrap interval as a band.

usage: plot_sweep.py METRICS_CSV OUT_PNG TITLE AXIS=GROUP [AXIS=GROUP ...]

One column of panels per axis (F above, AUC below). A line per method x test set and, when there
are several axes, per value of the axes of other groups (axes of one group move together). An axis whose values are all numbers is drawn on a
numeric x scale; any other axis (polyhedron names, true/false) on evenly spaced categories.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    metrics_csv, out_png, title = sys.argv[1], sys.argv[2], sys.argv[3]
    axes, group = [], {}
    for argument in sys.argv[4:]:
        name, _, group_id = argument.rpartition("=")
        axes.append(name)
        group[name] = group_id
    with open(metrics_csv, newline="") as handle:
        rows = [row for row in csv.DictReader(handle) if not row.get("breakdown")]
    if not rows:
        sys.exit(f"{metrics_csv}: no rows to plot")
    for axis in axes:
        if axis not in rows[0]:
            sys.exit(f"{metrics_csv}: no column {axis}")
    metrics = [("f1", "F"), ("auc", "AUC")]
    figure, panels = plt.subplots(len(metrics), len(axes), figsize=(4.6 * len(axes), 6.4),
                                  squeeze=False)
    for column, axis in enumerate(axes):
        values = []
        for row in rows:
            if row[axis] not in values:
                values.append(row[axis])
        numeric = all(number(v) is not None for v in values)
        position = {v: (number(v) if numeric else i) for i, v in enumerate(values)}
        others = [a for a in axes if group[a] != group[axis]]
        lines = {}
        for row in rows:
            label = f"{row['method']} {row['split']}"
            if others:
                label += " (" + ", ".join(f"{a}={row[a]}" for a in others) + ")"
            lines.setdefault(label, []).append(row)
        for line, (name, _) in enumerate(metrics):
            panel = panels[line][column]
            for label, members in lines.items():
                members = sorted(members, key=lambda r: position[r[axis]])
                x = [position[r[axis]] for r in members]
                y = [float(r[name]) for r in members]
                low = [float(r[name + "_low"]) for r in members]
                high = [float(r[name + "_high"]) for r in members]
                drawn = panel.plot(x, y, marker="o", label=label)
                panel.fill_between(x, low, high, alpha=0.2, color=drawn[0].get_color())
            if not numeric:
                panel.set_xticks(list(range(len(values))))
                panel.set_xticklabels(values, rotation=20)
            panel.set_ylim(-0.02, 1.02)
            panel.set_xlabel(axis)
            panel.set_ylabel(dict(metrics)[name])
            panel.grid(alpha=0.3)
        panels[0][column].legend(fontsize=7)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(out_png, dpi=110)


if __name__ == "__main__":
    main()

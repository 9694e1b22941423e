#!/usr/bin/env python3
"""Precision / recall / F of a detections.csv (cylhon detect) against the recording's labels.csv.

Per frame, detections are taken best score first and each matches the nearest unmatched labelled
human within --radius metres on the floor (one to one); the rest are false positives, the
unmatched humans misses. Prints one line: TP FP FN P R F.

    scripts/detection_prf.py RECORDING/labels.csv detections.csv [--radius 0.3]
"""
import argparse
import csv
import math
import sys
from collections import defaultdict


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("labels")
    parser.add_argument("detections")
    parser.add_argument("--radius", type=float, default=0.3, help="match radius (m)")
    args = parser.parse_args()
    people = defaultdict(list)
    with open(args.labels, newline="") as file:
        for row in csv.DictReader(file):
            if row["class"] == "human":
                people[(row["session"], int(row["frame"]))].append((float(row["x_m"]), float(row["y_m"])))
    found = defaultdict(list)
    with open(args.detections, newline="") as file:
        for row in csv.DictReader(file):
            found[(row["session"], int(row["frame"]))].append(
                (float(row["score"]), float(row["x_m"]), float(row["y_m"])))
    tp = fp = fn = 0
    for frame in set(people) | set(found):
        free = list(people.get(frame, []))
        for _, x, y in sorted(found.get(frame, []), reverse=True):
            best = min(range(len(free)), key=lambda i: math.dist(free[i], (x, y)), default=None)
            if best is not None and math.dist(free[best], (x, y)) <= args.radius:
                tp += 1
                free.pop(best)
            else:
                fp += 1
        fn += len(free)
    precision = tp / (tp + fp) if tp + fp else float("nan")
    recall = tp / (tp + fn) if tp + fn else float("nan")
    f = 2 * precision * recall / (precision + recall) if precision + recall else float("nan")
    print(f"TP {tp} FP {fp} FN {fn} P {precision:.3f} R {recall:.3f} F {f:.3f}")


if __name__ == "__main__":
    sys.exit(main())

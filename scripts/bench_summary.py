#!/usr/bin/env python3
"""The figures of one `make bench` run, from Google Benchmark's JSON reports.

Usage: scripts/bench_summary.py BENCH_RESULTS_DIR > summary.md

Writes markdown: the machine and the run's date, the headline ratios (each against the reference
measured in the same run) and one table per benchmark program (wall time per iteration and every
counter). docs/speed.md and README.md copy their figures from its headline section.
"""
import glob
import json
import os
import sys


def load(directory):
    reports = {}
    for path in sorted(glob.glob(os.path.join(directory, "*_bench.json"))):
        with open(path) as handle:
            report = json.load(handle)
        name = os.path.basename(path)[: -len(".json")]
        reports[name] = report
    return reports


def to_ms(entry):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[entry.get("time_unit", "ns")]
    return entry["real_time"] * scale


def runs(report):
    """Benchmark name (without the /real_time suffix) -> entry, aggregates left out."""
    out = {}
    for entry in report.get("benchmarks", []):
        if entry.get("run_type") == "aggregate":
            continue
        out[entry["name"].replace("/real_time", "")] = entry
    return out


def headline(reports):
    lines = []
    frame = runs(reports.get("frame_bench", {}))
    if "BM_WholeFrame_1thread" in frame:
        one, two = frame["BM_WholeFrame_1thread"], frame.get("BM_WholeFrame_2threads")
        pcl = frame.get("BM_PCLPeople_OneView")
        text = f"- whole `scenes` frame (3 Kinects, {int(one.get('candidates', 0))} candidates, "
        text += f"4 hypotheses, RBF scores): {to_ms(one):.1f} ms on 1 thread"
        if two:
            text += f", {to_ms(two):.1f} ms on 2 threads"
        if pcl:
            text += (f"; PCL's people detector on ONE of its Kinects {to_ms(pcl):.1f} ms "
                     f"(the whole frame on {'2 threads' if two else '1 thread'} takes "
                     f"{to_ms(two or one) / to_ms(pcl):.2f}× that)")
        lines.append(text)
        stages = ["back_projection_ms", "normals_ms", "fusion_ms", "plane_removal_ms",
                  "clustering_ms", "describe_score_ms"]
        lines.append("  - stages, 1 thread (ms): " +
                     ", ".join(f"{s[:-3].replace('_', ' ')} {one[s]:.1f}" for s in stages if s in one))
        for name, label in [("BM_WholeFrameRealtime_1thread", "configs/realtime.ini, 1 thread"),
                            ("BM_WholeFrameRealtime_2threads", "configs/realtime.ini, 2 threads"),
                            ("BM_WholeFrameCrowd_1thread", "`crowd` frame, 1 thread"),
                            ("BM_WholeFrameCrowd_2threads", "`crowd` frame, 2 threads")]:
            if name in frame:
                text = f"  - {label}: {to_ms(frame[name]):.1f} ms"
                reference = frame.get("BM_PCLPeopleCrowd_OneView" if "Crowd" in name else
                                      "BM_PCLPeople_OneView")
                if reference:
                    text += f" ({to_ms(frame[name]) / to_ms(reference):.2f}× PCL's one view)"
                lines.append(text)
    descriptor = runs(reports.get("descriptor_bench", {}))
    if "BM_CylHON_4hyp" in descriptor:
        four = to_ms(descriptor["BM_CylHON_4hyp"])
        text = f"- descriptor, 4 hypotheses on 20k points: {four:.3f} ms"
        if "BM_CylHON_Reference/4" in descriptor:
            text += f" ({to_ms(descriptor['BM_CylHON_Reference/4']) / four:.1f}× the plain reference)"
        if "BM_PCL_ESF" in descriptor:
            text += f"; {to_ms(descriptor['BM_PCL_ESF']) / four:.1f}× faster than PCL's ESF"
        lines.append(text)
    svm = runs(reports.get("svm_bench", {}))
    for name, entry in svm.items():
        if "Matrix" in name or "Batch" in name:
            reference = name.replace("Matrix", "Libsvm").replace("Batch", "Libsvm")
            if reference in svm:
                lines.append(f"- {name}: {to_ms(entry):.3f} ms, "
                             f"{to_ms(svm[reference]) / to_ms(entry):.1f}× libsvm's ({reference})")
    sim = runs(reports.get("sim_bench", {}))
    for name, entry in sim.items():
        if "views_per_s" in entry:
            lines.append(f"- simulator {name}: {entry['views_per_s']:.1f} views/s "
                         f"({to_ms(entry):.1f} ms per 640×480 view, one thread)")
    return lines


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    reports = load(sys.argv[1])
    if not reports:
        sys.exit(f"bench_summary: no *_bench.json in {sys.argv[1]}")
    context = next(iter(reports.values())).get("context", {})
    commit_path = os.path.join(sys.argv[1], "commit.txt")
    commit = open(commit_path).read().strip() if os.path.exists(commit_path) else "?"
    print("# Benchmark figures\n")
    print(f"Run {context.get('date', '?')} on {context.get('host_name', '?')}: "
          f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"load average {context.get('load_avg', '?')}; cylhon at {commit}. Written by "
          f"scripts/bench_summary.py from `make bench`'s JSON reports.\n")
    print("## Headline (each ratio against a reference of the same run)\n")
    print("\n".join(headline(reports)) + "\n")
    for name, report in reports.items():
        print(f"## {name}\n")
        print("| benchmark | wall ms | counters |")
        print("|---|---|---|")
        for bench, entry in runs(report).items():
            counters = {k: v for k, v in entry.items()
                        if isinstance(v, (int, float)) and k not in
                        ("real_time", "cpu_time", "iterations", "repetitions", "repetition_index",
                         "threads", "family_index", "per_family_instance_index")}
            text = ", ".join(f"{k} {v:.4g}" for k, v in sorted(counters.items()))
            print(f"| {bench} | {to_ms(entry):.4g} | {text} |")
        print()


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The distributions of the first wall impacts of runs, side by side, as a markdown table.

  /usr/bin/python3 tools/openfoam/impact_distributions.py LABEL=RUN_DIR [LABEL=RUN_DIR ...] [--until T]

RUN_DIR is a slagdem run folder (a body-force run, or the dem/ folder of a coupled case); its
wall_impacts.csv holds each particle's first wall contact (speed |v|, angle from the wall plane).
Per run: the number of impacts, the time of the first, mean / standard deviation and the 10, 25, 50,
75 and 90 % quantiles of speed [m/s] and angle [deg], and a 10-bin histogram of each over common
bins. --until T [s] keeps the impacts up to time T only. The tool behind the calibration of the
coupled cases' target swirl (cases/coupled/README.md).
"""
import argparse
import csv
import os
import statistics
import sys


def quantile(values, q):
    s = sorted(values)
    if not s:
        return float("nan")
    pos = q * (len(s) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (pos - lo)


def read(run, until):
    path = os.path.join(run, "wall_impacts.csv")
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit(f"{path}: {e.strerror}")
    t = [float(r["time"]) for r in rows]
    keep = [i for i in range(len(rows)) if until is None or t[i] <= until]
    return ([t[i] for i in keep], [float(rows[i]["speed"]) for i in keep],
            [float(rows[i]["angle_deg"]) for i in keep])


def histogram(values, lo, hi, bins=10):
    counts = [0] * bins
    for v in values:
        k = min(bins - 1, max(0, int((v - lo) / (hi - lo) * bins)))
        counts[k] += 1
    n = max(1, len(values))
    return [c / n for c in counts]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    ap.add_argument("--until", type=float, default=None, help="impacts up to this time [s]")
    a = ap.parse_args(argv)
    data = []
    for spec in a.runs:
        if "=" not in spec:
            ap.error(f"{spec}: give LABEL=RUN_DIR")
        label, run = spec.split("=", 1)
        data.append((label, *read(run, a.until)))
    out = ["| | " + " | ".join(d[0] for d in data) + " |", "|---" * (len(data) + 1) + "|"]

    def row(name, f):
        out.append(f"| {name} | " + " | ".join(f(d) for d in data) + " |")

    row("impacts", lambda d: str(len(d[1])))
    row("first impact [ms]", lambda d: f"{1e3 * min(d[1]):.2f}" if d[1] else "—")
    for k, name in ((2, "speed [m/s]"), (3, "angle [deg]")):
        row(f"{name} mean / std", lambda d, k=k: f"{statistics.mean(d[k]):.2f} / {statistics.pstdev(d[k]):.2f}" if d[k] else "—")
        row(f"{name} quantiles 10 / 25 / 50 / 75 / 90 %",
            lambda d, k=k: " / ".join(f"{quantile(d[k], q):.2f}" for q in (0.1, 0.25, 0.5, 0.75, 0.9)) if d[k] else "—")
    print("\n".join(out))
    if not any(d[2] for d in data):
        print("\nNo run has wall impacts: no histograms.")
        return 0
    for k, name, lo, hi in ((2, "speed [m/s]", 0.0, None), (3, "angle [deg]", 0.0, 90.0)):
        top = hi if hi is not None else max(max(d[k]) for d in data if d[k])
        edges = [lo + (top - lo) * i / 10 for i in range(11)]
        print(f"\nShare of the impacts per {name} bin:\n")
        print("| bin | " + " | ".join(d[0] for d in data) + " |")
        print("|---" * (len(data) + 1) + "|")
        hists = [histogram(d[k], lo, top) for d in data]
        for b in range(10):
            print(f"| {edges[b]:.1f} – {edges[b + 1]:.1f} | " + " | ".join(f"{h[b]:.3f}" for h in hists) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

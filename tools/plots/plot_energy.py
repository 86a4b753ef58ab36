#!/usr/bin/python3
"""Normalised kinetic energy K* = K / K_ref against t/t* for several slagdem runs.

  plot_energy.py RUN_DIR... [--labels L...] [--reference RUN_DIR_OR_LABEL] --out PNG [--csv CSV]

K_ref is the maximum of kinetic_energy of the reference run: --reference (a label, a summary
name or a run folder, which need not be one of the plotted runs), else the run whose summary
name or folder name contains "nsp-nsw", else the first run.  The CSV (default: PNG with a .csv
suffix) holds the plotted numbers: label, t_over_tstar, k_star."""
import argparse
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slagdem_io as sio  # noqa: E402

DEFAULT_REFERENCE = "nsp-nsw"


def find_reference(dirs, labels, ref):
    """(label, run folder) of the reference run."""
    names = [sio.run_name(d) for d in dirs]
    if ref is None:
        for d, label, name in zip(dirs, labels, names):
            if DEFAULT_REFERENCE in name or DEFAULT_REFERENCE in os.path.basename(os.path.normpath(d)):
                return label, d
        return labels[0], dirs[0]
    for d, label, name in zip(dirs, labels, names):
        if ref in (label, name):
            return label, d
    if os.path.isdir(ref):
        for d, label in zip(dirs, labels):
            if os.path.samefile(d, ref):
                return label, d
        return sio.run_name(ref), ref
    raise SystemExit(f"error: --reference {ref!r} is neither a label, a run name nor a run folder")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--labels", nargs="+", help="one legend label per run (default: summary name)")
    ap.add_argument("--reference", help="run folder or label whose max kinetic energy is K_ref")
    ap.add_argument("--out", required=True, help="output PNG")
    ap.add_argument("--csv", help="output CSV (default: OUT with .csv suffix)")
    ap.add_argument("--yscale", choices=("auto", "log", "linear"), default="auto",
                    help="auto: log if the positive K* span more than two decades")
    ap.add_argument("--ymin", type=float,
                    help="lower K* limit (default on a log axis: the smallest K*, at least 1e-12 max K*)")
    ap.add_argument("--title", help="plot title")
    args = ap.parse_args(argv)

    labels = sio.run_labels(args.runs, args.labels)
    ref_label, ref_dir = find_reference(args.runs, labels, args.reference)
    k_ref = float(np.max(sio.read_energy(ref_dir)["kinetic_energy"], initial=0.0))
    if not k_ref > 0:
        raise SystemExit(f"error: reference run {ref_label} ({ref_dir}) has no positive kinetic energy")
    print(f"reference: {ref_label} ({ref_dir}), K_ref = {k_ref:.6g} J")

    series = []
    for d, label in zip(args.runs, labels):
        e = sio.read_energy(d)
        series.append((label, e["t_over_tstar"], e["kinetic_energy"] / k_ref))

    positive = np.concatenate([k[k > 0] for _, _, k in series])
    yscale = args.yscale
    if yscale == "auto":
        yscale = "log" if positive.size and positive.max() / positive.min() > 100 else "linear"

    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    for label, t, k in series:
        shown = k > 0 if yscale == "log" else np.ones_like(k, dtype=bool)
        ax.plot(t[shown], k[shown], lw=1.6, label=label)
    ax.set_yscale(yscale)
    if args.ymin is not None:
        ax.set_ylim(bottom=args.ymin)
    elif yscale == "log" and positive.size:
        ax.set_ylim(bottom=0.7 * max(positive.min(), 1e-12 * positive.max()))
    ax.set_xlabel("t/t*")
    ax.set_ylabel("K*")
    ax.set_title(args.title or f"K* = K / K_ref,  K_ref = max K of {ref_label} = {k_ref:.3g} J", fontsize=10)
    ax.grid(True, which="major", alpha=0.4)
    if yscale == "log":
        ax.grid(True, which="minor", alpha=0.12)
    ax.legend(fontsize=9)
    fig.savefig(args.out, dpi=150)
    plt.close(fig)

    csv_path = args.csv or os.path.splitext(args.out)[0] + ".csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "t_over_tstar", "k_star"])
        for label, t, k in series:
            w.writerows((label, f"{a:.9g}", f"{b:.9g}") for a, b in zip(t, k))
    print(f"wrote {args.out} and {csv_path} ({yscale} y axis)")


if __name__ == "__main__":
    main()

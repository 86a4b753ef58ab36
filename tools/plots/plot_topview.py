#!/usr/bin/python3
"""Top views (x-y plane, looking down the cylinder axis z) of the final particle states.

  plot_topview.py RUN_DIR... [--labels L...] --out PNG [--csv CSV] [--cylinder-radius R]

One panel per run (4 runs -> 2x2), particles drawn to scale as circles coloured by |v| on a
colour scale shared by all panels, and the cylinder wall.  The wall radius is read from the
run's case.resolved.yaml (domain: cylinder_radius:) if present, else --cylinder-radius
(default 0.02 m).  The CSV (default: PNG with a .csv suffix) holds what is drawn:
label, x, y, speed, radius."""
import argparse
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slagdem_io as sio  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR")
    ap.add_argument("--labels", nargs="+", help="one panel title per run (default: summary name)")
    ap.add_argument("--out", required=True, help="output PNG")
    ap.add_argument("--csv", help="output CSV (default: OUT with .csv suffix)")
    ap.add_argument("--cylinder-radius", type=float, default=0.02,
                    help="wall radius in m when the run has no case.resolved.yaml (default 0.02)")
    ap.add_argument("--vmax", type=float, help="top of the speed colour scale in m/s (default: max |v|)")
    ap.add_argument("--cmap", default="viridis")
    args = ap.parse_args(argv)

    labels = sio.run_labels(args.runs, args.labels)
    runs = []
    for d, label in zip(args.runs, labels):
        s = sio.read_final_state(d)
        order = np.argsort(s["z"])  # seen from +z: the highest particle is drawn last (on top)
        speed = np.sqrt(s["vx"] ** 2 + s["vy"] ** 2 + s["vz"] ** 2)[order]
        runs.append(dict(label=label, x=s["x"][order], y=s["y"][order], r=s["radius"][order],
                         speed=speed, wall=sio.read_cylinder_radius(d, args.cylinder_radius)))

    vmax = args.vmax or max((float(r["speed"].max()) for r in runs if r["speed"].size), default=0.0) or 1.0
    norm = Normalize(vmin=0.0, vmax=vmax)
    cmap = plt.get_cmap(args.cmap)

    ncols = math.ceil(math.sqrt(len(runs)))
    nrows = math.ceil(len(runs) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols + 1.0, 3.6 * nrows),
                             squeeze=False, constrained_layout=True)
    for ax in axes.flat[len(runs):]:
        ax.set_visible(False)
    extent = 1.05e3 * max(max(run["wall"], float(np.max(np.hypot(run["x"], run["y"]) + run["r"], initial=0)))
                          for run in runs)  # mm, common to all panels
    for ax, run in zip(axes.flat, runs):
        mm = {k: 1e3 * run[k] for k in ("x", "y", "r", "wall")}  # drawn in mm, CSV stays SI
        if mm["x"].size:
            ax.add_collection(EllipseCollection(
                2 * mm["r"], 2 * mm["r"], np.zeros_like(mm["r"]), units="xy",
                offsets=np.column_stack([mm["x"], mm["y"]]), offset_transform=ax.transData,
                cmap=cmap, norm=norm, array=run["speed"], edgecolors="none"))
        ax.add_patch(plt.Circle((0, 0), mm["wall"], fill=False, color="0.25", lw=1.2))
        ax.set_xlim(-extent, extent)
        ax.set_ylim(-extent, extent)
        ax.set_aspect("equal")
        ax.set_title(f"{run['label']}  ({run['x'].size} particles, wall R = {mm['wall']:g} mm)", fontsize=9)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.tick_params(labelsize=8)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(),
                 label="|v| [m/s]", shrink=0.85)
    fig.savefig(args.out, dpi=200)
    plt.close(fig)

    csv_path = args.csv or os.path.splitext(args.out)[0] + ".csv"
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "x", "y", "speed", "radius"])
        for run in runs:
            w.writerows((run["label"], f"{x:.9g}", f"{y:.9g}", f"{v:.9g}", f"{r:.9g}")
                        for x, y, v, r in zip(run["x"], run["y"], run["speed"], run["r"]))
    print(f"wrote {args.out} and {csv_path}: {len(runs)} panel(s), |v| scale 0..{vmax:.4g} m/s, "
          "wall radius " + ", ".join(f"{r['wall']:g}" for r in runs) + " m")


if __name__ == "__main__":
    main()

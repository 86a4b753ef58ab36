#!/usr/bin/python3
"""The drag-against-body-force table at matched states, from the metrics.csv of the two comparisons
tools/coupled_job.sh makes: at both plateaus (PLATEAU/metrics.csv) and at the same number of particles
at the wall (WALL/metrics.csv, if that comparison was made). Each cell is "body force / drag" of one
regime; the runs are the columns labelled "<REGIME> body force" and "<REGIME> drag" (coupled_job's
labels).

  tools/openfoam/matched_table.py --plateau DIR [--wall-reached DIR] [--impacts FIRST_IMPACTS_MD] > matched.md
"""
import argparse
import csv
import math
import os
import sys

REGIMES = ["NSP-NSW", "NSP-SW", "SP-NSW", "SP-SW"]
DASH = {"NSP-NSW": "NSP–NSW", "NSP-SW": "NSP–SW", "SP-NSW": "SP–NSW", "SP-SW": "SP–SW"}
# (group.metric, row label, significant digits)
PLATEAU_ROWS = [
    ("state.frame_t_over_tstar", "analysed state, t/t*", 4),
    ("equilibrium.plateau_t_over_tstar", "plateau from t/t*", 3),
    ("equilibrium.plateau_mean_over_max", "K on the plateau / the run's largest K", 2),
    ("impacts.impacts", "particles that reached the wall", 4),
]
WALL_ROWS = [
    ("state.frame_t_over_tstar", "analysed state, t/t*", 3),
    ("impacts.impacts", "particles that had reached the wall by then", 4),
]
LAYER_ROWS = [
    ("impacts.impact_speed_mean", "first-impact speed mean [m/s]", 3),
    ("impacts.impact_speed_std", "first-impact speed std [m/s]", 2),
    ("impacts.impact_angle_median", "first-impact angle median [deg]", 3),
    ("regions.share_body_force_region", "share still inside r < r′", 2),
    ("layer.layers_h90", "layer thickness h90 [layers]", 2),
    ("layer.peak_solid_fraction", "peak solid fraction near the wall", 2),
    ("layer.first_layer_void_fraction", "void fraction of the first layer", 2),
    ("layer.wall_coverage", "wall coverage", 2),
    ("layer.azimuthal_cv", "deposit non-uniformity along the wall (azimuthal CV)", 2),
    ("clusters.largest_cluster", "largest cluster [particles]", 3),
    ("contacts.coordination", "contacts per particle", 2),
]


def read_metrics(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {f"{r['group']}.{r['metric']}": r for r in rows}


def fmt(v, digits):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return "—"
    if not math.isfinite(x):
        return "—"
    return f"{x:.{digits}g}"


def table(metrics, rows, out):
    out.append("| | " + " | ".join(DASH[r] for r in REGIMES) + " |")
    out.append("|---|" + "---:|" * len(REGIMES))
    for key, label, digits in rows:
        m = metrics.get(key)
        if m is None:
            continue
        cells = [f"{fmt(m.get(r + ' body force'), digits)} / {fmt(m.get(r + ' drag'), digits)}" for r in REGIMES]
        out.append(f"| {label}, body force / drag | " + " | ".join(cells) + " |")
    out.append("")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plateau", required=True, help="the comparison at both plateaus (its folder)")
    ap.add_argument("--wall-reached", help="the comparison at N particles at the wall (its folder)")
    ap.add_argument("--impacts", help="first_impacts.md (whole runs), linked from the table")
    a = ap.parse_args(argv)
    out = ["# Drag against body force at matched states", "",
           "Each cell: body force / drag (two-way coupled swirling gas), per regime. Made by "
           "`tools/openfoam/matched_table.py` from the comparisons of `tools/coupled_job.sh`; every metric is "
           "defined in tools/analysis/README.md.", ""]
    path = os.path.join(a.plateau, "metrics.csv")
    if not os.path.isfile(path):
        print(f"matched_table: {path}: no such file (the comparison at the plateaus)", file=sys.stderr)
        return 2
    out.append("## At both plateaus")
    out.append("")
    out.append("The body force's fully developed runs (the reproduction's fully_developed study) and the coupled "
               "runs, each at its final state, which the equilibrium detector puts at least 100 t* after the start "
               "of its plateau. The impacts are every first wall impact up to that state.")
    out.append("")
    pm = read_metrics(path)
    table(pm, PLATEAU_ROWS + LAYER_ROWS, out)
    wpath = os.path.join(a.wall_reached, "metrics.csv") if a.wall_reached else None
    out.append("## At the same number of particles at the wall")
    out.append("")
    if wpath and os.path.isfile(wpath):
        wm = read_metrics(wpath)
        out.append("Each run at its frame nearest the step at which the given number of particles had touched the "
                   "wall (`slagdem compare --wall-reached N`): the body-force slice cases run with a frame every t* "
                   "(runs/body-force-frames/) and the coupled runs (frames every 15 t*). The second row says how "
                   "near the frames come.")
        out.append("")
        table(wm, WALL_ROWS + LAYER_ROWS, out)
    else:
        out.append("Not made (fewer particles than asked reached the wall in a run: a shortened job).")
        out.append("")
    if a.impacts:
        out.append(f"The first-impact distributions over the whole runs: [{os.path.basename(a.impacts)}]"
                   f"({os.path.basename(a.impacts)}).")
        out.append("")
    sys.stdout.write("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

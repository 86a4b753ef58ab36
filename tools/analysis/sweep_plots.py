#!/usr/bin/python3
"""Figures of `slagdem sweep` (called by the C++ command; usable by hand).

  sweep_plots.py --sweep DIR [--quiet]

Inputs in DIR:
  sweep.json   name, t_star (s; null: each run's own t*, the t_over_tstar of its energy.csv), axes [{name, key, values (strings, in the sweep's order), replicate}],
               plot_metrics [metric column names], points [{name, dir, values {axis: value},
               k_ref (J), status}]. At most one axis is a replicate axis (the seeds).
  sweep.csv    point, one column per axis, status, then numeric metric columns ("" or nan: none).
  <dir>/energy.csv of every point: step, time, t_over_tstar (runs with a t*), kinetic_energy, ... (by header name).
Only points with status "finished" are drawn. A point without a readable energy.csv, without a
positive k_ref or without t* is left out of the K* figures, with a warning on stderr.

Outputs in DIR (each PNG with the CSV of the numbers it shows beside it):
  k_star_<A>.png     for every non-replicate axis A: K* = K / k_ref against t/t* of all points,
  k_star_<A>.csv     coloured by the value of A, line style by the values of the other
                     non-replicate axes; replicates share colour and style.
                     CSV: point,t_over_tstar,k_star (at most ~2000 samples per point).
                     Without any non-replicate axis: k_star.png / k_star.csv, one colour per point.
  metrics_vs_<A>.png one panel per metric of plot_metrics that is a column of sweep.csv: the mean
  metrics_vs_<A>.csv over the replicates against the values of A, error bar = sample std of the
                     replicates (0 for one), replicates as faint dots; one series per combination
                     of the other non-replicate axes. Numeric x axis when every value of A is a
                     number (log when all > 0 and max/min >= 20), else categories in the axis' order.
                     CSV: metric,series,axis_value,mean,std,n (n = replicates with a value).
                     Without any non-replicate axis the replicate axis is the x axis (n = 1 each),
                     with the mean ± std over all replicates (rows with axis_value "all").
<A> is the axis name with every character other than [A-Za-z0-9_.-] replaced by '_'.
Exit status: 0 on success, 1 if sweep.json or sweep.csv is missing or malformed."""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import NullLocator  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run_io as sio  # noqa: E402

QUIET = False
MAX_SAMPLES = 2000
STYLES = ("-", "--", ":", "-.")
MARKERS = (None, "o", "s", "^", "v", "D")
DPI = 130


class InputError(Exception):
    pass


def say(msg):
    if not QUIET:
        print(msg)


def warn(msg):
    print(f"sweep_plots: warning: {msg}", file=sys.stderr)


def safe(name):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", str(name))


def write_csv(path, header, rows):
    sio.write_csv(path, header, rows)
    say(f"wrote {path}")


def save(fig, path, **kw):
    """path (a .png) and the same figure as PDF beside it."""
    fig.savefig(path, dpi=DPI, **kw)
    fig.savefig(os.path.splitext(path)[0] + ".pdf", **kw)
    plt.close(fig)
    say(f"wrote {path} (and .pdf)")


def to_float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def colours(n):
    cmap = plt.get_cmap("tab10") if n <= 10 else plt.get_cmap("viridis")
    return [cmap(k) if n <= 10 else cmap(k / max(n - 1, 1)) for k in range(n)]


def style(k):
    return STYLES[k % len(STYLES)], MARKERS[(k // len(STYLES)) % len(MARKERS)]


# ---- inputs ---------------------------------------------------------------------------------------

def load_sweep(d):
    path = os.path.join(d, "sweep.json")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not found")
    try:
        with open(path) as f:
            sw = json.load(f)
        axes = [{"name": str(a["name"]), "values": [str(v) for v in a["values"]],
                 "replicate": bool(a.get("replicate", False))} for a in sw.get("axes", [])]
        points = [{"name": str(p["name"]), "dir": str(p["dir"]),
                   "values": {str(k): str(v) for k, v in (p.get("values") or {}).items()},
                   "k_ref": to_float(p.get("k_ref")), "status": str(p.get("status", "")),
                   "t_star": to_float(sw.get("t_star"))}
                  for p in sw["points"]]
        metrics = [str(m) for m in sw.get("plot_metrics", [])]
    except KeyError as e:
        raise InputError(f"{path}: malformed (an axis or point without the key {e})") from None
    except (ValueError, TypeError, AttributeError) as e:
        raise InputError(f"{path}: malformed ({type(e).__name__}: {e})") from None
    if sum(a["replicate"] for a in axes) > 1:
        raise InputError(f"{path}: malformed (more than one replicate axis)")
    return str(sw.get("name", os.path.basename(os.path.normpath(d)))), axes, points, metrics


def load_table(d):
    """sweep.csv as (header, {point name: {column: text}})."""
    path = os.path.join(d, "sweep.csv")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not found")
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    if not rows or "point" not in [h.strip() for h in rows[0]]:
        raise InputError(f"{path}: malformed (no header row with a 'point' column)")
    header = [h.strip() for h in rows[0]]
    table = {}
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise InputError(f"{path}:{n}: malformed ({len(r)} fields, header has {len(header)})")
        row = dict(zip(header, (c.strip() for c in r)))
        table[row["point"]] = row
    return header, table


def load_curve(d, p):
    """(t/t*, K*) of a point, decimated to at most MAX_SAMPLES rows; None (with a warning) if unusable."""
    run = os.path.join(d, p["dir"])
    if not os.path.isfile(os.path.join(run, "energy.csv")):
        warn(f"{os.path.join(run, 'energy.csv')}: not found; point {p['name']} skipped")
        return None
    try:
        e = sio.read_energy(run)
    except ValueError as err:
        warn(f"{err}; point {p['name']} skipped")
        return None
    if not p["k_ref"] > 0:
        warn(f"point {p['name']}: no positive k_ref in sweep.json; skipped in the K* figures")
        return None
    # the sweep's own time unit when it gives one (points whose t* differ, e.g. a sweep of the
    # tangential ratio, are then drawn on one time axis), else each run's t*
    ts = p["t_star"]
    t = e["time"] / ts if ts is not None and math.isfinite(ts) and ts > 0 else e["t_over_tstar"]
    k = e["kinetic_energy"] / p["k_ref"]
    if not np.any(t > 0):
        warn(f"point {p['name']}: energy.csv has no t* (no t_over_tstar column: no swirl body force); skipped in the K* figures")
        return None
    stride = max(1, math.ceil(t.size / MAX_SAMPLES))
    keep = np.unique(np.append(np.arange(0, t.size, stride), t.size - 1))  # the last row too
    return t[keep], k[keep]


# ---- K* -------------------------------------------------------------------------------------------

def plot_k_star(d, name, points, curves, axes, axis):
    """One figure of every curve, coloured by `axis` (None: one colour per point)."""
    others = [a for a in axes if not a["replicate"] and a is not axis]
    cvals = axis["values"] if axis else [p["name"] for p in points]
    combos = sorted({tuple(p["values"].get(a["name"], "") for a in others) for p in points},
                    key=lambda c: [a["values"].index(v) if v in a["values"] else len(a["values"])
                                   for a, v in zip(others, c)])
    cols = colours(len(cvals))
    fig, ax = plt.subplots(figsize=(8.0, 4.8), constrained_layout=True)
    rows, kmax = [], 0.0
    for p in points:
        t, k = curves[p["name"]]
        c = cols[cvals.index(p["values"].get(axis["name"]) if axis else p["name"])]
        ls, mk = style(combos.index(tuple(p["values"].get(a["name"], "") for a in others)))
        ax.plot(t, k, color=c, ls=ls, marker=mk, markevery=max(1, t.size // 12), ms=3, lw=0.9, alpha=0.85)
        rows += [(p["name"], a, b) for a, b in zip(t, k)]
        kmax = max(kmax, float(np.nanmax(k, initial=0.0)))
    shown = {p["values"].get(axis["name"]) for p in points} if axis else set(cvals)
    handles = [Line2D([], [], color=c, lw=1.5, label=f"{axis['name']} = {v}" if axis else v)
               for v, c in zip(cvals, cols) if v in shown]
    first = ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if others and len(combos) > 1:
        ax.add_artist(first)
        sh = [Line2D([], [], color="0.3", lw=1.0, ls=style(j)[0], marker=style(j)[1], ms=3,
                     label=", ".join(f"{a['name']} = {v}" for a, v in zip(others, combo)))
              for j, combo in enumerate(combos)]
        ax.legend(handles=sh, fontsize=7, loc="lower left", bbox_to_anchor=(1.01, 0.0))
    positive = np.concatenate([k[k > 0] for t, k in curves.values()]) if curves else np.array([])
    if positive.size and positive.max() / positive.min() > 100:
        ax.set_yscale("log")
        ax.set_ylim(bottom=0.7 * max(positive.min(), 1e-12 * positive.max()), top=1.5 * kmax)
    ax.set_xlabel("t/t*")
    ax.set_ylabel("K* = K / K_ref")
    rep = next((a["name"] for a in axes if a["replicate"]), None)
    ax.set_title(f"{name}: K* = K / k_ref of {len(points)} finished points"
                 + (f" (replicates over {rep}: same colour and style)" if rep else ""), fontsize=9)
    ax.grid(True, alpha=0.35)
    stem = f"k_star_{safe(axis['name'])}" if axis else "k_star"
    save(fig, os.path.join(d, stem + ".png"), bbox_inches="tight")  # with the legends beside the plot
    write_csv(os.path.join(d, stem + ".csv"), ["point", "t_over_tstar", "k_star"], rows)


# ---- metrics --------------------------------------------------------------------------------------

def group_stats(values):
    v = np.asarray([x for x in values if np.isfinite(x)], dtype=float)
    if not v.size:
        return math.nan, math.nan, 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)


def plot_metrics(d, name, points, table, metrics, axes, axis):
    """One panel per metric against the values of `axis`, grouped over the replicate axis."""
    others = [a for a in axes if not a["replicate"] and a is not axis]
    xs = axis["values"]
    nums = [to_float(v) for v in xs]
    numeric = all(np.isfinite(nums))
    logx = numeric and min(nums) > 0 and max(nums) / min(nums) >= 20
    series = {}  # series label -> {axis value -> [points]}
    for p in points:
        label = ", ".join(f"{a['name']} = {p['values'].get(a['name'], '')}" for a in others) or "all"
        series.setdefault(label, {}).setdefault(p["values"].get(axis["name"]), []).append(p)
    cols = colours(len(series))
    ncols = min(3, len(metrics))
    nrows = math.ceil(len(metrics) / ncols)
    fig, panels = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.5 * nrows + 0.6), squeeze=False,
                               constrained_layout=True)
    for ax in panels.flat[len(metrics):]:
        ax.set_visible(False)
    rows = []
    for ax, m in zip(panels.flat, metrics):
        for j, (label, groups) in enumerate(series.items()):
            shift = 0.0 if numeric or len(series) == 1 else 0.25 * (j / (len(series) - 1) - 0.5)
            line = []
            for v in xs:
                if v not in groups:
                    continue
                vals = [to_float(table.get(p["name"], {}).get(m)) for p in groups[v]]
                mean, std, n = group_stats(vals)
                rows.append((m, label, v, mean, std, n))
                x = nums[xs.index(v)] if numeric else xs.index(v) + shift
                fin = [y for y in vals if np.isfinite(y)]
                if len(fin) > 1:
                    ax.plot([x] * len(fin), fin, ls="none", marker=".", ms=5, color=cols[j], alpha=0.45)
                if n:
                    line.append((x, mean, std))
            if line:
                x, y, e = (np.array(c) for c in zip(*line))
                joined = numeric and not axis["replicate"]  # categories and seeds are not joined
                ax.errorbar(x, y, yerr=e, color=cols[j], marker="o", ms=4, lw=1.2, capsize=3, label=label,
                            ls="-" if joined else "none")
            if axis["replicate"]:  # against the replicates themselves: their mean ± std as a band
                mean, std, n = group_stats([to_float(table.get(p["name"], {}).get(m))
                                            for ps in groups.values() for p in ps])
                rows.append((m, label, "all", mean, std, n))
                if n:
                    ax.axhline(mean, color=cols[j], ls="--", lw=1.0)
                    ax.axhspan(mean - std, mean + std, color=cols[j], alpha=0.12, lw=0)
        if not any(np.isfinite(r[3]) for r in rows if r[0] == m):
            ax.text(0.5, 0.5, "no values", transform=ax.transAxes, ha="center", va="center", color="0.4")
        ax.set_title(m, fontsize=9)
        ax.set_xlabel(axis["name"] + (" (log scale)" if logx else ""))
        ax.grid(True, alpha=0.35)
        ax.tick_params(labelsize=8)
        if logx:
            ax.set_xscale("log")
            ax.xaxis.set_minor_locator(NullLocator())
        if numeric:
            ax.set_xticks(nums)
            ax.set_xticklabels(xs, fontsize=7)
            lo, hi = (math.log(min(nums)), math.log(max(nums))) if logx else (min(nums), max(nums))
            pad = 0.06 * (hi - lo) if hi > lo else (0.5 if logx else 0.1 * abs(hi) or 1.0)
            ax.set_xlim(*((math.exp(lo - pad), math.exp(hi + pad)) if logx else (lo - pad, hi + pad)))
        if not numeric:
            long = max(len(v) for v in xs) > 8
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels(xs, rotation=20 if long else 0, ha="right" if long else "center", fontsize=7)
            ax.set_xlim(-0.5, len(xs) - 0.5)
    handles, labels = panels.flat[0].get_legend_handles_labels()
    if len(series) > 1 and handles:  # in a spare panel if there is one, else in the first
        spare = panels.flat[len(metrics)] if len(metrics) < panels.size else None
        if spare is not None:
            spare.set_visible(True)
            spare.axis("off")
            spare.legend(handles, labels, fontsize=8, loc="center")
        else:
            panels.flat[0].legend(fontsize=7)
    rep = next((a["name"] for a in axes if a["replicate"]), None)
    how = (f"; mean ± std over {rep}, replicates as faint dots" if rep and rep != axis["name"]
           else f"; dashed: mean over {rep}, band ± std" if rep else "")
    fig.suptitle(f"{name}: metrics against {axis['name']}{how}", fontsize=10)
    stem = f"metrics_vs_{safe(axis['name'])}"
    save(fig, os.path.join(d, stem + ".png"))
    write_csv(os.path.join(d, stem + ".csv"), ["metric", "series", "axis_value", "mean", "std", "n"], rows)


def main(argv=None):
    global QUIET
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sweep", required=True, metavar="DIR", help="sweep folder (sweep.json, sweep.csv)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    QUIET = args.quiet
    d = args.sweep
    try:
        name, axes, points, metrics = load_sweep(d)
        header, table = load_table(d)
    except (InputError, OSError) as e:
        print(f"sweep_plots: error: {e}", file=sys.stderr)
        return 1
    finished = [p for p in points if p["status"] == "finished"]
    for p in finished:  # axis values from sweep.csv where sweep.json has none
        for a in axes:
            p["values"].setdefault(a["name"], table.get(p["name"], {}).get(a["name"], ""))
        if p["name"] not in table:
            warn(f"point {p['name']} has no row in sweep.csv; its metrics are not available")
    for a in axes:  # a value that is not among the axis' values goes last
        a["values"] += sorted({p["values"][a["name"]] for p in finished} - set(a["values"]))
    if not finished:
        warn(f"{d}: no finished point; no figures written")
        return 0
    varying = [a for a in axes if not a["replicate"]]
    curves = {p["name"]: c for p in finished for c in [load_curve(d, p)] if c is not None}
    drawn = [p for p in finished if p["name"] in curves]
    if drawn:
        for axis in varying or [None]:
            plot_k_star(d, name, drawn, curves, axes, axis)
    missing = [m for m in metrics if m not in header]
    if missing:
        warn(f"plot_metrics not in sweep.csv (not drawn): {', '.join(missing)}")
    shown = [m for m in metrics if m in header]
    if shown:
        for axis in varying or [a for a in axes if a["replicate"]]:
            plot_metrics(d, name, finished, table, shown, axes, axis)
    return 0


if __name__ == "__main__":
    sys.exit(main())

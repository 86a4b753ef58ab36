#!/usr/bin/python3
"""Figures of `slagdem compare` (called by the C++ command; usable by hand).

  compare_plots.py --out REPORT --runs DIR... [--labels L...] [--reference-dir DIR]
                   [--reference-label L] [--patch-width D] [--quiet]

Every run folder must hold an analysis (DIR/analysis/ written by `slagdem analyze`): the figures
are made from its CSVs (state.csv, profiles.csv, analysis.json) and from the run's energy.csv and
wall_impacts.csv. Each figure is written as PNG and PDF (vector; the particles of the top views and of the wall
close-up rasterized, to keep the files small), with the CSV of the numbers it shows beside it:

  k_star.png      k_star.csv (label,t_over_tstar,k_star) + k_star_plateaus.csv
  topview.png     topview.csv (label,id,x,y,z,speed,radius)
  wall_patch.png  wall_patch.csv (label,id,u,z,s,radius,s_over_d,theta0)
  profiles.png    profiles.csv (label,s_mid_over_d,solid_fraction,number_density,count,mean_speed)
  impacts.png     impacts.csv (label,quantity,bin_lo,bin_hi,count,fraction)

All values in the CSVs are SI (m, m/s, 1/m^3) unless the column says otherwise (_over_d, k_star);
the figures show mm where marked."""
import argparse
import json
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

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run_io as sio  # noqa: E402

QUIET = False


def say(msg):
    if not QUIET:
        print(msg)


write_csv = sio.write_csv


def save_figure(fig, out, stem, dpi):
    """stem.png and stem.pdf in out."""
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{stem}.{ext}"), dpi=dpi)
    plt.close(fig)


def state_time(r):
    """The analysed state's time, for a panel title: t/t* with a body force, else t in ms."""
    f = r.analysis["frame"]
    if f.get("t_over_tstar") is not None and f["t_over_tstar"] > 0:
        return f"t/t* = {f['t_over_tstar']:.4g}"
    return f"t = {1e3 * f['time']:.4g} ms" if f.get("time") is not None else "t unknown"


class Run:
    """One run folder with its analysis."""

    def __init__(self, path, label):
        self.dir = path
        self.label = label
        adir = os.path.join(path, "analysis")
        with open(os.path.join(adir, "analysis.json")) as f:
            self.analysis = json.load(f)
        self.energy = sio.read_energy(path)
        self.state = sio.read_csv_columns(os.path.join(adir, "state.csv"),
                                          ("id", "x", "y", "z", "vx", "vy", "vz", "radius", "s", "speed", "theta"),
                                          ("region",))
        self.profile = sio.read_csv_columns(os.path.join(adir, "profiles.csv"),
                                            ("s_mid_over_d", "solid_fraction", "number_density", "count",
                                             "mean_speed"))
        geo = self.analysis["geometry"]
        self.rc = float(geo["cylinder_radius"])
        self.z_min, self.z_max = float(geo["z_min"]), float(geo["z_max"])
        self.d = float(geo["diameter"])
        self.w = float(geo["near_wall_width"])
        self.step = self.analysis["frame"]["step"]
        imp = os.path.join(path, "wall_impacts.csv")
        self.impacts = None
        if os.path.exists(imp):
            cols = sio.read_csv_columns(imp, ("step", "speed", "angle_deg"), ("wall",))
            if cols["step"].size and self.step is not None and self.step >= 0:
                keep = cols["step"] <= self.step  # impacts up to the analysed state, as the C++ analysis
                cols = {k: v[keep] for k, v in cols.items()}
            self.impacts = cols


# ---- K* ------------------------------------------------------------------------------------------

def run_tstar(r):
    """The run's t* [s] from its energy.csv (time / t_over_tstar), None without a body force."""
    t, q = r.energy["time"], r.energy["t_over_tstar"]
    k = np.nonzero(q > 0)[0]
    return float(t[k[-1]] / q[k[-1]]) if k.size else None


def plot_k_star(runs, out, k_ref, ref_label, ref_index=0):
    # a run without t* (a coupled run: no body force) is put on the time scale of the reference run,
    # else of the first run that has one, so that drag and body force share one axis
    scales = [run_tstar(r) for r in runs]
    common = scales[ref_index] if scales[ref_index] else next((x for x in scales if x), None)
    series, plateaus = [], []
    borrowed = []
    for r, ts in zip(runs, scales):
        t = r.energy["t_over_tstar"]
        if ts is None and common:
            t = r.energy["time"] / common
            borrowed.append(r.label)
        k = r.energy["kinetic_energy"] / k_ref
        series.append((r, t, k))
        q = r.analysis["equilibrium"]
        if q["reached"]:
            plateaus.append((r.label, 1, q["t_eq_over_tstar"], float(t.max()), q["mean"] / k_ref, q["std"] / k_ref, ""))
        else:
            plateaus.append((r.label, 0, "", float(t.max()) if t.size else "", "", "", q.get("reason", "")))
    positive = np.concatenate([k[k > 0] for _, _, k in series]) if series else np.array([])
    log = positive.size > 0 and positive.max() / positive.min() > 100
    fig, ax = plt.subplots(figsize=(7.0, 4.6), constrained_layout=True)
    for (r, t, k), p in zip(series, plateaus):
        shown = k > 0 if log else np.ones_like(k, dtype=bool)
        line, = ax.plot(t[shown], k[shown], lw=1.5, label=r.label)
        if p[1]:
            t_eq, t_end, mean, std = p[2], p[3], p[4], p[5]
            c = line.get_color()
            lo = max(mean - std, mean * 1e-3) if log else mean - std
            ax.fill_between([t_eq, t_end], [lo, lo], [mean + std, mean + std], color=c, alpha=0.25, lw=0, zorder=4)
            ax.plot([t_eq, t_end], [mean, mean], ls="--", color="k", lw=1.1, zorder=5)
            ax.plot([t_eq], [mean], marker="o", ms=6, mfc=c, mec="k", zorder=6)
            ax.axvline(t_eq, ls=":", color=c, lw=1.0)
            ax.annotate(f"t_eq = {t_eq:.3g}", (t_eq, mean), textcoords="offset points", xytext=(3, 6),
                        fontsize=7, color=c)
    if log:
        ax.set_yscale("log")
        ax.set_ylim(bottom=0.7 * max(positive.min(), 1e-12 * positive.max()))
    ax.set_xlabel("t/t*" + (f"  (t* = {common:.3g} s for {', '.join(borrowed)}: no body force)" if borrowed else ""))
    ax.set_ylabel("K* = K / K_ref")
    ax.set_title(f"K*, K_ref = max K of {ref_label} = {k_ref:.3g} J; plateaus: dot at t_eq, dashed mean, band ± std",
                 fontsize=9)
    ax.grid(True, alpha=0.35)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save_figure(fig, out, "k_star", 150)
    write_csv(os.path.join(out, "k_star.csv"), ["label", "t_over_tstar", "k_star"],
              [(r.label, a, b) for r, t, k in series for a, b in zip(t, k)])
    write_csv(os.path.join(out, "k_star_plateaus.csv"),
              ["label", "reached", "t_eq_over_tstar", "t_end_over_tstar", "k_star_mean", "k_star_std", "reason"], plateaus)


# ---- top views ------------------------------------------------------------------------------------

def plot_topview(runs, out):
    vmax = max((float(r.state["speed"].max()) for r in runs if r.state["speed"].size), default=0.0) or 1.0
    norm = Normalize(0.0, vmax)
    cmap = plt.get_cmap("viridis")
    ncols = math.ceil(math.sqrt(len(runs)))
    nrows = math.ceil(len(runs) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols + 1.0, 3.6 * nrows), squeeze=False,
                             constrained_layout=True)
    for ax in axes.flat[len(runs):]:
        ax.set_visible(False)
    extent = 1.05e3 * max(r.rc for r in runs)
    rows = []
    for ax, r in zip(axes.flat, runs):
        s = r.state
        order = np.argsort(s["z"], kind="stable")  # seen from +z: the highest particle on top
        x, y, rad, sp = (1e3 * s["x"][order], 1e3 * s["y"][order], 1e3 * s["radius"][order], s["speed"][order])
        if x.size:
            ax.add_collection(EllipseCollection(2 * rad, 2 * rad, np.zeros_like(rad), units="xy",
                                                offsets=np.column_stack([x, y]), offset_transform=ax.transData, rasterized=True,
                                                cmap=cmap, norm=norm, array=sp, edgecolors="none"))
        ax.add_patch(plt.Circle((0, 0), 1e3 * r.rc, fill=False, color="0.25", lw=1.0))
        ax.set_xlim(-extent, extent)
        ax.set_ylim(-extent, extent)
        ax.set_aspect("equal")
        ax.set_title(f"{r.label}\n{state_time(r)}", fontsize=9)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.tick_params(labelsize=8)
        for k in order:
            rows.append((r.label, int(s["id"][k]), s["x"][k], s["y"][k], s["z"][k], s["speed"][k], s["radius"][k]))
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), label="|v| [m/s]", shrink=0.85)
    save_figure(fig, out, "topview", 200)
    write_csv(os.path.join(out, "topview.csv"), ["label", "id", "x", "y", "z", "speed", "radius"], rows)
    return vmax


# ---- wall patch (3D) ------------------------------------------------------------------------------

def wrap_angle(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def choose_patch(r, width):
    """theta0 of the patch: the window of arc width `width` (m) holding the most particles within
    2 d of the wall (the first of equal ones, candidates every degree)."""
    s, th = r.state["s"], r.state["theta"]
    near = s <= 2 * r.d
    half = 0.5 * width / r.rc
    best, best_n = 0.0, -1
    for c in np.radians(np.arange(-180.0, 180.0, 1.0)):
        n = int(np.count_nonzero(near & (np.abs(wrap_angle(th - c)) <= half)))
        if n > best_n:
            best, best_n = c, n
    return best


def patch_particles(r, width, height):
    theta0 = choose_patch(r, width)
    u = r.rc * wrap_angle(r.state["theta"] - theta0)
    lz = r.z_max - r.z_min
    z = r.state["z"] - r.z_min
    if lz > 0:
        z = np.mod(z, lz)
    sel = (np.abs(u) <= 0.5 * width) & (z <= height) & (r.state["s"] <= r.w)
    idx = np.nonzero(sel)[0]
    return theta0, idx, u[idx], z[idx]


def sphere_mesh(n=10):
    a = np.linspace(0, 2 * np.pi, n + 1)
    b = np.linspace(0, np.pi, n // 2 + 2)
    return np.outer(np.cos(a), np.sin(b)), np.outer(np.sin(a), np.sin(b)), np.outer(np.ones_like(a), np.cos(b))


def plot_wall_patch(runs, out, width_d):
    d = runs[0].d
    width = width_d * d
    height = min(min(r.z_max - r.z_min for r in runs), 0.5 * width)
    smax = max(r.w for r in runs)
    norm = Normalize(0.0, smax / d)
    cmap = plt.get_cmap("plasma")
    ncols = 2 if len(runs) > 1 else 1
    nrows = math.ceil(len(runs) / ncols)
    fig = plt.figure(figsize=(6.2 * ncols + 0.8, 4.0 * nrows))
    sx, sy, sz = sphere_mesh(10)
    rows = []
    for k, r in enumerate(runs):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d", computed_zorder=False)
        theta0, idx, u, z = patch_particles(r, width, height)
        s = r.state["s"][idx]
        rad = r.state["radius"][idx]
        # wall: the floor s = 0
        uu, zz = np.meshgrid([-0.5e3 * width, 0.5e3 * width], [0, 1e3 * height])
        ax.plot_surface(uu, zz, np.zeros_like(uu), color="0.6", alpha=0.35, lw=0, shade=False)
        # painter's order: the floor, then the spheres from the farthest to the nearest to the eye
        elev, azim = np.radians(28.0), np.radians(-62.0)
        eye = np.array([np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)])
        order = np.argsort(u * eye[0] + z * eye[1] + s * eye[2], kind="stable")
        for j in order:
            c = cmap(norm(s[j] / d))
            ax.plot_surface(1e3 * (u[j] + rad[j] * sx), 1e3 * (z[j] + rad[j] * sy), 1e3 * (s[j] + rad[j] * sz),
                            color=c, lw=0, shade=True, antialiased=False, rasterized=True)
            rows.append((r.label, int(r.state["id"][idx[j]]), u[j], z[j], s[j], rad[j], s[j] / d, theta0))
        ax.set_xlim(-0.5e3 * width - 1e3 * r.d / 2, 0.5e3 * width + 1e3 * r.d / 2)  # whole spheres at the edges
        ax.set_ylim(-1e3 * r.d / 2, 1e3 * (height + r.d / 2))
        ax.set_zlim(0, 1e3 * (smax + r.d / 2))
        ax.set_box_aspect((width + r.d, height + r.d, smax + r.d / 2), zoom=1.15)
        ax.view_init(elev=28, azim=-62)
        ax.set_xlabel("along the wall, R_c Δθ [mm]", fontsize=8)
        ax.set_ylabel("z [mm]", fontsize=8)
        ax.set_zlabel("distance from the wall [mm]", fontsize=8)
        ax.tick_params(labelsize=8)
        ax.set_title(f"{r.label}, {state_time(r)}: {idx.size} particles, θ0 = {math.degrees(theta0):.0f}°", fontsize=9)
    fig.subplots_adjust(left=0.0, right=0.9, bottom=0.02, top=0.95, wspace=0.0, hspace=0.08)
    cax = fig.add_axes([0.92, 0.2, 0.015, 0.6])
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), cax=cax, label="s / d (distance from the wall)")
    save_figure(fig, out, "wall_patch", 150)
    write_csv(os.path.join(out, "wall_patch.csv"), ["label", "id", "u", "z", "s", "radius", "s_over_d", "theta0"], rows)


# ---- profiles -------------------------------------------------------------------------------------

def plot_profiles(runs, out):
    fig, axes = plt.subplots(1, 3, figsize=(12.5, 3.9), constrained_layout=True)
    rows = []
    for r in runs:
        p = r.profile
        x = p["s_mid_over_d"]
        axes[0].plot(x, p["solid_fraction"], lw=1.4, label=f"{r.label} ({state_time(r)})")
        axes[1].plot(x, p["number_density"] * 1e-9, lw=1.4, label=r.label)
        has = p["count"] > 0
        axes[2].plot(x[has], p["mean_speed"][has], lw=1.4, marker=".", ms=3, label=r.label)
        for k in range(x.size):
            rows.append((r.label, x[k], p["solid_fraction"][k], p["number_density"][k], int(p["count"][k]),
                         p["mean_speed"][k]))
    wall_d = runs[0].w / runs[0].d
    for ax, yl in zip(axes, ("solid fraction", "number density [1/mm³]", "mean |v| of the bin's particles [m/s]")):
        ax.set_xlabel("distance from the wall s / d")
        ax.set_ylabel(yl)
        ax.axvline(wall_d, color="0.5", ls=":", lw=1)
        ax.grid(True, alpha=0.35)
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"dotted: W = {wall_d:.3g} d (near-wall region)", fontsize=8)
    save_figure(fig, out, "profiles", 150)
    write_csv(os.path.join(out, "profiles.csv"),
              ["label", "s_mid_over_d", "solid_fraction", "number_density", "count", "mean_speed"], rows)


# ---- impacts --------------------------------------------------------------------------------------

def plot_impacts(runs, out, speed_bins=25, angle_bin=5.0):
    speeds = [r.impacts["speed"] for r in runs if r.impacts is not None and r.impacts["speed"].size]
    vmax = max((float(s.max()) for s in speeds), default=1.0) or 1.0
    sp_edges = np.linspace(0.0, vmax, speed_bins + 1)
    an_edges = np.linspace(0.0, 90.0, int(round(90.0 / angle_bin)) + 1)
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 3.9), constrained_layout=True)
    rows = []
    for r in runs:
        if r.impacts is None or not r.impacts["speed"].size:
            axes[0].plot([], [], label=f"{r.label} (no impacts to {state_time(r)})")
            continue
        n = r.impacts["speed"].size
        for ax, q, edges in ((axes[0], "speed", sp_edges), (axes[1], "angle_deg", an_edges)):
            counts, _ = np.histogram(r.impacts[q], bins=edges)
            frac = counts / n
            ax.stairs(frac, edges, lw=1.5, label=f"{r.label} ({n} to {state_time(r)})")
            rows += [(r.label, q, edges[k], edges[k + 1], int(counts[k]), frac[k]) for k in range(counts.size)]
    axes[0].set_xlabel("impact speed [m/s]")
    axes[1].set_xlabel("impact angle from the wall plane [deg] (90 = head-on)")
    for ax in axes:
        ax.set_ylabel("share of the run's impacts")
        ax.grid(True, alpha=0.35)
    # the legend beside the panels, off the histograms (a spike can stand anywhere)
    axes[1].legend(*axes[0].get_legend_handles_labels(), fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save_figure(fig, out, "impacts", 150)
    write_csv(os.path.join(out, "impacts.csv"), ["label", "quantity", "bin_lo", "bin_hi", "count", "fraction"], rows)


def main(argv=None):
    global QUIET
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="report folder")
    ap.add_argument("--runs", nargs="+", required=True, metavar="RUN_DIR")
    ap.add_argument("--labels", nargs="+")
    ap.add_argument("--reference-dir", help="run folder whose max K is K_ref (default: the first run)")
    ap.add_argument("--reference-label")
    ap.add_argument("--patch-width", type=float, default=10.0, help="wall patch width in particle diameters (10)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    QUIET = args.quiet
    labels = sio.run_labels(args.runs, args.labels)
    os.makedirs(args.out, exist_ok=True)
    runs = [Run(d, label) for d, label in zip(args.runs, labels)]
    ref_dir = args.reference_dir or args.runs[0]
    ref_label = args.reference_label or sio.run_name(ref_dir)
    k_ref = float(np.max(sio.read_energy(ref_dir)["kinetic_energy"], initial=0.0))
    if not k_ref > 0:
        raise SystemExit(f"error: reference run {ref_dir} has no positive kinetic energy")
    same = [k for k, d in enumerate(args.runs) if os.path.realpath(d) == os.path.realpath(ref_dir)]
    plot_k_star(runs, args.out, k_ref, ref_label, same[0] if same else 0)
    vmax = plot_topview(runs, args.out)
    plot_wall_patch(runs, args.out, args.patch_width)
    plot_profiles(runs, args.out)
    plot_impacts(runs, args.out)
    say(f"compare_plots: {len(runs)} runs, K_ref = {k_ref:.6g} J ({ref_label}), |v| scale 0..{vmax:.4g} m/s; "
        f"wrote k_star, topview, wall_patch, profiles, impacts (.png + .csv) to {args.out}")


if __name__ == "__main__":
    main()

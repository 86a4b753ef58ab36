#!/usr/bin/python3
# slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
# SPDX-License-Identifier: GPL-3.0-or-later
"""The shape of the particle core of a coupled slice run, early in the run (before the first wall
impacts): is it round, or does it take the mesh's outline?

    tools/openfoam/core_shape.py --run OUT [--regime nsp-nsw] [--end-time 0.015] [--one-way-end-time 0.003]
        runs seven copies of cases/coupled/<regime>/slice in OUT/: to --end-time two-way with the
        case's smoothingLength (case), with 0.5 mm (half), 1.5 mm (wider) and 0 (unsmoothed), and with the case's
        smoothingLength with a laminar gas (laminar) and with central differences for the gas's
        momentum advection (central); and one-way (the gas does not feel the particles, so it spins them out sooner: to
        --one-way-end-time, while its particles are still spreading from the core); needs
        build/solver/slagdemFoam ($SLAGDEM_FOAM)
    tools/openfoam/core_shape.py OUT
        reads the three runs: OUT/core_shape.png (top views of the particles at the end),
        OUT/core_shape.csv and the same table on the standard output:
        - the four-fold harmonic of the azimuth of the particles beyond 5 mm, |<exp(4 i theta)>|
          (0 for a round spread, 1 for particles on four lines at 90 degrees);
        - the gas's azimuthal velocity on rings (cells whose centre is within 0.6 mm of r): mean and
          standard deviation over the ring's cells;
        - the smallest gas fraction at the end (coupling.csv; none for one-way, whose gas has alpha = 1).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import foam_fields  # noqa: E402

VARIANTS = [("case", "two-way, the case's smoothingLength"),
            ("half", "two-way, smoothingLength 0.5 mm"),
            ("wider", "two-way, smoothingLength 1.5 mm"),
            ("unsmoothed", "two-way, smoothingLength 0"),
            ("one-way", "one-way (the gas does not feel the particles)"),
            ("laminar", "two-way, laminar gas (no kOmegaSST)"),
            ("central", "two-way, div(alphaPhi,U) Gauss linear")]
# each variant's change of the case: (file, entry, value)
EDITS = {
    "half": [("constant/couplingProperties", "smoothingLength", "0.0005")],
    "wider": [("constant/couplingProperties", "smoothingLength", "0.0015")],
    "unsmoothed": [("constant/couplingProperties", "smoothingLength", "0")],
    "one-way": [("constant/couplingProperties", "coupling", "oneWay")],
    "laminar": [("constant/turbulenceProperties", "simulationType", "laminar")],
    "central": [("system/fvSchemes", "div(alphaPhi,U)", "Gauss linear")],
}
RINGS = [5e-3, 7e-3, 10e-3, 15e-3]


def set_entry(path, key, value):
    lines = open(path).read().split("\n")
    for i, ln in enumerate(lines):
        if ln.split() and ln.split()[0] == key:
            lines[i] = f"{key} {value};"
            break
    else:
        raise SystemExit(f"core_shape: no entry {key} in {path}")
    open(path, "w").write("\n".join(lines))


def run(out, regime, end, end_one_way):
    foam = os.environ.get("SLAGDEM_FOAM", os.path.join(ROOT, "build", "solver", "slagdemFoam"))
    if not os.access(foam, os.X_OK):
        raise SystemExit(f"core_shape: {foam} is not built (tools/build.sh), or set SLAGDEM_FOAM")
    env = dict(os.environ, SLAGDEM_FOAM=foam)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("FOAM_ETC", os.path.join(env["WM_PROJECT_DIR"], "etc"))
    for name, _ in VARIANTS:
        d = os.path.join(out, name)
        if os.path.isfile(os.path.join(d, "dem", "final_state.csv")):
            print(f"core_shape: {d} has run, kept")
            continue
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(os.path.join(ROOT, "cases", "coupled", regime, "slice"), d)
        set_entry(os.path.join(d, "system", "controlDict"), "endTime", f"{end_one_way if name == 'one-way' else end:.12g}")
        for path, key, value in EDITS.get(name, []):
            set_entry(os.path.join(d, path), key, value)
        print(f"core_shape: running {d}", flush=True)
        with open(os.path.join(d, "log.Allrun"), "w") as log:
            if subprocess.run(["./Allrun"], cwd=d, env=env, stdout=log, stderr=subprocess.STDOUT).returncode != 0:
                raise SystemExit(f"core_shape: {d}/Allrun failed (see {d}/log.Allrun)")
        t = latest_time(d)
        subprocess.run(["postProcess", "-func", "writeCellCentres", "-time", t], cwd=d, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)


def latest_time(d):
    times = [x for x in os.listdir(d) if _number(x) and float(x) > 0]
    if not times:
        raise SystemExit(f"core_shape: {d} has no time folder after 0")
    return max(times, key=float)


def _number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def measure(d):
    import numpy as np
    t = latest_time(d)
    C = np.array(foam_fields.read_internal(os.path.join(d, t, "C")))
    U = np.array(foam_fields.read_internal(os.path.join(d, t, "U"), len(C)))
    r = np.hypot(C[:, 0], C[:, 1])
    th = np.arctan2(C[:, 1], C[:, 0])
    ut = -np.sin(th) * U[:, 0] + np.cos(th) * U[:, 1]
    with open(os.path.join(d, "dem", "final_state.csv")) as f:
        rows = list(csv.DictReader(f))
    x = np.array([float(q["x"]) for q in rows])
    y = np.array([float(q["y"]) for q in rows])
    out = {"time_s": float(t)}
    with open(os.path.join(d, "constant", "couplingProperties")) as f:
        out["smoothing_length_m"] = next(float(ln.split()[1].rstrip(";")) for ln in f
                                         if ln.split() and ln.split()[0] == "smoothingLength")
    rp = np.hypot(x, y)
    m = rp > 5e-3
    out["particles_beyond_5mm"] = int(m.sum())
    out["fourfold_harmonic_beyond_5mm"] = float(abs(np.mean(np.exp(4j * np.arctan2(y[m], x[m]))))) if m.any() else math.nan
    for r0 in RINGS:
        ring = np.abs(r - r0) < 0.6e-3
        out[f"u_theta_mean_{r0 * 1e3:g}mm"] = float(ut[ring].mean())
        out[f"u_theta_std_{r0 * 1e3:g}mm"] = float(ut[ring].std())
    with open(os.path.join(d, "coupling.csv")) as f:
        last = list(csv.DictReader(f))[-1]
    out["min_alpha_end"] = float(last["min_alpha"]) if last.get("min_alpha") else math.nan  # (one-way: none)
    return out, x, y


def report(out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = (len(VARIANTS) + 1) // 2
    fig, axes = plt.subplots(2, cols, figsize=(4.2 * cols, 9.2))
    for ax in axes.flat[len(VARIANTS):]:
        ax.set_visible(False)
    table = []
    for ax, (name, title) in zip(axes.flat, VARIANTS):
        d = os.path.join(out, name)
        m, x, y = measure(d)
        table.append((name, m))
        ax.scatter(x * 1e3, y * 1e3, s=0.3, lw=0)
        ax.add_patch(plt.Circle((0, 0), 20, fill=False, color="k", lw=0.8))
        ax.set_aspect("equal")
        ax.set_xlim(-21, 21)
        ax.set_ylim(-21, 21)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_title(f"{title}\nsigma = {m['smoothing_length_m'] * 1e3:g} mm, t = {m['time_s'] * 1e3:g} ms, "
                     f"four-fold harmonic {m['fourfold_harmonic_beyond_5mm']:.2f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "core_shape.png"), dpi=130)
    keys = list(table[0][1])
    with open(os.path.join(out, "core_shape.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["variant"] + keys)
        for name, m in table:
            w.writerow([name] + [f"{m[k]:.6g}" for k in keys])
    print("variant," + ",".join(keys))
    for name, m in table:
        print(name + "," + ",".join(f"{m[k]:.4g}" for k in keys))
    print(f"wrote {os.path.join(out, 'core_shape.png')} and core_shape.csv")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--run", action="store_true", help="run the three cases first")
    ap.add_argument("--regime", default="nsp-nsw", choices=["nsp-nsw", "nsp-sw", "sp-nsw", "sp-sw"])
    ap.add_argument("--end-time", type=float, default=0.015)
    ap.add_argument("--one-way-end-time", type=float, default=0.003)
    a = ap.parse_args(argv)
    if not (a.end_time > 0 and a.one_way_end_time > 0):
        print("core_shape: --end-time and --one-way-end-time need times > 0 in s", file=sys.stderr)
        return 2
    if a.run:
        os.makedirs(a.out, exist_ok=True)
        run(a.out, a.regime, a.end_time, a.one_way_end_time)
    for name, _ in VARIANTS:
        if not os.path.isfile(os.path.join(a.out, name, "dem", "final_state.csv")):
            print(f"core_shape: {a.out}/{name} has not run (use --run)", file=sys.stderr)
            return 2
    report(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

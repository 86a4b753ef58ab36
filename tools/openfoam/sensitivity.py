#!/usr/bin/python3
"""How much the coupled wall layer depends on the coupling's choices, against the seed spread.

On one regime's coupled slice case at one target swirl (make_coupled_cases.py --utheta U), the five
drag laws with two-way coupling and Di Felice with one-way coupling, each with several seeds of the DEM
insertion (particles.insertion.seed), run to --end-time (default 0.09 s = t/t* 450, the slice case's
own end, by which the shipped runs are fully developed: plateau and 100 t* more). The baseline is the shipped choice, Di Felice, two-way. For every variant and metric the
report sets the mean over the seeds against the baseline's: it **moves** the metric when
|Δ| > 2 sqrt(σ_0² + σ_1²) (σ the sample standard deviations over the seeds), the rule of the reading
studies (results/reproduction/report.md).

  tools/openfoam/sensitivity.py run [--regime nsp-nsw] [--utheta 8] [--seeds 1 2 3] [--end-time 0.03]
                                    [--drag-laws ...] [--no-one-way] [-j N]
  tools/openfoam/sensitivity.py report [same selection] [--markdown FILE] [--csv FILE]

run     Points are OUT/<regime>/u<U>/drag=<law>_coupling=<twoWay|oneWay>_seed=<s>/ (default OUT:
        runs/sensitivity), N at a time (default 1). They run, stop, continue and are restored exactly
        as calibrate_swirl.py's points (its run_case): their states are saved in STATE/<regime>/u<U>/
        <point>/ (default results/drag-vs-body-force/sensitivity/state); a finished point's without its
        DEM checkpoint (it is kept, and cannot be continued past its end). After a point finishes,
        `slagdem analyze` of its final state is kept in STATE/../metrics/<regime>/u<U>/<point>.csv
        with the run's smallest gas fraction, so that the report can be made where the run folders
        are not.
report  Per point: the first wall impacts of the whole run (number, speed mean / std, angle mean), K
        over the run's own largest K at t/t* = 100 and at the end, the smallest gas volume fraction of
        the run (coupling.csv), and the layer metrics of the final state; per variant the means over the
        seeds and the verdict against the baseline.

The solver is $SLAGDEM_FOAM, else build/solver/slagdemFoam; slagdem is $SLAGDEM, else build/dem/slagdem.
Errors in the arguments exit with 2.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import calibrate_swirl  # noqa: E402  (run_case, impacts_of, summary, read_csv_any, stop_on_signals)
import make_coupled_cases  # noqa: E402

DRAG_LAWS = ["DiFelice", "SchillerNaumann", "Gidaspow", "KochHill", "Beetstra"]
BASELINE = ("DiFelice", "twoWay")
OUT = os.path.join(ROOT, "runs", "sensitivity")
STATE = os.path.join(ROOT, "results", "drag-vs-body-force", "sensitivity", "state")
# the layer metrics of the final state (group.metric of `slagdem analyze`'s metrics.csv)
LAYER = ["layer.thickness_h90", "layer.layers_h90", "layer.peak_solid_fraction", "layer.first_layer_void_fraction",
         "layer.wall_coverage", "layer.azimuthal_cv", "regions.share_touching_wall", "contacts.coordination",
         "clusters.largest_cluster"]
METRICS = ["impacts", "speed_mean", "speed_std", "angle_mean", "k_over_max_at_100", "k_over_max_end",
           "min_alpha"] + LAYER


def fail(msg):
    print(f"sensitivity: {msg}", file=sys.stderr)
    sys.exit(2)


def point_name(law, coupling, seed):
    return f"drag={law}_coupling={coupling}_seed={seed}"


def variants(args):
    v = [(law, "twoWay") for law in args.drag_laws]
    if not args.no_one_way:
        v.append(("DiFelice", "oneWay"))
    if BASELINE not in v:
        v.insert(0, BASELINE)
    return v


def points(args):
    return [(law, cpl, s) for law, cpl in variants(args) for s in args.seeds]


def where(args, name):
    sub = os.path.join(args.regime, calibrate_swirl.label(args.utheta))
    return (os.path.join(args.out, sub, name), os.path.join(args.state, sub, name),
            os.path.join(os.path.dirname(args.state), "metrics", sub, name + ".csv"))


def make_case(case, regime, utheta, law, coupling, seed):
    """The regime's coupled slice case at this swirl, with this drag law, coupling and insertion seed."""
    make_coupled_cases.write(case, regime, "slice", utheta)
    path = os.path.join(case, "constant", "couplingProperties")
    with open(path) as f:
        text = f.read()
    text, n1 = re.subn(r"^(dragLaw\s+)\S+;", rf"\g<1>{law};", text, count=1, flags=re.M)
    text, n2 = re.subn(r"^(coupling\s+)\S+;", rf"\g<1>{coupling};", text, count=1, flags=re.M)
    with open(path, "w") as f:
        f.write(text)
    path = os.path.join(case, "dem.yaml")
    with open(path) as f:
        text = f.read()
    text, n3 = re.subn(r"^(    seed: )\d+", rf"\g<1>{seed}", text, count=1, flags=re.M)
    with open(path, "w") as f:
        f.write(text)
    return None if (n1, n2, n3) == (1, 1, 1) else "the case's dragLaw, coupling or insertion seed was not found"


def slagdem():
    s = os.path.abspath(os.environ.get("SLAGDEM") or os.path.join(ROOT, "build", "dem", "slagdem"))
    if not os.access(s, os.X_OK):
        fail(f"no slagdem at {s} (build it with tools/build.sh, or set SLAGDEM)")
    return s


def min_alpha(rows):
    """The smallest gas volume fraction of coupling.csv's rows (one-way: no α, the column empty)."""
    alphas = [float(r["min_alpha"]) for r in rows or [] if r.get("min_alpha")]
    return min(alphas) if alphas else math.nan


def keep_analysis(case, kept, exe):
    """`slagdem analyze` of the finished point's final state, kept beside the results with the run's
    smallest gas fraction (a finished point's state keeps no coupling.csv)."""
    dem = os.path.join(case, "dem")
    out = os.path.join(case, "analysis")
    p = subprocess.run([exe, "analyze", dem, "--out", out, "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        return f"slagdem analyze {dem} failed: {p.stderr.strip()[-500:]}"
    os.makedirs(os.path.dirname(kept), exist_ok=True)
    with open(os.path.join(out, "metrics.csv")) as f:
        text = f.read()
    a = min_alpha(calibrate_swirl.read_csv_any(os.path.join(case, "coupling.csv")))
    if not text.endswith("\n"):
        text += "\n"
    text += f"coupling,min_alpha,{a!r},,real,smallest gas volume fraction of the run (coupling.csv; nan: one-way)\n"
    with open(kept, "w") as f:
        f.write(text)
    return None


def cmd_run(args):
    args.solver = calibrate_swirl.solver()
    exe = slagdem()
    args.until_plateau = False
    args.lean = True  # (a finished point's state: its outputs and last gas fields, no checkpoint)
    if args.end_time <= 0:
        fail(f"--end-time must be > 0 s, got {args.end_time:g}")

    calibrate_swirl.stop_on_signals()

    def one(pt):
        if calibrate_swirl.stopping:
            return None
        law, cpl, seed = pt
        name = point_name(law, cpl, seed)
        case, state, kept = where(args, name)
        err = calibrate_swirl.run_case(name, case, state,
                                       lambda: make_case(case, args.regime, args.utheta, law, cpl, seed),
                                       args, prog="sensitivity")
        if err or calibrate_swirl.stopping:
            return err
        final = os.path.join(case, "dem", "final_state.csv")
        if not calibrate_swirl.whole_run(case):
            return None  # (ended early by SLAGDEM_MAX_STEPS)
        if os.path.isfile(final) and (not os.path.isfile(kept) or os.path.getmtime(kept) < os.path.getmtime(final)):
            return keep_analysis(case, kept, exe)
        # (a point restored from its state has no final state: its kept analysis stands)
        return None if os.path.isfile(kept) else f"{name}: no final state to analyze and no kept analysis {kept}"

    errors = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        for e in ex.map(one, points(args)):
            if e:
                errors.append(e)
    for e in errors:
        print(f"sensitivity: {e}", file=sys.stderr)
    return 1 if errors else 0


def ended_at(case, state, end):
    """The point (its run folder, or where it is not here its saved state) ran to END."""
    if os.path.isfile(os.path.join(case, "system", "controlDict")):
        return calibrate_swirl.same_time(calibrate_swirl.end_time(case), end)
    try:
        with open(os.path.join(state, "status.json")) as f:
            return calibrate_swirl.same_time(float(json.load(f)["end_time"]), end)
    except (OSError, ValueError, KeyError):
        return False


def point_metrics(args, name):
    """The metrics of one point from its run folder or, where it is not here, its state; None if not run."""
    case, state, kept = where(args, name)
    got = calibrate_swirl.impacts_of(case, state)
    if got is None:
        return None
    t, speed, angle, whole = got
    whole = whole and ended_at(case, state, args.end_time)  # (a point run to another end is not this one)
    s = calibrate_swirl.summary(t, speed, angle)
    m = {"whole_run": whole, "impacts": s["impacts"], "speed_mean": s["speed_mean"], "speed_std": s["speed_std"],
         "angle_mean": s["angle_mean"]}
    energy = calibrate_swirl.read_csv_any(os.path.join(case, "dem", "energy.csv"), os.path.join(state, "dem", "energy.csv"))
    if energy:
        tt = [float(r["t_over_tstar"]) for r in energy]
        k = [float(r["kinetic_energy"]) for r in energy]
        kmax = max(k)
        m["k_over_max_end"] = k[-1] / kmax if kmax > 0 else math.nan
        at = min(range(len(tt)), key=lambda i: abs(tt[i] - 100.0))
        m["k_over_max_at_100"] = k[at] / kmax if kmax > 0 and abs(tt[at] - 100.0) < 1.0 else math.nan
        m["t_over_tstar_end"] = tt[-1]
    metrics = calibrate_swirl.read_csv_any(kept) if os.path.isfile(kept) else None
    if metrics is None:  # (no analysis kept yet: the run folder's own)
        metrics = calibrate_swirl.read_csv_any(os.path.join(case, "analysis", "metrics.csv"))
    for r in metrics or []:
        key = f"{r['group']}.{r['metric']}"
        if key in LAYER:
            m[key] = float(r["value"])
        elif key == "coupling.min_alpha":  # (written with the kept analysis)
            m["min_alpha"] = float(r["value"])
    if not finite(m.get("min_alpha", math.nan)):
        m["min_alpha"] = min_alpha(calibrate_swirl.read_csv_any(os.path.join(case, "coupling.csv"), os.path.join(state, "coupling.csv")))
    return m


def stats(values):
    v = [x for x in values if finite(x)]
    if not v:
        return math.nan, math.nan, 0
    return statistics.fmean(v), statistics.stdev(v) if len(v) > 1 else math.nan, len(v)


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def compare(base, other):
    """(Δ of the means, "moves" / "within" / "no spread yet") of two (mean, sample std, n): moves when
    |Δ| > 2 sqrt(σ_0² + σ_1²), both with n >= 2."""
    if base[2] < 2 or other[2] < 2:
        return math.nan, "no spread yet"
    d = other[0] - base[0]
    return d, "moves" if abs(d) > 2 * math.hypot(base[1], other[1]) else "within"


def g(x, d=4):
    return f"{x:.{d}g}" if finite(x) else "—"


def cmd_report(args):
    per = {}
    for law, cpl, seed in points(args):
        m = point_metrics(args, point_name(law, cpl, seed))
        if m is not None and m["whole_run"]:
            per.setdefault((law, cpl), []).append((seed, m))
    base = per.get(BASELINE, [])
    rows = []
    lines = [f"# Coupling sensitivity: {args.regime.upper()}, ⟨u_θ⟩ = {args.utheta:g} m/s", "",
             f"The coupled slice case of {args.regime.upper()} to t = {args.end_time:g} s, seeds "
             f"{', '.join(str(s) for s in args.seeds)} of the DEM insertion, per drag law (two-way) and with one-way "
             "coupling (Di Felice). Each cell: mean ± sample std over the finished seeds (n); a variant **moves** a "
             "metric when |Δ| > 2 sqrt(σ₀² + σ₁²) against the baseline (Di Felice, two-way). Impacts: first wall "
             "impacts of the whole run; K/K_max: K over the run's own largest K; min α: the smallest gas volume "
             "fraction of the run; layer metrics: `slagdem analyze` of the final state. Regenerate: "
             "`/usr/bin/python3 tools/openfoam/sensitivity.py report`.", ""]
    vs = [v for v in variants(args) if v in per]
    if not vs:
        lines.append("No finished point yet (`tools/openfoam/sensitivity.py run`).")
    else:
        lines.append("| metric | " + " | ".join(f"{law}, {cpl}" + (" (baseline)" if (law, cpl) == BASELINE else "")
                                             for law, cpl in vs) + " |")
        lines.append("|---|" + "---|" * len(vs))
        moved = {v: [] for v in vs}
        for key in METRICS:
            b = stats([m.get(key, math.nan) for _, m in base])
            cells = []
            for v in vs:
                s = stats([m.get(key, math.nan) for _, m in per[v]])
                cell = f"{g(s[0])} ± {g(s[1], 2)} (n = {s[2]})"
                verdict = ""
                if v != BASELINE:
                    d, verdict = compare(b, s)
                    if finite(d):
                        cell += f"; Δ = {g(d, 3)}, " + ("**moves it**" if verdict == "moves" else "within the spread")
                    if verdict == "moves":
                        moved[v].append(key)
                cells.append(cell)
                rows.append({"regime": args.regime, "utheta": args.utheta, "drag_law": v[0], "coupling": v[1],
                             "metric": key, "mean": s[0], "std": s[1], "n": s[2],
                             "seeds": " ".join(str(seed) for seed, _ in per[v]), "verdict": verdict})
            lines.append(f"| {key} | " + " | ".join(cells) + " |")
        lines.append("")
        for v in vs:
            if v != BASELINE:
                lines.append(f"- {v[0]}, {v[1]}: moves " + (", ".join(f"`{k}`" for k in moved[v]) or "nothing")
                             + " beyond the seed spread.")
        lines.append("")
    missing = [point_name(*p) for p in points(args) if not any(seed == p[2] for seed, _ in per.get(p[:2], []))]
    if missing:
        lines.append("Not finished: " + ", ".join(f"`{n}`" for n in missing) + ".")
        lines.append("")
    calibrate_swirl.write_report("\n".join(lines), rows, args.markdown, args.csv)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("run", "report"):
        p = sub.add_parser(name)
        p.add_argument("--regime", choices=make_coupled_cases.REGIMES, default="nsp-nsw")
        p.add_argument("--utheta", type=float, default=8.0, help="target <u_theta> [m/s]")
        p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
        p.add_argument("--drag-laws", nargs="+", choices=DRAG_LAWS, default=DRAG_LAWS)
        p.add_argument("--no-one-way", action="store_true", help="leave out Di Felice with one-way coupling")
        p.add_argument("--end-time", type=float, default=0.09, help="[s] (default: the slice's own end)")
        p.add_argument("--out", default=OUT)
        p.add_argument("--state", default=STATE)
        if name == "run":
            p.add_argument("-j", "--jobs", type=int, default=1)
        else:
            p.add_argument("--markdown")
            p.add_argument("--csv")
    a = ap.parse_args(argv)
    if not a.utheta > 0:
        fail(f"--utheta must be > 0 m/s, got {a.utheta:g}")
    if any(s < 1 for s in a.seeds) or len(set(a.seeds)) != len(a.seeds):
        fail(f"--seeds must be distinct integers >= 1, got {' '.join(map(str, a.seeds))}")
    if a.cmd == "run" and a.jobs < 1:
        fail(f"-j must be >= 1, got {a.jobs}")
    return cmd_run(a) if a.cmd == "run" else cmd_report(a)


if __name__ == "__main__":
    sys.exit(main())

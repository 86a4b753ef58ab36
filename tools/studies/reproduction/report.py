#!/usr/bin/python3
"""The reproduction report of the LIGGGHTS body-force study (char/ash particles thrown by a swirl body
force against the slag-covered wall of a gasifier), written from the `slagdem sweep` folders of the
reproduction.

  /usr/bin/python3 tools/studies/reproduction/report.py [--runs DIR] [--results DIR] [--slagdem PATH]
                                                        [--no-analyze]

Inputs (every one optional; the report says what is missing):
  DIR_RUNS/<study>/            a sweep folder of `slagdem sweep` (default runs/reproduction/<study>):
      sweep.csv, sweep.json    written when the sweep ends (see dem/slagdem/sweep/sweep.cpp)
      sweep.yaml               the sweep file as it was run
      points/<point>/          energy.csv, case.resolved.yaml, summary.json, wall_impacts.csv,
                               particles/*.vtp (frames every 10 t*), analysis/metrics.csv
  DIR_RESULTS/<study>/         committed copies of sweep.csv and sweep.json (used when the sweep
                               folder is absent)
  tools/studies/reproduction/<study>.yaml   the sweep files (axes, reference, t*) when sweep.json is absent
Studies: seed_spread (the baseline and the seed-to-seed spread), tangential_ratio, insertion, wall_rolling, cohesion, rolling,
time_step (readings), fully_developed (the long runs).

A point is finished when its summary.json exists, is not older than its energy.csv, and the run reached
the end its case.resolved.yaml asks for (or, without a point folder, when sweep.csv says "finished").
The energy metrics of a point with a folder are computed here from its energy.csv, exactly as `slagdem
sweep` computes them: the first maximum is the first sample (K > 0) that is the largest of every sample
within +-1 t* (a window reaching past the end of the series does not count); K* = K / K_ref, K_ref the
largest K of the reference point (the sweep's `reference`, normally NSP-NSW of the same seed and reading),
K*_trans = K_trans / max K_trans of that point; K* at t by linear interpolation. The analysis metrics
(group.key) come from <point>/analysis/metrics.csv, or sweep.csv, or `slagdem analyze` of the final state
into a temporary folder. For seed_spread, each finished point is also analysed at t/t* = 100:
`slagdem analyze <point> --tstar 100 --out <point>/analysis_t100 --quiet` (skipped when that
metrics.csv is newer than energy.csv, or with --no-analyze).

Outputs in DIR_RESULTS (default results/reproduction):
  report.md                 statements of the study with slagdem's numbers and computed verdicts,
                            the readings, the rotational-energy note, the runtimes, the verdict rules
  statements.csv            statement,sub_claim,regime_or_pair,quantity,mean,std,n,verdict
  seed_spread_summary.csv   regime,state,metric,mean,std,n,min,max (over seeds)
Exit status 0, or 2 on bad options.
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import numpy as np

try:
    import yaml  # Debian python3-yaml: only to read the sweep files when sweep.json is absent
except ImportError:  # pragma: no cover
    yaml = None

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
NAN = float("nan")

STUDIES = ["seed_spread", "tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "rolling",
           "time_step", "sticky_dt", "fully_developed", "full_height"]
# the full-height study's cases and the slice regime each is set against
FULL_CASES = {"nsp-nsw-full": "NSP–NSW", "sp-sw-full": "SP–SW"}
FULL_METRICS = [
    ("first_max_t_over_tstar", "t/t* of the first maximum of K", "final"),
    ("k_star_at_36", "K* at t/t* = 36", "final"),
    ("k_star_at_48", "K* at t/t* = 48", "final"),
    ("k_star_at_60", "K* at t/t* = 60", "final"),
    ("k_star_at_80", "K* at t/t* = 80", "final"),
    ("k_star_at_100", "K* at t/t* = 100", "final"),
    ("k_star_at_150", "K* at t/t* = 150", "final"),
    ("layer.layers_h90", "layers (h90) at t/t* = 100", "t100"),
    ("layer.peak_solid_fraction", "peak solid fraction at t/t* = 100", "t100"),
    ("layer.first_layer_void_fraction", "void fraction of the first layer at t/t* = 100", "t100"),
    ("regions.share_body_force_region", "share in the body-force region at t/t* = 100", "t100"),
    ("clusters.largest_cluster", "largest cluster (particles) at t/t* = 100", "t100"),
    ("layer.layers_h90", "layers (h90) at t/t* = 150", "final"),
    ("regions.share_body_force_region", "share in the body-force region at t/t* = 150", "final"),
]
REGIME_OF_CASE = {"nsp-nsw-slice": "NSP–NSW", "nsp-sw-slice": "NSP–SW", "sp-nsw-slice": "SP–NSW",
                  "sp-sw-slice": "SP–SW"}
REGIMES = ["NSP–NSW", "NSP–SW", "SP–NSW", "SP–SW"]
SEED_KEY = "particles.insertion.seed"
# the readings: study -> (axis name, the shipped value, what the axis is)
READINGS = {
    "tangential_ratio": ("a", "2.29", "tangential ratio a of the swirl body force (times in the study's "
                         "t* = 2e-4 s for every a; K_ref: NSP–NSW of the same a and seed)"),
    "insertion": ("R_ins", "0.005", "insertion radius R_ins in m: 5 mm as shipped, 8.66 mm (the printed formula "
                  "as printed), 6 mm (puts one particle from the insertion edge on the wall at 36 t*: chosen to "
                  "match statement 1, evidence only for the others); K_ref: NSP–NSW of the same R_ins and seed"),
    "packing": ("start", "random_cylinder", "the start: random insertion (shipped) against `lattice`, an ordered "
                "start at the same density in the same cylinder; K_ref: NSP–NSW of the same start and seed"),
    "wall_rolling": ("mu_r_pw", "0.3", "rolling friction of the non-sticky wall: μ_r = 0.3 (the study's deck, "
                     "shipped) against 0 (a LIGGGHTS wall fix that names no rolling model); K_ref: NSP–NSW of the "
                     "same μ_r and seed"),
    "cohesion": ("cohesion", "sjkr", "cohesion area: `sjkr` (A = π a², the contact circle) against "
                 "`paper_eq9` (the printed eq. 9)"),
    "rolling": ("rolling", "cdt_noreverse", "rolling model on the sticky walls (particle–wall μ_r = 5e3): "
                "`cdt` against the shipped `cdt_noreverse`"),
    "time_step": ("dt", "1e-8", "time step Δt in s (energy rows every 1e-5 s at every Δt)"),
}
READING_METRICS = [
    ("first_max_t_over_tstar", "t/t* of the first maximum of K"),
    ("first_max_k_star", "K* of the first maximum"),
    ("k_max_t_over_tstar", "t/t* of the overall maximum of K"),
    ("k_star_at_48", "K* at t/t* = 48"),
    ("k_star_at_100", "K* at t/t* = 100"),
    ("k_star_at_150", "K* at t/t* = 150"),
    ("layer.thickness_h90", "h90 layer thickness at the end (t/t* = 150), d"),
    ("regions.share_body_force_region", "share in the body-force region at the end (t/t* = 150)"),
]
SUMMARY_METRICS = [
    "first_max_t_over_tstar", "first_max_k", "first_max_k_star", "k_max", "k_max_t_over_tstar", "k_star_max",
    "plateau_k_star", "t_over_tstar_end", "first_impact_t_over_tstar", "pre_impact_max_rel_diff",
    "layer.thickness_h90", "layer.layers_h90", "layer.layers_connected", "layer.peak_solid_fraction",
    "layer.first_layer_void_fraction", "layer.wall_coverage", "regions.share_body_force_region",
    "clusters.largest_cluster", "contacts.coordination", "equilibrium.plateau_reached",
    "equilibrium.plateau_t_over_tstar", "equilibrium.plateau_mean", "impacts.impacts",
    "impacts.impact_speed_mean", "impacts.first_impact_t_over_tstar",
]
ANALYSIS_T100_METRICS = [m for m in SUMMARY_METRICS if "." in m]

# the verdict rules' constants
STUDY_T_FIRST_MAX, TOL_FIRST_MAX = 36.0, 1.0     # statement 1: "about t/t* = 36", read as +-1 t*
STUDY_T_K_MAX, TOL_K_MAX = 48.0, 2.0             # statement 2: "about t/t* = 48", read as +-2 t*
IDENTICAL_TOL = 1e-3                             # statement 1: the four regimes are one run before the impacts
LAYERS_SP_NSW = (2.0, 3.0)                       # statement 3b: "only 2-3 layers"
LAYERS_READING = 0.5                             # whole layers counted on a figure: a count of 3 is 2.5-3.5
EQ_STICKY_WALL_BY = 200.0                        # statement 4a: the sticky walls settle by t/t* = 200
NOT_EQ_AT = 100.0                                # statement 4a: NSP-NSW and SP-NSW still changing at 100
SETTLE_END = 2000.0                              # statement 4a: SP-NSW not settled at t/t* = 2000
SINGLE_LAYER_MAX = 1.5                           # statement 4c: a single adhered layer
LAST_WINDOW = 50.0                               # statement 4b without a plateau: mean K* of the last 50 t*
CONFIRM_PLATEAU = 100.0                          # a plateau is established once it has held 100 t* (until_plateau)


def warn(msg):
    print(f"report.py: {msg}", file=sys.stderr)


def fnum(s):
    """A float from a CSV cell or JSON value ('' / None / unparsable: NaN)."""
    if s is None:
        return NAN
    if isinstance(s, (int, float)):
        return float(s)
    try:
        return float(str(s).strip())
    except ValueError:
        return NAN


def finite(x):
    return x is not None and isinstance(x, (int, float, np.floating)) and math.isfinite(x)


def same_label(a, b):
    """Axis labels are equal as numbers when both are numbers (1e-8 = 1.0e-8), else as text."""
    fa, fb = fnum(a), fnum(b)
    if finite(fa) and finite(fb):
        return abs(fa - fb) <= 1e-9 * max(abs(fa), abs(fb), 1e-300)
    return str(a) == str(b)


def g(x, digits=4):
    """A number for the report: digits significant digits, '—' when missing."""
    if not finite(x):
        return "—"
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.{max(digits - 1, 1)}e}"
    return f"{x:.{digits}g}"


def mtime(path):
    try:
        return os.path.getmtime(path)
    except OSError:
        return NAN


def relpath(p):
    try:
        r = os.path.relpath(p, ROOT)
        return p if r.startswith("..") else r
    except ValueError:
        return p


# ------------------------------------------------------------------------------------------ statistics

class Stat:
    """Mean and sample standard deviation over seeds (std NaN for fewer than two values)."""

    def __init__(self, values, seeds=None):
        pairs = [(v, s) for v, s in zip(values, seeds or [None] * len(values)) if finite(v)]
        self.values = [float(v) for v, _ in pairs]
        self.seeds = [s for _, s in pairs]
        self.n = len(self.values)
        self.mean = statistics.fmean(self.values) if self.n else NAN
        self.std = statistics.stdev(self.values) if self.n >= 2 else NAN
        self.min = min(self.values) if self.n else NAN
        self.max = max(self.values) if self.n else NAN

    def text(self, digits=4):
        if self.n == 0:
            return "—"
        if self.n == 1:
            return f"{g(self.mean, digits)} (n = 1)"
        return f"{g(self.mean, digits)} ± {g(self.std, 2)} (n = {self.n})"


# ------------------------------------------------------------------------------------------ readers

def read_csv_dicts(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], []
    header = [h.strip() for h in rows[0]]
    out = []
    for r in rows[1:]:
        if len(r) != len(header) or not any(c.strip() for c in r):
            continue
        out.append({h: c.strip() for h, c in zip(header, r)})
    return header, out


def read_energy(path, t_star=None):
    """energy.csv by header name; rows with a wrong field count (a line being written) are skipped.
    With t_star the t/t* column is time / t_star (one time unit for every point of a sweep)."""
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    if not lines:
        return None
    header = [h.strip() for h in lines[0].split(",")]
    rows = []
    for ln in lines[1:]:
        parts = ln.split(",")
        if len(parts) != len(header):
            continue
        try:
            rows.append([float(x) for x in parts])
        except ValueError:
            continue
    if not rows or "kinetic_energy" not in header or "t_over_tstar" not in header:
        return None
    a = np.array(rows)
    col = {h: a[:, j] for j, h in enumerate(header)}
    e = {"step": col.get("step"), "time": col.get("time"), "t": col["t_over_tstar"].copy(), "k": col["kinetic_energy"],
         "k_trans": col.get("kinetic_energy_translational")}
    if t_star and finite(t_star) and t_star > 0 and e["time"] is not None:
        e["t"] = e["time"] / t_star
    return e


def read_metrics_csv(path):
    """metrics.csv of `slagdem analyze`: group,metric,value,... -> {group.metric: float}."""
    try:
        header, rows = read_csv_dicts(path)
    except OSError:
        return None
    if not header:
        return None
    kcol = "metric" if "metric" in header else ("key" if "key" in header else header[1])
    vcol = "value" if "value" in header else header[2]
    gcol = "group" if "group" in header else header[0]
    return {f"{r[gcol]}.{r[kcol]}": fnum(r[vcol]) for r in rows}


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def resolved_case(path):
    """The few keys of case.resolved.yaml used here (it is written in one flow map per line)."""
    out = {}
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return out
    m = re.search(r"^name:\s*\"?([^\"\n]+)\"?", text, re.M)
    if m:
        out["name"] = m.group(1).strip()
    m = re.search(r"insertion:\s*\{[^}]*\bseed:\s*(\d+)", text)
    if m:
        out["seed"] = m.group(1)
    m = re.search(r"^time:\s*\{([^}]*)\}", text, re.M)
    if m:
        for k in ("dt", "end_tstar", "end_time", "steps"):
            mm = re.search(rf"\b{k}:\s*([0-9.eE+-]+)", m.group(1))
            if mm:
                out[k] = fnum(mm.group(1))
    return out


def first_wall_impact_time(path):
    """Earliest time (s) in wall_impacts.csv, NaN without one."""
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
            if "time" not in header:
                return NAN
            j = header.index("time")
            best = NAN
            for ln in f:
                p = ln.split(",")
                if len(p) != len(header):
                    continue
                v = fnum(p[j])
                if finite(v) and not (best <= v):
                    best = v
            return best
    except OSError:
        return NAN


# ------------------------------------------------------------------------------------------ energy metrics

def energy_metrics(e, at, half_window=1.0):
    """The energy columns of sweep.csv in absolute units (J): as dem/slagdem/sweep/sweep.cpp."""
    m = {"t_over_tstar_end": NAN, "k_max": NAN, "k_max_t_over_tstar": NAN, "first_max_k": NAN,
         "first_max_t_over_tstar": NAN, "k_at": {}, "k_trans_at": {}}
    if e is None or len(e["k"]) == 0:
        return m
    t, k = e["t"], e["k"]
    n = len(k)
    m["t_over_tstar_end"] = float(t[-1])
    imax = int(np.argmax(k))
    m["k_max"] = float(k[imax])
    m["k_max_t_over_tstar"] = float(t[imax])
    lo = hi = 0
    for i in range(n):
        while t[lo] < t[i] - half_window:
            lo += 1
        if hi < i:
            hi = i
        while hi + 1 < n and t[hi + 1] <= t[i] + half_window:
            hi += 1
        if t[-1] < t[i] + half_window:
            break
        if k[i] <= 0.0:
            continue
        if k[i] >= k[lo:hi + 1].max():
            m["first_max_k"] = float(k[i])
            m["first_max_t_over_tstar"] = float(t[i])
            break

    def interp(y, x):
        if y is None or len(y) != len(t) or x < t[0] or x > t[-1] + 1e-4:
            return NAN
        if x >= t[-1]:
            return float(y[-1])
        j = int(np.searchsorted(t, x, side="left"))
        if t[j] == x or j == 0:
            return float(y[j])
        w = (x - t[j - 1]) / (t[j] - t[j - 1])
        return float(y[j - 1] + w * (y[j] - y[j - 1]))

    for x in at:
        m["k_at"][x] = interp(k, x)
        m["k_trans_at"][x] = interp(e["k_trans"], x)
    return m


def label_t(x):
    return f"{x:g}"


# ------------------------------------------------------------------------------------------ studies

class Point:
    def __init__(self, name):
        self.name = name
        self.values = {}
        self.case = ""
        self.regime = ""
        self.seed = ""
        self.dir = None
        self.row = None            # the sweep.csv row (strings) when there is one
        self.finished = False
        self.state = "not run"     # finished / running or stopped / not run
        self.summary = None
        self.case_yaml = {}
        self._energy = "unread"
        self.t_star_override = None
        self.m = {}                # every metric: energy metrics (absolute and K*) and analysis metrics
        self.m100 = {}             # seed_spread: the analysis at t/t* = 100
        self.m100_note = ""
        self.first_impact = NAN    # t/t*

    def energy(self):
        if self._energy == "unread":
            self._energy = read_energy(os.path.join(self.dir, "energy.csv"), self.t_star_override) if self.dir else None
        return self._energy


class Study:
    def __init__(self, name):
        self.name = name
        self.folder = None          # where its data were read
        self.kind = "absent"        # runs / results / absent
        self.spec = None
        self.points = []
        self.notes = []
        self.sweep_csv = None
        self.total = 0


def spec_from_json(j):
    axes = [{"name": a.get("name"), "key": a.get("key"), "labels": [str(v) for v in a.get("values", [])],
             "replicate": bool(a.get("replicate"))} for a in j.get("axes", [])]
    names = [p.get("name") for p in j.get("points", [])]
    values = {p.get("name"): {k: str(v) for k, v in (p.get("values") or {}).items()} for p in j.get("points", [])}
    return {"name": j.get("name"), "t_star": fnum(j.get("t_star")), "axes": axes,
            "reference": {k: str(v) for k, v in (j.get("reference") or {}).items()},
            "k_star_at": [fnum(x) for x in j.get("k_star_at", [])], "point_names": names, "point_values": values}


def spec_from_yaml(path):
    """The axes, zip groups, reference and t* of a sweep file, with the value labels as written (the
    folder names use the scalars' own text); the case axis is labelled by each case file's name."""
    if yaml is None:
        return None
    try:
        with open(path) as f:
            root = yaml.compose(f.read())
    except (OSError, yaml.YAMLError):
        return None
    if root is None or not isinstance(root, yaml.MappingNode):
        return None
    top = {k.value: v for k, v in root.value}

    def scalar(n):
        return n.value if isinstance(n, yaml.ScalarNode) else None

    def seq(n):
        return n.value if isinstance(n, yaml.SequenceNode) else []

    def mapping(n):
        return {k.value: v for k, v in n.value} if isinstance(n, yaml.MappingNode) else {}

    base_dir = os.path.dirname(os.path.abspath(path))
    axes = []
    for an in seq(top.get("axes")):
        a = mapping(an)
        key = scalar(a.get("key")) or ""
        labels_n = seq(a.get("labels"))
        vals = [scalar(v) or "" for v in seq(a.get("values"))]
        if labels_n:
            labels = [scalar(v) or "" for v in labels_n]
        elif key == "case":
            labels = []
            for v in vals:
                cname = os.path.splitext(os.path.basename(v))[0]
                try:
                    with open(os.path.join(base_dir, v)) as f:
                        mm = re.search(r"^name:\s*\"?([^\"\s#]+)", f.read(), re.M)
                    if mm:
                        cname = mm.group(1)
                except OSError:
                    pass
                labels.append(cname)
        else:
            labels = vals
        name = scalar(a.get("name")) or ("case" if key == "case" else key.split(".")[-1])
        rep = scalar(a.get("replicate"))
        replicate = (key == SEED_KEY) if rep is None else rep.lower() in ("true", "yes", "1")
        axes.append({"name": name, "key": key, "labels": labels, "replicate": replicate})
    zips = [[scalar(x) for x in seq(z)] for z in seq(top.get("zip"))]
    ref = {k: scalar(v) for k, v in mapping(top.get("reference")).items()}
    t_star = fnum(scalar(top.get("t_star"))) if top.get("t_star") is not None else NAN
    k_star_at = [fnum(scalar(x)) for x in seq(top.get("k_star_at"))]
    # the points, in the order `slagdem sweep` expands them (zip groups move together, the last unit fastest)
    idx = {a["name"]: i for i, a in enumerate(axes)}
    units, used = [], set()
    for i, a in enumerate(axes):
        if i in used:
            continue
        u = [i]
        for z in zips:
            if a["name"] in z:
                u = [idx[x] for x in z if x in idx]
        used.update(u)
        units.append(u)
    names, values = [], {}
    if axes and all(axes[i]["labels"] for u in units for i in u):
        sizes = [len(axes[u[0]]["labels"]) for u in units]
        for combo in np.ndindex(*sizes):
            sel = {}
            for u, c in zip(units, combo):
                for i in u:
                    sel[i] = c
            parts, vals = [], {}
            for i, a in enumerate(axes):
                lab = a["labels"][sel[i]]
                vals[a["name"]] = lab
                parts.append(lab if a["key"] == "case" else f"{a['name']}={lab}")
            nm = "_".join(parts)
            names.append(nm)
            values[nm] = vals
    up = mapping(top.get("until_plateau"))
    until = (fnum(scalar(up.get("after_tstar"))) if up.get("after_tstar") is not None else 0.0,
             fnum(scalar(up.get("max_tstar"))) if up.get("max_tstar") is not None else math.inf) if up else None
    return {"name": scalar(top.get("name")), "t_star": t_star, "axes": axes, "reference": ref,
            "k_star_at": k_star_at, "point_names": names, "point_values": values, "until_plateau": until}


def parse_point_name(name, axes):
    """Axis labels from a point folder name when the sweep's points are not known."""
    vals = {}
    if axes:
        names = sorted((a["name"] for a in axes if a["key"] != "case"), key=len, reverse=True)
        pat = "|".join(re.escape(n) for n in names)
        pieces = re.split(rf"(?:^|_)(?=(?:{pat})=)", name) if pat else [name]
        for piece in pieces:
            if not piece:
                continue
            m = re.match(rf"^({pat})=(.*)$", piece) if pat else None
            if m:
                lab = m.group(2)
                # a case label may follow the value: "seed=1_nsp-nsw-slice"
                mm = re.match(r"^(.*?)_((?:nsp|sp)-(?:nsw|sw)[\w.+-]*)$", lab)
                if mm:
                    lab, vals["case"] = mm.group(1), mm.group(2)
                vals[m.group(1)] = lab
            else:
                vals["case"] = piece.strip("_")
        return vals
    for piece in re.split(r"_(?=[A-Za-z][A-Za-z0-9.+-]*=)", name):
        if "=" in piece:
            k, v = piece.split("=", 1)
            vals[k] = v
        else:
            vals["case"] = piece
    return vals


def point_is_finished(p):
    """summary.json exists, is not older than energy.csv, energy.csv reaches the summary's time, and the
    run reached the end its case asks for."""
    if not p.dir or p.summary is None:
        return False, "running or stopped (no summary.json)" if p.dir and os.path.exists(
            os.path.join(p.dir, "energy.csv")) else "not run"
    en = os.path.join(p.dir, "energy.csv")
    if mtime(os.path.join(p.dir, "summary.json")) + 2.0 < mtime(en):
        return False, "running (energy.csv newer than summary.json)"
    e = p.energy()
    if e is None or e["time"] is None:
        return False, "no readable energy.csv"
    t_sum = fnum(p.summary.get("time"))
    if finite(t_sum) and e["time"][-1] < t_sum * (1 - 1e-6):
        return False, "energy.csv shorter than summary.json"
    ts = fnum(p.summary.get("t_star"))
    end = NAN
    if finite(p.case_yaml.get("end_time")):
        end = p.case_yaml["end_time"]
    elif finite(p.case_yaml.get("end_tstar")) and finite(ts):
        end = p.case_yaml["end_tstar"] * ts
    if finite(end) and finite(t_sum) and t_sum < end * (1 - 1e-3):
        return False, f"stopped at t/t* = {g(t_sum / ts if finite(ts) else NAN)}"
    return True, "finished"


def load_study(name, runs_dir, results_dir):
    st = Study(name)
    rdir = os.path.join(runs_dir, name)
    cdir = os.path.join(results_dir, name)
    if os.path.isdir(rdir):
        st.folder, st.kind = rdir, "runs"
    elif os.path.isfile(os.path.join(cdir, "sweep.csv")) or os.path.isfile(os.path.join(cdir, "sweep.json")):
        st.folder, st.kind = cdir, "results"
    else:
        return st
    j = read_json(os.path.join(st.folder, "sweep.json"))
    if j:
        st.spec = spec_from_json(j)
    else:
        for y in (os.path.join(st.folder, "sweep.yaml"), os.path.join(HERE, f"{name}.yaml")):
            if os.path.isfile(y):
                st.spec = spec_from_yaml(y)
                if st.spec:
                    break
    axes = st.spec["axes"] if st.spec else []
    rows = {}
    sc = os.path.join(st.folder, "sweep.csv")
    if os.path.isfile(sc):
        st.sweep_csv = sc
        _, rr = read_csv_dicts(sc)
        rows = {r["point"]: r for r in rr if "point" in r}
    # points finished on another machine: their rows of the committed sweep.csv stand for them while
    # their run folders are not here (or are being run again)
    committed, committed_failed = {}, {}
    csc = os.path.join(cdir, "sweep.csv")
    if st.kind == "runs" and os.path.isfile(csc):
        crows = read_csv_dicts(csc)[1]
        committed = {r["point"]: r for r in crows if r.get("status") == "finished"}
        committed_failed = {r["point"]: r for r in crows if str(r.get("status", "")).startswith("failed")}
    names = list(st.spec["point_names"]) if st.spec else []
    for n in list(rows) + list(committed):
        if n not in names:
            names.append(n)
    pdir = os.path.join(st.folder, "points")
    if st.kind == "runs" and os.path.isdir(pdir):
        for d in sorted(os.listdir(pdir)):
            if d.startswith(".") or not os.path.isdir(os.path.join(pdir, d)):
                continue
            if d not in names:
                names.append(d)
    st.total = len(names)
    t_star = st.spec["t_star"] if st.spec and finite(st.spec.get("t_star")) and st.spec["t_star"] > 0 else None
    n_committed = 0
    for n in names:
        p = Point(n)
        p.t_star_override = t_star
        if st.spec and n in st.spec["point_values"]:
            p.values = dict(st.spec["point_values"][n])
        elif n in rows:
            p.values = {a["name"]: rows[n].get(a["name"], "") for a in axes}
        else:
            p.values = parse_point_name(n, axes)
        p.row = rows.get(n)
        d = os.path.join(pdir, n)
        if st.kind == "runs" and os.path.isdir(d):
            p.dir = d
            p.summary = read_json(os.path.join(d, "summary.json"))
            p.case_yaml = resolved_case(os.path.join(d, "case.resolved.yaml"))
            p.finished, p.state = point_is_finished(p)
        elif p.row is not None:
            p.finished = p.row.get("status") == "finished"
            p.state = p.row.get("status") or "unknown"
        cf = committed_failed.get(n)
        if not p.finished and p.row is None and cf is not None:
            # a fault stopped it on another machine, where the committed row says: so it stands while its
            # folder is not here, or is only its record (energy.csv, no summary) and has not gone on since
            e, end = (p.energy(), fnum(cf.get("t_over_tstar_end"))) if p.dir else (None, NAN)
            if p.dir is None or (p.state.startswith("running or stopped") and e is not None and len(e["t"])
                                 and finite(end) and e["t"][-1] <= end + 1e-6):
                p.row, p.state = cf, cf["status"]
        if not p.finished and n in committed:
            p.dir, p.summary, p.row, p.finished, p.state = None, None, committed[n], True, "finished"
            n_committed += 1
        p.case = p.values.get("case", "")
        p.regime = REGIME_OF_CASE.get(p.case, p.case)
        seed_axis = next((a["name"] for a in axes if a["replicate"] or a["key"] == SEED_KEY), "seed")
        p.seed = p.values.get(seed_axis, "") or p.case_yaml.get("seed", "")
        if p.case_yaml.get("seed") and p.seed and p.case_yaml["seed"] != p.seed:
            warn(f"{name}/{n}: the folder name says seed {p.seed}, case.resolved.yaml says {p.case_yaml['seed']}")
        st.points.append(p)
    if st.kind == "runs" and st.sweep_csv is None:
        st.notes.append("sweep.csv not written yet: points read from their folders")
    if n_committed:
        st.notes.append(f"{n_committed} finished point(s) read from {relpath(csc)}: run on another machine, "
                        "their run folders are not here")
    return st


class Analyzer:
    """`slagdem analyze` of point folders: at t/t* = 100 into <point>/analysis_t100, and of final states
    that have no analysis into a temporary folder (never into the run folders otherwise)."""

    def __init__(self, slagdem, enabled):
        self.slagdem = slagdem
        self.enabled = enabled and os.access(slagdem, os.X_OK)
        self.tmp = None
        self.ran = 0
        self.failed = []
        if enabled and not self.enabled:
            warn(f"{slagdem}: not an executable; no analysis is run (as with --no-analyze)")

    def run(self, pointdir, out, tstar=None):
        if not self.enabled:
            return False
        cmd = [self.slagdem, "analyze", pointdir, "--out", out, "--quiet"]
        if tstar is not None:
            cmd[3:3] = ["--tstar", f"{tstar:g}"]
        try:
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)
        except (OSError, subprocess.TimeoutExpired) as e:
            self.failed.append(f"{relpath(pointdir)}: {e}")
            return False
        if r.returncode != 0:
            self.failed.append(f"{relpath(pointdir)}: {r.stderr.strip().splitlines()[-1:] or r.returncode}")
            return False
        self.ran += 1
        return True

    def final_state(self, p, study):
        if self.tmp is None:
            self.tmp = tempfile.mkdtemp(prefix="slagdem-report-")
        out = os.path.join(self.tmp, study, p.name)
        os.makedirs(os.path.dirname(out), exist_ok=True)
        return read_metrics_csv(os.path.join(out, "metrics.csv")) if self.run(p.dir, out) else None

    def close(self):
        if self.tmp:
            shutil.rmtree(self.tmp, ignore_errors=True)


def fill_metrics(st, analyzer, until_plateau=None):
    """Energy metrics, K*, analysis metrics of every finished point of a study. until_plateau: (after,
    max) in t* for a sweep whose runs continue until a plateau."""
    k_star_at = st.spec["k_star_at"] if st.spec and st.spec["k_star_at"] else [36, 48, 60, 80, 100, 150]
    reference = st.spec["reference"] if st.spec else {"case": "nsp-nsw-slice"}
    absolute = {}
    running = {}  # energy metrics of points still running (a reference that is one, see ref_usable)
    for p in st.points:
        if not p.finished:
            if p.dir and p.energy() is not None:
                running[p.name] = energy_metrics(p.energy(), k_star_at)
            continue
        if p.dir:
            em = energy_metrics(p.energy(), k_star_at)
            absolute[p.name] = em
            e = p.energy()
            if e is not None and len(e["k"]) and e["k_trans"] is not None:
                em["k_trans_max"] = float(np.max(e["k_trans"]))
            fi = first_wall_impact_time(os.path.join(p.dir, "wall_impacts.csv"))
            ts = p.t_star_override or fnum((p.summary or {}).get("t_star"))
            p.first_impact = fi / ts if finite(fi) and finite(ts) and ts > 0 else NAN
    # analysis of the final state: analysis/ of the folder, sweep.csv, or analyze into a temporary folder
    for p in st.points:
        if not (p.finished and p.dir):
            continue
        en = mtime(os.path.join(p.dir, "energy.csv"))
        row_fresh = p.row is not None and p.row.get("status") == "finished" and mtime(st.sweep_csv) >= en
        am = None
        amc = os.path.join(p.dir, "analysis", "metrics.csv")
        if os.path.isfile(amc) and mtime(amc) >= en:
            am = read_metrics_csv(amc)
        if am is None and row_fresh:
            am = {k: fnum(v) for k, v in p.row.items() if "." in k}
        if am is None:
            am = analyzer.final_state(p, st.name)
        if am:
            p.m.update(am)
        if not finite(p.first_impact):  # a point restored from its record has no wall_impacts.csv
            p.first_impact = p.m.get("impacts.first_impact_t_over_tstar", NAN)
        p.m["first_impact_t_over_tstar"] = p.first_impact
        if until_plateau and not row_fresh:
            # a run continued until a plateau: finished when the plateau began `after` t* before its end,
            # or at the largest end
            after, tmax = until_plateau
            tend = absolute[p.name]["t_over_tstar_end"]
            reached = p.m.get("equilibrium.plateau_reached", NAN)
            t0 = p.m.get("equilibrium.plateau_t_over_tstar", NAN)
            # (an end within 1.5 energy rows of the one asked for counts as reached, as in `slagdem sweep`:
            # a run ends on the whole step nearest its end)
            e, ts = p.energy(), fnum(p.summary.get("t_star")) if p.summary else NAN
            row = (e["time"][-1] - e["time"][-2]) / ts if e and len(e["time"]) > 1 and finite(ts) else 0.0
            slack = 1.5 * row
            if finite(reached) and not (tend >= tmax - slack or
                                        (reached == 1 and tend >= t0 + after - slack)):
                p.finished = False
                p.state = (f"continuing: at t/t* = {g(tend)}, "
                           + (f"plateau from {g(t0)}" if reached == 1 else "no plateau yet")
                           + f" (runs until a plateau + {after:g} t* or t/t* = {tmax:g})")
    by_values = {tuple(sorted(p.values.items())): p for p in st.points}
    for p in st.points:
        if not p.finished:
            continue
        want = dict(p.values)
        want.update(reference)
        ref = by_values.get(tuple(sorted(want.items())))
        if p.dir:
            em = absolute[p.name]
            kref = ktref = NAN
            # the reference's K maximum (its first one, at the first impacts) is K_ref; a reference still
            # running serves once it has gone on 100 t* past that maximum (continuing does not move it
            # unless K rises above it again, which the report's K*_max > 1 would show)
            rem = running.get(ref.name) if ref is not None else None
            ref_usable = ref is not None and (ref.finished or (
                rem is not None and rem["t_over_tstar_end"] >= rem["k_max_t_over_tstar"] + 100))
            if ref_usable:
                if ref.name in absolute or rem is not None:
                    em_ref = absolute.get(ref.name) or rem
                    kref = em_ref["k_max"]
                    ktref = em_ref.get("k_trans_max", NAN)
                elif ref.row is not None:
                    kref = fnum(ref.row.get("k_max"))
            p.m["k_ref"] = kref
            for k in ("t_over_tstar_end", "k_max", "k_max_t_over_tstar", "first_max_k", "first_max_t_over_tstar"):
                p.m[k] = em[k]
            p.m["k_star_max"] = em["k_max"] / kref if finite(kref) else NAN
            p.m["first_max_k_star"] = em["first_max_k"] / kref if finite(kref) else NAN
            for x in k_star_at:
                p.m[f"k_star_at_{label_t(x)}"] = em["k_at"][x] / kref if finite(kref) else NAN
                p.m[f"k_trans_star_at_{label_t(x)}"] = em["k_trans_at"][x] / ktref if finite(ktref) else NAN
            p.m["reference"] = ref.name if ref is not None else ""
        elif p.row is not None:
            for k, v in p.row.items():
                if k in p.values or k in ("point", "status", "reference"):
                    continue
                p.m[k] = fnum(v)
            p.first_impact = p.m.get("impacts.first_impact_t_over_tstar", NAN)
            p.m["first_impact_t_over_tstar"] = p.first_impact
        if not finite(p.m.get("plateau_k_star", NAN)):
            pm, kr = p.m.get("equilibrium.plateau_mean", NAN), p.m.get("k_ref", NAN)
            p.m["plateau_k_star"] = pm / kr if finite(pm) and finite(kr) else NAN


def t100_from_results(st, keep_dir):
    """Points without their run folder: the analyses at t/t* = 100 kept in results/reproduction/<study>/analysis_t100/."""
    for p in st.points:
        path = os.path.join(keep_dir, p.name + ".csv")
        if p.finished and not p.dir and os.path.isfile(path):
            m = read_metrics_csv(path)
            if m:
                p.m100 = m


def analyze_t100(st, analyzer, keep_dir=None):
    """seed_spread and full_height: the analysis of the frame at t/t* = 100 of every finished point."""
    for p in st.points:
        if not (p.finished and p.dir):
            continue
        out = os.path.join(p.dir, "analysis_t100")
        mc = os.path.join(out, "metrics.csv")
        # fresh: newer than the run's energy.csv and made by an analyze that has every metric used here
        fresh = (os.path.isfile(mc) and mtime(mc) > mtime(os.path.join(p.dir, "energy.csv"))
                 and "layer.azimuthal_cv" in read_metrics_csv(mc))
        kept = os.path.join(keep_dir, p.name + ".csv") if keep_dir else None
        if not fresh:
            # a point restored from its record, or a run that wrote no frames: nothing to analyze here
            frames = glob.glob(os.path.join(p.dir, "particles", "frame-*.vtp"))
            if not frames or not analyzer.run(p.dir, out, tstar=100):
                # a point restored from its record has no frames: the analysis kept beside the results
                if kept and os.path.isfile(kept) and "layer.azimuthal_cv" in read_metrics_csv(kept):
                    mc = kept
                else:
                    p.m100_note = "no analysis at t/t* = 100" + (
                        " (--no-analyze)" if not analyzer.enabled else " (no VTK frames)" if not frames else "")
                    continue
        m = read_metrics_csv(mc)
        if not m:
            p.m100_note = "unreadable analysis_t100/metrics.csv"
            continue
        tf = m.get("state.frame_t_over_tstar", NAN)
        if finite(tf) and abs(tf - 100.0) > 0.5:
            p.m100_note = f"the frame nearest t/t* = 100 is at {g(tf)}"
            continue
        p.m100 = m
        if keep_dir and mc != kept:  # kept beside the results, so that the report can be made again without the runs
            os.makedirs(keep_dir, exist_ok=True)
            shutil.copyfile(mc, kept)
        # the equilibrium detector reads the whole energy.csv whatever the frame: the same for the final state
        for k, v in m.items():
            if k.startswith("equilibrium.") and not finite(p.m.get(k, NAN)):
                p.m[k] = v


def pre_impact_identity(st):
    """Statement 1: max over t < (first impact - 1 t*) of |K - K_NSP-NSW| / K_NSP-NSW, same seed, matched by
    step."""
    refs = {p.seed: p for p in st.points if p.finished and p.regime == "NSP–NSW" and p.dir}
    for p in st.points:
        if not (p.finished and p.dir) or p.regime == "NSP–NSW":
            continue
        r = refs.get(p.seed)
        if r is None:
            continue
        e, er = p.energy(), r.energy()
        if e is None or er is None or e["step"] is None or er["step"] is None:
            continue
        fi = min(x for x in (p.first_impact, r.first_impact, math.inf) if finite(x) or x == math.inf)
        if not math.isfinite(fi):
            continue
        cut = fi - 1.0
        kr = dict(zip(er["step"].astype(np.int64).tolist(), er["k"].tolist()))
        worst, count = 0.0, 0
        for s, t, k in zip(e["step"].astype(np.int64).tolist(), e["t"].tolist(), e["k"].tolist()):
            if t >= cut:
                break
            kk = kr.get(s)
            if kk is None or kk <= 0:
                continue
            worst = max(worst, abs(k - kk) / kk)
            count += 1
        if count:
            p.m["pre_impact_max_rel_diff"] = worst
            p.m["pre_impact_cut_t_over_tstar"] = cut


# ------------------------------------------------------------------------------------------ verdicts

NEEDS_SEEDS = 2


def verdict_near(s, target, tol):
    """A time the study gives as 'about target': agrees if |mean - target| <= tol + 2 sigma."""
    dev = abs(s.mean - target)
    lim = tol + 2 * s.std
    v = "agrees" if dev <= lim else "disagrees beyond the spread"
    return v, f"|mean − {g(target)}| = {g(dev, 3)}, limit {g(tol)} + 2σ = {g(lim, 3)}"


def seeds_needed(parts):
    """'needs ...' text when a group has fewer than two seeds; parts: [(label, Stat)]."""
    short = [f"{lab}: {s.n}" for lab, s in parts if s.n < NEEDS_SEEDS]
    if not short:
        return ""
    return "not measured yet (needs ≥ 2 finished seeds; so far " + ", ".join(short) + ")"


def verdict_pair(s1, s2, sign, l1, l2):
    """Claim: sign * (mean1 - mean2) > 0. Returns (verdict, detail)."""
    need = seeds_needed([(l1, s1), (l2, s2)])
    d = s1.mean - s2.mean if s1.n and s2.n else NAN
    if need:
        return need, f"difference {g(d)}" if finite(d) else ""
    two_sigma = 2.0 * math.hypot(s1.std, s2.std)
    detail = f"difference {g(d)}, 2σ = {g(two_sigma, 2)}"
    if sign * d > two_sigma:
        return "agrees", detail
    if sign * d > 0:
        return "same sign, within the spread", detail
    if -sign * d > two_sigma:
        return "disagrees beyond the spread", detail
    return "opposite sign, within the spread", detail


def verdict_sign_one_seed(v1, v2, sign):
    if not (finite(v1) and finite(v2)):
        return None
    d = v1 - v2
    return ("agrees (one seed: sign only, no spread)" if sign * d > 0 else
            "disagrees (one seed: sign only, no spread)"), f"difference {g(d)}"


def verdict_extreme(stats, target, highest):
    """Claim: target's mean is the highest (or lowest) of the four."""
    need = seeds_needed([(r, stats[r]) for r in REGIMES])
    if need:
        return need, ""
    order = sorted(REGIMES, key=lambda r: stats[r].mean, reverse=highest)
    top = order[0]
    if top == target:
        nxt = order[1]
        d = abs(stats[target].mean - stats[nxt].mean)
        two_sigma = 2.0 * math.hypot(stats[target].std, stats[nxt].std)
        det = f"next: {nxt} (difference {g(d)}, 2σ = {g(two_sigma, 2)})"
        return ("agrees" if d > two_sigma else "extreme but within the spread"), det
    d = abs(stats[top].mean - stats[target].mean)
    two_sigma = 2.0 * math.hypot(stats[top].std, stats[target].std)
    det = f"the {'highest' if highest else 'lowest'} is {top} (difference {g(d)}, 2σ = {g(two_sigma, 2)})"
    return ("disagrees beyond the spread" if d > two_sigma else "not the extreme, within the spread"), det


# ------------------------------------------------------------------------------------------ the report

class Rows:
    def __init__(self):
        self.md = []       # (id, claim, slagdem, verdict)
        self.csv = []      # statement, sub_claim, regime_or_pair, quantity, mean, std, n, verdict

    def add(self, sid, claim, slagdem, verdict, csv_rows=()):
        self.md.append((sid, claim, slagdem, verdict))
        number = re.match(r"\d+", sid).group(0)
        for (who, quantity, mean, std, n) in csv_rows:
            self.csv.append([number, f"{sid}: {claim}", who, quantity, mean, std, n, verdict])


def stat_rows(who, quantity, s):
    return (who, quantity, s.mean, s.std, s.n)


def seed_stats(st, key, state="final"):
    """{regime: Stat over the finished seeds} of one metric."""
    out = {}
    for r in REGIMES:
        ps = sorted((p for p in st.points if p.finished and p.regime == r), key=lambda p: fnum(p.seed))
        src = [(p.m100 if state == "t100" else p.m) for p in ps]
        out[r] = Stat([d.get(key, NAN) for d in src], [p.seed for p in ps])
    return out


def statements(ss, fd, layer_state, rows):
    """The study's statements, each with slagdem's numbers and a computed verdict."""
    have_ss = ss is not None and any(p.finished for p in ss.points)
    if ss is None:
        ss = Study("seed_spread")
    lay_label = "t/t* = 100" if layer_state == "t100" else "t/t* = 150 (final state: no analysis at 100)"

    # 1 -- the first maximum of K, before the first impact
    fm = seed_stats(ss, "first_max_t_over_tstar")
    fi = seed_stats(ss, "first_impact_t_over_tstar")
    for r in REGIMES:
        s = fm[r]
        need = seeds_needed([(r, s)])
        v, det = (need, "") if need else verdict_near(s, STUDY_T_FIRST_MAX, TOL_FIRST_MAX)
        txt = f"first max at t/t* = {s.text()}; first wall impact at t/t* = {fi[r].text()}" + (f"; {det}" if det else "")
        rows.add(f"1a {r}", "K rises to a first maximum at about t/t* = 36, immediately before the first "
                 "wall impact", txt, v, [stat_rows(r, "first_max_t_over_tstar", s),
                                         stat_rows(r, "first_impact_t_over_tstar", fi[r])])
    idv = seed_stats(ss, "pre_impact_max_rel_diff")
    for r in REGIMES[1:]:
        s = idv[r]
        if s.n == 0:
            v = ("not measured yet (needs finished runs of " + r + " and NSP–NSW of the same seed" +
                 (", with their energy.csv)" if ss.kind != "runs" else ")"))
            txt = "—"
        else:
            worst = s.max
            v = "agrees" if worst <= IDENTICAL_TOL else "disagrees"
            txt = (f"largest |K − K_NSP–NSW| / K_NSP–NSW before (first impact − 1 t*): {g(worst, 3)} "
                   f"(worst of {s.n} seed{'s' if s.n > 1 else ''})")
        rows.add(f"1b {r}", "until the first impacts it is the same run as NSP–NSW (the same K(t))", txt, v,
                 [(f"{r} vs NSP–NSW", "max rel. |ΔK| before first impact − 1 t*", s.max if s.n else NAN, NAN, s.n)])

    # 2 -- NSP-NSW: first maximum below K_ref, overall maximum at about 48, then falls
    r = "NSP–NSW"
    s = seed_stats(ss, "first_max_k_star")[r]
    need = seeds_needed([(r, s)])
    if need:
        v, det = need, ""
    else:
        lim = 1 - 2 * s.std
        v = "agrees" if s.mean < lim else "disagrees beyond the spread"
        det = f"limit 1 − 2σ = {g(lim, 4)}" + ("; 1.0 means the first maximum is the overall maximum"
                                                if abs(s.mean - 1) < 1e-9 else "")
    rows.add("2a", "NSP–NSW: the first maximum is below K_ref (K keeps rising after the first impacts)",
             f"K* of the first max = {s.text()}" + (f"; {det}" if det else ""), v,
             [stat_rows(r, "first_max_k_star", s)])
    s = seed_stats(ss, "k_max_t_over_tstar")[r]
    k48 = seed_stats(ss, "k_star_at_48")[r]
    need = seeds_needed([(r, s)])
    v, det = (need, "") if need else verdict_near(s, STUDY_T_K_MAX, TOL_K_MAX)
    rows.add("2b", "NSP–NSW: K reaches its overall maximum (K_ref) at about t/t* = 48",
             f"overall max at t/t* = {s.text()}; K* at 48 = {k48.text()}" + (f"; {det}" if det else ""), v,
             [stat_rows(r, "k_max_t_over_tstar", s), stat_rows(r, "k_star_at_48", k48)])
    s150 = seed_stats(ss, "k_star_at_150")[r]
    s100 = seed_stats(ss, "k_star_at_100")[r]
    need = seeds_needed([(r, s150)])
    if need:
        v, det = need, ""
    else:
        v = "agrees" if s150.mean + 2 * s150.std < 1 else "disagrees beyond the spread"
        det = f"rule: mean + 2σ of K*(150) < 1"
    rows.add("2c", "NSP–NSW: after the maximum K falls toward an equilibrium",
             f"K* at 100 = {s100.text()}, at 150 = {s150.text()}" + (f"; {det}" if det else ""), v,
             [stat_rows(r, "k_star_at_100", s100), stat_rows(r, "k_star_at_150", s150)])

    # 3 -- the layers at t/t* = 100
    def pair(sid, claim, key, a, b, sign, what):
        sa = seed_stats(ss, key, layer_state)[a]
        sb = seed_stats(ss, key, layer_state)[b]
        v, det = verdict_pair(sa, sb, sign, a, b)
        if sa.n and sb.n and sb.mean > 0 and math.isfinite(sa.mean / sb.mean):
            det = (det + "; " if det else "") + f"ratio {a}/{b} = {g(sa.mean / sb.mean, 3)}"
        rows.add(sid, claim, f"{what} at {lay_label}: {a} {sa.text()}, {b} {sb.text()}" + (f"; {det}" if det else ""),
                 v, [stat_rows(a, f"{key} @ {layer_state}", sa), stat_rows(b, f"{key} @ {layer_state}", sb),
                     (f"{a} − {b}", f"{key} @ {layer_state}", sa.mean - sb.mean if sa.n and sb.n else NAN,
                      math.hypot(sa.std, sb.std), min(sa.n, sb.n))])

    def extreme(sid, claim, key, target, highest, what):
        stats = seed_stats(ss, key, layer_state)
        v, det = verdict_extreme(stats, target, highest)
        txt = f"{what} at {lay_label}: " + "; ".join(f"{r} {stats[r].text()}" for r in REGIMES)
        rows.add(sid, claim, txt + (f"; {det}" if det else ""), v,
                 [stat_rows(r, f"{key} @ {layer_state}", stats[r]) for r in REGIMES])

    pair("3a-i", "t/t* = 100: the dense layer is much thicker on the sticky wall (NSP–SW) than "
         "on the non-sticky wall (NSP–NSW)", "layer.thickness_h90", "NSP–SW", "NSP–NSW", +1, "h90 thickness (d)")
    pair("3a-ii", "t/t* = 100: the same number of particles at a lower solid fraction on the sticky wall (NSP–SW) "
         "than on the non-sticky wall (NSP–NSW)",
         "layer.peak_solid_fraction", "NSP–SW", "NSP–NSW", -1, "peak solid fraction")
    pair("3a-iii", "t/t* = 100: more particles are sent back into the body-force region by the "
         "sticky wall (NSP–SW) than by the non-sticky wall (NSP–NSW)", "regions.share_body_force_region",
         "NSP–SW", "NSP–NSW", +1, "share in the force region")
    extreme("3b-i", "t/t* = 100: SP–NSW leaves the fewest particles in the body-force region",
            "regions.share_body_force_region", "SP–NSW", False, "share in the force region")
    s = seed_stats(ss, "layer.layers_h90", layer_state)["SP–NSW"]
    need = seeds_needed([("SP–NSW", s)])
    if need:
        v, det = need, ""
    else:
        lo, hi = LAYERS_SP_NSW
        lo, hi = lo - LAYERS_READING, hi + LAYERS_READING
        v = "agrees" if lo - 2 * s.std <= s.mean <= hi + 2 * s.std else "disagrees beyond the spread"
        strict = LAYERS_SP_NSW[0] - 2 * s.std <= s.mean <= LAYERS_SP_NSW[1] + 2 * s.std
        det = (f"accepted range [1.5 − 2σ, 3.5 + 2σ] = [{g(lo - 2 * s.std, 3)}, {g(hi + 2 * s.std, 3)}] "
               "(the study counts whole layers on its figures); read strictly as [2 − 2σ, 3 + 2σ] it "
               + ("agrees too" if strict else "disagrees beyond the spread"))
    rows.add("3b-ii", "t/t* = 100: SP–NSW deposits only 2–3 layers",
             f"layers (h90) at {lay_label}: {s.text()}" + (f"; {det}" if det else ""), v,
             [stat_rows("SP–NSW", f"layer.layers_h90 @ {layer_state}", s)])
    extreme("3b-iii", "t/t* = 100: SP–NSW has the lowest void fraction at the wall surface",
            "layer.first_layer_void_fraction", "SP–NSW", False, "void fraction of the first layer")
    extreme("3b-iv", "t/t* = 100: SP–NSW promotes full coverage of the wall",
            "layer.wall_coverage", "SP–NSW", True, "wall coverage")
    extreme("3b-v", "t/t* = 100: SP–NSW gives the most uniform deposition (the least variation of the near-wall "
            "particle count along the wall)", "layer.azimuthal_cv", "SP–NSW", False,
            "cv of the near-wall counts in 10 d wall sectors")
    pair("3c-i", "t/t* = 100: SP–SW forms non-uniform clusters near the wall (larger clusters "
         "than NSP–SW)", "clusters.largest_cluster", "SP–SW", "NSP–SW", +1, "largest cluster (particles)")
    pair("3c-ii", "t/t* = 100: SP–SW deposits more uniformly along the wall than NSP–SW",
         "layer.azimuthal_cv", "SP–SW", "NSP–SW", -1, "cv of the near-wall counts in 10 d wall sectors")
    pair("3c-iii", "t/t* = 100: SP–SW covers more of the wall than NSP–SW (a reading of 'more uniform')",
         "layer.wall_coverage", "SP–SW", "NSP–SW", +1, "wall coverage")

    # 4 -- the fully developed state
    fdp = {}
    if fd is not None:
        for p in fd.points:
            if p.regime in REGIMES and (p.seed in ("1", "") or p.regime not in fdp):
                fdp[p.regime] = p
    fd_absent = fd is None or fd.kind == "absent"
    fd_note = "; not run yet" if fd_absent else ""

    def fd_plateau(r):
        p = fdp.get(r)
        if p is None or not p.finished:
            return None
        return (p.m.get("equilibrium.plateau_reached", NAN), p.m.get("equilibrium.plateau_t_over_tstar", NAN),
                p.m.get("t_over_tstar_end", NAN))

    def ss_plateaus(r):
        ps = sorted((p for p in ss.points if p.finished and p.regime == r), key=lambda p: fnum(p.seed))
        return [(p.seed, p.m.get("equilibrium.plateau_reached", NAN), p.m.get("equilibrium.plateau_t_over_tstar", NAN),
                 p.m.get("t_over_tstar_end", NAN)) for p in ps]

    def ss_plateau_text(r):
        pl = ss_plateaus(r)
        if not pl:
            return "seed_spread: no finished run"
        found = [f"seed {sd}: from {g(t0)}" for sd, re_, t0, _ in pl if re_ == 1]
        known = [x for x in pl if finite(x[1])]
        unknown = len(pl) - len(known)
        return (f"seed_spread (to t/t* = 150): plateau in {len(found)} of {len(known)} seeds"
                + (" (" + ", ".join(found) + ")" if found else "")
                + (f"; {unknown} without an analysis of the equilibrium" if unknown else ""))

    def fd_text(r):
        q = fd_plateau(r)
        if q is None:
            p = fdp.get(r)
            if fd_absent:
                return "fully_developed: not run yet"
            return f"fully_developed: {p.state if p is not None else 'no point of this regime'}"
        reached, t0, tend = q
        if not finite(reached):
            return f"fully_developed (seed 1, to t/t* = {g(tend)}): no analysis of the equilibrium"
        return (f"fully_developed (seed 1, to t/t* = {g(tend)}): "
                + (f"plateau from t/t* = {g(t0)}" if reached == 1 else "no plateau"))

    for sid, r in (("4a-i", "NSP–SW"), ("4a-ii", "SP–SW")):
        q = fd_plateau(r)
        if q is None:
            v = f"not measured yet (needs the fully_developed run of {r}{fd_note})"
        elif not finite(q[0]):
            v = f"not measured yet (needs `slagdem analyze` of the fully_developed run of {r})"
        else:
            reached, t0, _ = q
            v = ("agrees" if reached == 1 and finite(t0) and t0 <= EQ_STICKY_WALL_BY else "disagrees") + " (one seed)"
        rows.add(sid, f"{r} (sticky wall) is in equilibrium by t/t* ≈ 200 at the latest",
                 f"{fd_text(r)}; {ss_plateau_text(r)}", v,
                 [(r, "equilibrium.plateau_t_over_tstar (fully_developed)", q[1] if q and q[0] == 1 else NAN, NAN,
                   1 if q else 0)])
    for sid, r in (("4a-iii", "NSP–NSW"), ("4a-iv", "SP–NSW")):
        # the longest finished run of each seed: fully_developed for seed 1 when finished
        runs = {sd: (re_, t0, te) for sd, re_, t0, te in ss_plateaus(r) if finite(re_)}
        q = fd_plateau(r)
        if q is not None and finite(q[0]):
            runs[fdp[r].seed or "1"] = q
        ok = [sd for sd, (re_, t0, _) in runs.items() if not (re_ == 1 and finite(t0) and t0 <= NOT_EQ_AT)]
        if not runs:
            v = f"not measured yet (needs finished runs of {r})"
        elif len(ok) == len(runs):
            v = "agrees" + (" (one seed)" if len(runs) == 1 else "")
        elif not ok:
            v = "disagrees"
        else:
            v = f"mixed: {len(ok)} of {len(runs)} seeds agree"
        rows.add(sid, f"{r} is not yet in equilibrium at t/t* ≈ 100",
                 f"{fd_text(r)}; {ss_plateau_text(r)}; runs without a plateau starting by t/t* = 100: "
                 f"{len(ok)} of {len(runs)}", v, [(r, "runs with no plateau by t/t* = 100", len(ok), NAN, len(runs))])
    # 4a-v-i: the latest start of a plateau of the four (no plateau counts as later than any)
    starts = {}
    for r in REGIMES:
        qr = fd_plateau(r)
        if qr is not None and finite(qr[0]):
            starts[r] = qr[1] if qr[0] == 1 else math.inf
    if len(starts) < len(REGIMES):
        v = f"not measured yet (needs the four fully_developed runs{fd_note})"
    else:
        later = [r for r in REGIMES if r != "SP–NSW" and starts[r] >= starts["SP–NSW"]]
        v = "agrees (one seed)" if not later else "disagrees (one seed)"
    txt = "; ".join(f"{r}: " + ("no plateau" if starts.get(r) == math.inf else
                               f"plateau from t/t* = {g(starts[r])}" if r in starts else "—") for r in REGIMES)
    rows.add("4a-v-i", "SP–NSW takes longest of the four to settle", f"fully_developed (seed 1): {txt}", v,
             [("SP–NSW", "plateau start t/t* (fully_developed)", starts.get("SP–NSW", NAN), NAN,
               1 if "SP–NSW" in starts else 0)])

    q = fd_plateau("SP–NSW")
    if q is None:
        v = f"not measured yet (needs the fully_developed run of SP–NSW to t/t* = 2000{fd_note})"
    elif not finite(q[0]):
        v = "not measured yet (needs `slagdem analyze` of the fully_developed run of SP–NSW)"
    else:
        reached, t0, tend = q
        # (a run continued past 2000 may find its plateau later: settled at 2000 only if it began by then)
        began = reached == 1 and finite(t0) and t0 <= SETTLE_END * (1 + 1e-9)
        if not (finite(tend) and tend >= SETTLE_END * (1 - 1e-3)):
            v = f"not measured yet (needs SP–NSW to t/t* = {SETTLE_END:g}; the run ends at {g(tend)})"
        elif began and tend - t0 < CONFIRM_PLATEAU * (1 - 1e-6):
            v = (f"undecided (one seed): a plateau from t/t* = {g(t0)}, held {g(tend - t0, 3)} t* of the "
                 f"{CONFIRM_PLATEAU:g} t* that confirm one")
        elif began:
            v = "disagrees (one seed)"
        else:
            v = "agrees (one seed)" + (f": its plateau begins at t/t* = {g(t0)}" if reached == 1 and finite(t0) else "")
    others = "; ".join(f"{r}: {fd_text(r).split(': ', 1)[-1]}" for r in REGIMES if r != "SP–NSW")
    rows.add("4a-v-ii", "SP–NSW is not settled at t/t* = 2000",
             fd_text("SP–NSW") + ("" if fd_absent else f"; others: {others}"), v,
             [("SP–NSW", "equilibrium.plateau_reached (fully_developed)", q[0] if q else NAN, NAN, 1 if q else 0)])
    # 4b -- the two levels of the equilibrium K*
    def fd_level(r):
        p = fdp.get(r)
        if p is None or not p.finished:
            return NAN, "not run yet" if fd_absent else "not finished"
        v = p.m.get("plateau_k_star", NAN)
        if finite(v) and p.m.get("equilibrium.plateau_reached", 1.0) == 1:
            return v, "plateau mean"
        e, kr = p.energy(), p.m.get("k_ref", NAN)
        if e is None or not finite(kr):
            return NAN, "no energy.csv"
        sel = e["t"] >= e["t"][-1] - LAST_WINDOW
        return float(np.mean(e["k"][sel])) / kr, f"mean of the last {LAST_WINDOW:g} t* (no plateau)"

    lv = {r: fd_level(r) for r in REGIMES}
    k150 = seed_stats(ss, "k_star_at_150")

    def level_text():
        if fd_absent:
            return "fully_developed: not run yet"
        return "fully_developed K*: " + "; ".join(f"{r} {g(lv[r][0])} ({lv[r][1]})" for r in REGIMES)

    # i: the two levels: the lower non-sticky-particle level above the higher sticky-particle level
    nsp_low = min(("NSP–NSW", "NSP–SW"), key=lambda r: lv[r][0] if finite(lv[r][0]) else math.inf)
    sp_high = max(("SP–NSW", "SP–SW"), key=lambda r: lv[r][0] if finite(lv[r][0]) else -math.inf)
    fdv = verdict_sign_one_seed(lv[nsp_low][0], lv[sp_high][0], +1) if all(
        finite(lv[r][0]) for r in REGIMES) else None
    rows.add("4b-i (fully developed)", "two levels of the equilibrium K*: high for non-sticky particles "
             "(NSP–NSW, NSP–SW), low for sticky particles (SP–NSW, SP–SW)",
             level_text() + (f"; lower NSP ({nsp_low}) − higher SP ({sp_high}): {fdv[1]}" if fdv else ""),
             fdv[0] if fdv else "not measured yet (needs the equilibrium K* of the four fully_developed runs; "
             + ("not run yet" if fd_absent else ", ".join(f"{r}: {lv[r][1]}" for r in REGIMES
                                                         if not finite(lv[r][0]))) + ")",
             [(r, "K* equilibrium (fully_developed)", lv[r][0], NAN, 1 if finite(lv[r][0]) else 0) for r in REGIMES])
    have4 = all(k150[r].n for r in REGIMES)
    a_ = min(("NSP–NSW", "NSP–SW"), key=lambda r: k150[r].mean) if have4 else "NSP–NSW"
    b_ = max(("SP–NSW", "SP–SW"), key=lambda r: k150[r].mean) if have4 else "SP–NSW"
    v, det = verdict_pair(k150[a_], k150[b_], +1, a_, b_)
    rows.add("4b-i (interim, t/t* = 150)", "the same, interim evidence from seed_spread at t/t* = 150 "
             "(lower non-sticky-particle K* against the higher sticky-particle K*)",
             "K* at 150: " + "; ".join(f"{r} {k150[r].text()}" for r in REGIMES) + (f"; {a_} − {b_}: {det}" if det else ""),
             v, [stat_rows(r, "k_star_at_150", k150[r]) for r in REGIMES])
    for sid, a, b, claim in (("4b-ii", "NSP–SW", "NSP–NSW", "high level: NSP–SW above NSP–NSW"),
                             ("4b-iii", "SP–NSW", "SP–SW", "low level: SP–NSW above SP–SW")):
        fdv = verdict_sign_one_seed(lv[a][0], lv[b][0], +1)
        rows.add(f"{sid} (fully developed)", f"equilibrium K*, {claim}",
                 ("fully_developed: not run yet" if fd_absent else
                  f"fully_developed K*: {a} {g(lv[a][0])} ({lv[a][1]}), {b} {g(lv[b][0])} ({lv[b][1]})"
                  + (f"; {fdv[1]}" if fdv else "")),
                 fdv[0] if fdv else f"not measured yet (needs the fully_developed runs of {a} and {b}{fd_note})",
                 [(f"{a} − {b}", "K* equilibrium (fully_developed)",
                   lv[a][0] - lv[b][0] if finite(lv[a][0]) and finite(lv[b][0]) else NAN, NAN,
                   1 if finite(lv[a][0]) and finite(lv[b][0]) else 0)])
        v, det = verdict_pair(k150[a], k150[b], +1, a, b)
        rows.add(f"{sid} (interim, t/t* = 150)", f"{claim}: interim evidence from seed_spread at t/t* = 150",
                 f"K* at 150: {a} {k150[a].text()}, {b} {k150[b].text()}" + (f"; {det}" if det else ""), v,
                 [stat_rows(a, "k_star_at_150", k150[a]), stat_rows(b, "k_star_at_150", k150[b])])

    # 4c -- the layer shapes at the fully developed state
    def fdm(r, key):
        p = fdp.get(r)
        return p.m.get(key, NAN) if p is not None and p.finished else NAN

    lh = {r: fdm(r, "layer.layers_h90") for r in REGIMES}
    lc = {r: fdm(r, "layer.layers_connected") for r in REGIMES}
    lcl = {r: fdm(r, "clusters.largest_cluster") for r in REGIMES}
    fdv = verdict_sign_one_seed(lh["NSP–NSW"], lh["NSP–SW"], +1)
    rows.add("4c-i", "fully developed: NSP–NSW builds a thick layer (thicker than NSP–SW's)",
             f"layers (h90): NSP–NSW {g(lh['NSP–NSW'])}, NSP–SW {g(lh['NSP–SW'])}" + (f"; {fdv[1]}" if fdv else ""),
             fdv[0] if fdv else f"not measured yet (needs the fully_developed runs of NSP–NSW and NSP–SW{fd_note})",
             [(r, "layer.layers_h90 (fully_developed)", lh[r], NAN, 1 if finite(lh[r]) else 0)
              for r in ("NSP–NSW", "NSP–SW")])
    if finite(lc["NSP–SW"]):
        v = ("agrees (one seed: no spread)" if lc["NSP–SW"] <= SINGLE_LAYER_MAX else
             "disagrees (one seed: no spread)")
    else:
        v = f"not measured yet (needs the fully_developed run of NSP–SW{fd_note})"
    rows.add("4c-ii", "fully developed: NSP–SW holds a single adhered layer on the wall",
             f"layers of the wall-connected particles: {g(lc['NSP–SW'])} (all near-wall particles, h90: "
             f"{g(lh['NSP–SW'])})", v, [("NSP–SW", "layer.layers_connected (fully_developed)", lc["NSP–SW"], NAN,
                                          1 if finite(lc["NSP–SW"]) else 0)])
    if all(finite(lcl[r]) for r in REGIMES):
        top = max(REGIMES, key=lambda r: lcl[r])
        v = "agrees (one seed: no spread)" if top == "SP–NSW" else f"disagrees (one seed: the largest is {top})"
    else:
        v = f"not measured yet (needs the four fully_developed runs{fd_note})"
    rows.add("4c-iii", "fully developed: SP–NSW forms large irregular structures (the largest clusters); "
             "that they slide along the wall is not measured",
             "largest cluster: " + "; ".join(f"{r} {g(lcl[r])}" for r in REGIMES), v,
             [(r, "clusters.largest_cluster (fully_developed)", lcl[r], NAN, 1 if finite(lcl[r]) else 0)
              for r in REGIMES])
    return have_ss


def readings_section(studies, out):
    out.append("## Readings\n")
    out.append("Each reading study changes one choice the study leaves open and runs the regimes with three seeds "
               "(t/t* = 150). Each table gives, per regime, mean ± sample std over the finished seeds (n) at each "
               "value of the axis, and for every other value whether its change against the shipped value exceeds "
               "2·sqrt(σ₁² + σ₂²) (**moves it**) or not (within the spread). The layer metrics are those of the "
               "final state (t/t* = 150).\n")
    for name in ("tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "rolling", "time_step"):
        st = studies.get(name)
        axis, shipped, what = READINGS[name]
        out.append(f"### {name}: {what}\n")
        if st is None or st.kind == "absent":
            out.append("not run yet\n")
            continue
        fin = [p for p in st.points if p.finished]
        out.append(f"{len(fin)} of {st.total} points finished ({relpath(st.folder)}"
                   + (f"; {'; '.join(st.notes)}" if st.notes else "") + ").\n")
        failed = [p for p in st.points if failed_status(p)]
        if failed:
            out.append("Failed (a fault stopped the run; the point's log says which): "
                       + "; ".join(f"`{p.name}` ({failed_status(p)})" for p in failed) + ".\n")
        if not fin:
            continue
        labels = []
        if st.spec:
            ax = next((a for a in st.spec["axes"] if a["name"] == axis), None)
            labels = list(ax["labels"]) if ax else []
        for p in st.points:
            lab = p.values.get(axis)
            if lab is not None and lab not in labels:
                labels.append(lab)
        sample = energy_sample(fin)
        ship = next((lab for lab in labels if same_label(lab, shipped)), None)
        others = [lab for lab in labels if lab != ship]
        if name == "rolling":
            out.append("K* here is K over the point's own largest K (the rolling sweep has no reference point).\n")
        for r in REGIMES:
            ps = [p for p in fin if p.regime == r]
            if not ps:
                continue
            head = f"| {r}: metric | {axis} = {ship} (shipped) |" + "".join(f" {axis} = {lab} |" for lab in others)
            out.append(head)
            out.append("|---|---|" + "---|" * len(others))
            for key, desc in READING_METRICS:
                def st_of(lab):
                    sel = sorted((p for p in ps if same_label(p.values.get(axis), lab)), key=lambda p: fnum(p.seed))
                    return Stat([p.m.get(key, NAN) for p in sel], [p.seed for p in sel])
                s0 = st_of(ship) if ship is not None else Stat([])
                cells = [s0.text()]
                for lab in others:
                    s1 = st_of(lab)
                    if s1.n == 0:
                        cells.append("—")
                        continue
                    if s0.n < 2 or s1.n < 2:
                        verdict = "no spread yet (n < 2)"
                    else:
                        d = s1.mean - s0.mean
                        two_sigma = 2 * math.hypot(s0.std, s1.std)
                        lim, floor = two_sigma, ""
                        if key.endswith("t_over_tstar") and finite(sample) and sample > two_sigma:
                            lim, floor = sample, f", floor one energy sample = {g(sample, 2)} t*"
                        txt = f"Δ = {g(d, 3)}, 2σ = {g(two_sigma, 2)}{floor}"
                        verdict = f"**moves it** ({txt})" if abs(d) > lim else f"within the spread ({txt})"
                    cells.append(f"{s1.text()}; {verdict}")
                out.append(f"| {desc} | " + " | ".join(cells) + " |")
            out.append("")


def energy_sample(points):
    """The largest energy-sample interval [t*] of the points: the time of a maximum cannot be resolved more
    finely than that."""
    sample = NAN
    for p in points:
        e = p.energy()
        if e is not None and len(e["t"]) > 2:
            dtt = float(np.median(np.diff(e["t"])))
            sample = dtt if not finite(sample) else max(sample, dtt)
    return sample


def full_height_section(fh, ss, results_dir, out):
    """The study's own case (60,500 particles, 10 mm) against the slices' seed spread: every metric of a full
    run set against mean ± 2σ of the three slice seeds, and the K*(t) curves in one figure."""
    out.append("## Full height: the study's own case against the slice\n")
    out.append("The full case (60,500 particles in the study's 10 mm height, periodic in z as shipped, and with "
               "plane walls of the particle–wall material at both bases) against the slice (6,050 particles, "
               "1 mm, periodic): a full run's value is **inside** the slices' spread when it is within 2σ of the "
               "three slice seeds' mean (seed_spread), else **outside** (Δ = full − slice mean). K* of a full "
               "run is over the largest K of the full NSP–NSW run with the same z boundary. Figure: "
               "`full_height/k_star_full_vs_slice.png` (the slices' mean ± 2σ band and the full runs).\n")
    if fh is None or fh.kind == "absent":
        out.append("not run yet (`tools/studies/reproduction/run.sh full_height --mpi 2 -j 1`)\n")
        return
    fin = [p for p in fh.points if p.finished]
    states = "; ".join(f"{p.name}: {'finished' if p.finished else p.state}" for p in fh.points)
    out.append(f"{len(fin)} of {fh.total} points finished ({relpath(fh.folder)}; {states}).\n")
    zs = []
    for p in fh.points:
        z = p.values.get("z", "")
        if z not in zs:
            zs.append(z)
    # a time of a maximum is resolved to one energy sample of the slices or the full runs
    sample = energy_sample(fin + ([p for p in ss.points if p.finished] if ss is not None else []))
    for case, regime in FULL_CASES.items():
        mine = [p for p in fin if p.case == case]
        if not mine:
            continue
        out.append(f"| {regime}: metric | slice (seed_spread) | " + " | ".join(f"full, z = {z}" for z in zs) + " |")
        out.append("|---|---|" + "---|" * len(zs))
        for key, desc, state in FULL_METRICS:
            if ss is not None:
                sl = seed_stats(ss, key, state)[regime]
            else:
                sl = Stat([])
            cells = [sl.text()]
            for z in zs:
                p = next((q for q in mine if q.values.get("z") == z), None)
                v = NAN
                if p is not None:
                    v = (p.m100 if state == "t100" else p.m).get(key, NAN)
                if not finite(v):
                    cells.append("—" if p is None or state != "t100" or not p.m100_note else p.m100_note)
                    continue
                if sl.n < 2:
                    cells.append(f"{g(v)} (no slice spread yet)")
                    continue
                d, two_sigma = v - sl.mean, 2 * sl.std
                lim, floor = two_sigma, ""
                if key.endswith("t_over_tstar") and finite(sample) and sample > two_sigma:
                    lim, floor = sample, f", floor one energy sample = {g(sample, 2)} t*"
                inside = abs(d) <= lim
                rel = f", {100 * d / sl.mean:+.2g} %" if sl.mean != 0 else ""
                cells.append(f"{g(v)}; {'**inside**' if inside else '**outside**'} "
                             f"(Δ = {g(d, 3)}{rel}, 2σ = {g(two_sigma, 2)}{floor})")
            out.append(f"| {desc} | " + " | ".join(cells) + " |")
        out.append("")
    full_height_figure(fh, ss, os.path.join(results_dir, "full_height", "k_star_full_vs_slice.png"))


def k_star_curve(p, kref):
    e = p.energy()
    if e is None or not len(e["t"]) or not finite(kref) or kref <= 0:
        return None
    return e["t"], e["k"] / kref


def full_height_figure(fh, ss, path):
    """K*(t): the slices' mean ± 2σ band of each regime and the full runs (finished, or running with K* over
    the largest K of their reference so far)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        warn("matplotlib missing: no full-height figure")
        return
    grid = np.linspace(0.0, 150.0, 1501)
    fig, axes = plt.subplots(1, len(FULL_CASES), figsize=(6 * len(FULL_CASES), 4.2), sharey=True)
    by_values = {tuple(sorted(p.values.items())): p for p in fh.points}
    for ax, (case, regime) in zip(np.atleast_1d(axes), FULL_CASES.items()):
        if ss is not None:
            curves = []
            for p in ss.points:
                if p.finished and p.regime == regime and p.dir:
                    c = k_star_curve(p, p.m.get("k_ref", NAN))
                    if c is not None:
                        curves.append(np.interp(grid, c[0], c[1], right=np.nan))
            if len(curves) >= 2:
                a = np.array(curves)
                a = a[:, ~np.isnan(a).any(axis=0)]
                g_ok = grid[: a.shape[1]]
                m, sd = a.mean(axis=0), a.std(axis=0, ddof=1)
                ax.fill_between(g_ok, m - 2 * sd, m + 2 * sd, color="0.75", label=f"slice, mean ± 2σ ({len(curves)} seeds)")
                ax.plot(g_ok, m, color="0.35", lw=1)
        for p in fh.points:
            if p.case != case or not p.dir:
                continue
            kref = p.m.get("k_ref", NAN) if p.finished else NAN
            label = f"full, z = {p.values.get('z', '')}"
            if not finite(kref):
                want = dict(p.values)
                want.update(fh.spec["reference"] if fh.spec else {"case": "nsp-nsw-full"})
                ref = by_values.get(tuple(sorted(want.items())))
                e = ref.energy() if ref is not None and ref.dir else None
                if e is None or not len(e["k"]):
                    continue
                kref = float(np.max(e["k"]))
                label += f" (running, to t/t* = {g(float(p.energy()['t'][-1]) if p.energy() else NAN, 3)})"
            c = k_star_curve(p, kref)
            if c is not None:
                ax.plot(c[0], c[1], lw=1.2, label=label)
        ax.set_title(regime)
        ax.set_xlabel("t/t*")
        ax.set_xlim(0, 150)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    np.atleast_1d(axes)[0].set_ylabel("K* = K / K_ref")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# The statements slagdem disagrees with, each with a quantity the reading sweeps measure (per seed, from
# a point's final state at t/t* = 150 or its K(t)), the study's side of it, and the readings that could
# still move it. kind: "near" (the study gives a value: reached if |mean - value| <= tol + 2 sigma),
# "below"/"above" (the study gives a sign: reached if the mean is beyond 0 by 2 sigma).
DISAGREEMENTS = [
    ("1a", "first maximum of K at t/t* ≈ 36", [("NSP–NSW", "first_max_t_over_tstar", 1)], "near", 36.0,
     TOL_FIRST_MAX, ["tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "time_step"]),
    ("2a", "NSP–NSW: the first maximum is below the overall one (K* of the first maximum < 1)",
     [("NSP–NSW", "first_max_k_star", 1)], "below", 1.0, 0.0,
     ["tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "time_step"]),
    ("2b", "NSP–NSW: the overall maximum of K at t/t* ≈ 48", [("NSP–NSW", "k_max_t_over_tstar", 1)], "near", 48.0,
     TOL_K_MAX, ["tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "time_step"]),
    ("3a-ii", "a looser layer on the sticky wall: peak solid fraction NSP–SW − NSP–NSW < 0 (at t/t* = 150 here)",
     [("NSP–SW", "layer.peak_solid_fraction", 1), ("NSP–NSW", "layer.peak_solid_fraction", -1)], "below", 0.0,
     0.0, ["tangential_ratio", "insertion", "packing", "cohesion", "rolling", "time_step"]),
    ("3b-v", "SP–NSW deposits most uniformly: its azimuthal cv − SP–SW's < 0 (SP–SW: the next of the shipped "
     "case; at t/t* = 150 here)", [("SP–NSW", "layer.azimuthal_cv", 1), ("SP–SW", "layer.azimuthal_cv", -1)],
     "below", 0.0, 0.0, ["tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "rolling"]),
    ("4c-i", "NSP–NSW builds a thicker layer than NSP–SW: layers (h90) NSP–NSW − NSP–SW > 0 (at t/t* = 150 "
     "here; the study's statement is of the fully developed state)",
     [("NSP–NSW", "layer.layers_h90", 1), ("NSP–SW", "layer.layers_h90", -1)], "above", 0.0, 0.0,
     ["tangential_ratio", "insertion", "packing", "wall_rolling", "cohesion", "rolling", "time_step"]),
]
# what a reading study changes (for the 'remains' lists)
READING_NAMES = {"tangential_ratio": "the tangential ratio a", "insertion": "the insertion radius",
                 "packing": "the start (random or ordered)",
                 "wall_rolling": "the non-sticky wall's rolling friction", "cohesion": "the cohesion area",
                 "rolling": "the sticky walls' rolling model", "time_step": "the time step"}


def quantity_stat(points, parts):
    """Stat over seeds of sum(sign * metric of regime), the regimes of one seed paired."""
    by_seed = {}
    for p in points:
        by_seed.setdefault(p.seed, {})[p.regime] = p
    vals, seeds = [], []
    for sd in sorted(by_seed, key=fnum):
        have = by_seed[sd]
        if not all(r in have for r, _, _ in parts):
            continue
        vals.append(sum(sign * have[r].m.get(key, NAN) for r, key, sign in parts))
        seeds.append(sd)
    return Stat(vals, seeds)


def reached_text(s, kind, target, tol):
    if s.n == 0:
        return "—"
    spread = 2 * s.std if s.n >= 2 else 0.0
    if kind == "near":
        ok = abs(s.mean - target) <= tol + spread
    elif kind == "below":
        ok = s.mean < target - spread
    else:
        ok = s.mean > target + spread
    return "the study's side" + (" (one seed)" if s.n < 2 else "") if ok else "not the study's side"


def disagreements_section(studies, rows, out):
    """For every statement slagdem disagrees with: each reading's value of the statement's quantity against
    the shipped case's, whether it moves it beyond the spread and whether it reaches the study's side, and
    the readings not run yet."""
    out.append("## Disagreements: what was ruled out and what remains\n")
    out.append("For each statement the shipped slices disagree with, the quantity behind it in every reading study "
               "that has finished points (mean ± sample std over seeds; the regimes of one seed paired), set against "
               "the shipped value of the same study: **moves it** when |Δ| > 2·sqrt(σ₁² + σ₂²) (n ≥ 2 each), and "
               "whether the mean is on the study's side (for a value: within its tolerance + 2σ; for a sign: "
               "beyond 0 by 2σ). A reading that neither moves the quantity toward the study beyond the spread "
               "nor reaches its side is **ruled out** as the cause (for the values tried). The readings are at "
               "t/t* = 150, so the fully developed statements are tested there at their earlier state.\n")
    any_row = False
    for sid, claim, parts, kind, target, tol, relevant in DISAGREEMENTS:
        # (a statement given per regime, as 1a: its first row that disagrees)
        vs = [v for rid, _, _, v in rows.md if rid == sid or rid.startswith(sid + " ")]
        v = next((x for x in vs if x.startswith("disagrees") or x.startswith("opposite")), vs[0] if vs else "")
        if not v.startswith("disagrees") and not v.startswith("opposite"):
            continue
        any_row = True
        out.append(f"### {sid}: {claim}\n")
        out.append(f"Verdict on the shipped slices: {v}.\n")
        out.append("| study | value | quantity | Δ against the shipped value | on the study's side | cause? |")
        out.append("|---|---|---|---|---|---|")
        notrun = []
        ship_on_side = False
        for name in relevant:
            st = studies.get(name)
            fin = [p for p in st.points if p.finished] if st is not None and st.kind != "absent" else []
            if not fin:
                notrun.append(READING_NAMES[name] + f" (`{name}`: not run yet)")
                continue
            axis, shipped, _ = READINGS[name]
            labels = []
            for p in st.points:
                lab = p.values.get(axis)
                if lab is not None and lab not in labels:
                    labels.append(lab)
            ship = next((lab for lab in labels if same_label(lab, shipped)), None)
            s0 = quantity_stat([p for p in fin if same_label(p.values.get(axis), ship)], parts) if ship else Stat([])
            others = [lab for lab in labels if lab != ship]
            have = {p.regime for p in st.points}
            need = [r for r, _, _ in parts if r not in have]
            if need:
                continue  # (the sweep does not run a regime the quantity needs)
            if s0.n == 0 or not others:
                notrun.append(READING_NAMES[name] + f" (`{name}`: no finished seed of the shipped value yet)")
                continue
            ship_side = reached_text(s0, kind, target, tol)
            ship_on_side = ship_on_side or ship_side.startswith("the study's side")
            out.append(f"| {name} | {axis} = {ship} (shipped) | {s0.text()} | | {ship_side} | |")
            for lab in others:
                s1 = quantity_stat([p for p in fin if same_label(p.values.get(axis), lab)], parts)
                if s1.n == 0:
                    out.append(f"| {name} | {axis} = {lab} | no seed with every regime of it finished and analysed | | | |")
                    continue
                d = s1.mean - s0.mean
                toward = (abs(s1.mean - target) < abs(s0.mean - target)) if kind == "near" else (
                    d < 0 if kind == "below" else d > 0)
                if s0.n >= 2 and s1.n >= 2:
                    two_sigma = 2 * math.hypot(s0.std, s1.std)
                    moved = abs(d) > two_sigma
                    dtxt = f"{g(d, 3)} (2σ = {g(two_sigma, 2)}): " + ("**moves it**" if moved else "within the spread")
                else:
                    moved = None
                    dtxt = f"{g(d, 3)} (no spread yet: n < 2)"
                side = reached_text(s1, kind, target, tol)
                if ship_side.startswith("the study's side"):
                    cause = "— (the shipped value is on the study's side here too)"
                elif side.startswith("the study's side"):
                    cause = "could be (reaches the study's side)"
                elif moved and toward:
                    cause = "partly (toward the study, not reaching it)"
                elif moved is None:
                    cause = "open (one seed; " + ("unchanged" if d == 0 else "toward the study" if toward
                                                  else "away from the study") + ")"
                else:
                    cause = "**ruled out**" + ("" if toward else " (moves it away)" if moved else "")
                out.append(f"| {name} | {axis} = {lab} | {s1.text()} | {dtxt} | {side} | {cause} |")
        out.append("")
        if ship_on_side:
            out.append("Here the shipped case itself is on the study's side at t/t* = 150: the disagreement is one "
                       "of when (the statement is of t/t* = 100), which readings measured at 150 cannot test.\n")
        if notrun:
            out.append("Remains: " + "; ".join(notrun) + ".\n")
        else:
            out.append("Every reading study listed for it has finished points.\n")
    if not any_row:
        out.append("No statement the shipped slices disagree with (or no seed_spread data yet).\n")


def failed_status(p):
    """The sweep's status of a point that a fault stopped ("failed (exit N)"), else None."""
    status = str(p.row.get("status", "")) if p.row is not None else ""
    return status if not p.finished and status.startswith("failed") else None


def sticky_dt_section(st, ss, out):
    """SP-SW as the study ran it (cdt rolling at 1e-10 s) on a half-height sub-slice, against cdt and the shipped
    cdt_noreverse at 1e-8 s, and against the full slice's seed spread (seed_spread, cdt_noreverse, 1e-8 s). K
    over the run's own first maximum (the first maximum comes before the wall: it scales with the particle
    count, and is the K_ref of the slices, whose regimes share it)."""
    out.append("## SP–SW as the study ran it: `cdt` at Δt = 1e-10 s (sticky_dt)\n")
    if st is None or st.kind == "absent":
        out.append("not run yet (`tools/studies/reproduction/run.sh sticky_dt`)\n")
        return
    at = [36, 48, 60]
    out.append("A half-height periodic sub-slice (0.5 mm, 3,025 particles, the slice's density), to t/t* = 60: "
               "`tools/studies/reproduction/sticky_dt.yaml`. K/K₁ is K over the run's own first maximum K₁ (for "
               "the slices K₁ = K_ref). The last row is the full slice's seed spread for the shipped reading.\n")
    out.append("| run | state | first maximum t/t* | " + " | ".join(f"K/K₁ at {x}" for x in at) + " |")
    out.append("|---|---|---|" + "---|" * len(at))

    def ratios(p):
        k1, kref = p.m.get("first_max_k", NAN), p.m.get("k_ref", NAN)
        return [p.m.get(f"k_star_at_{label_t(x)}", NAN) * kref / k1 if finite(k1) and k1 > 0 else NAN for x in at]

    rows = {}
    for p in st.points:
        lab = f"rolling {p.values.get('rolling')}, Δt = {p.values.get('dt')} s, seed {p.seed}"
        if p.finished:
            r = ratios(p)
            rows[(p.values.get("rolling"), fnum(p.values.get("dt")))] = r
            out.append(f"| {lab} | finished | {g(p.m.get('first_max_t_over_tstar', NAN))} | "
                       + " | ".join(g(v) for v in r) + " |")
        else:
            state = failed_status(p) or p.state
            if failed_status(p):
                e = p.energy() if p.dir else None
                if e is not None and len(e["t"]):
                    state += f", energy rows to t/t* = {g(float(e['t'][-1]))}"
            out.append(f"| {lab} | {state} | — | " + " | ".join("—" for _ in at) + " |")
    spread = []
    if ss is not None:
        ps = [p for p in ss.points if p.finished and p.regime == "SP–SW"]
        per = [ratios(p) for p in ps]
        spread = [Stat([r[j] for r in per]) for j in range(len(at))]
        t1 = Stat([p.m.get("first_max_t_over_tstar", NAN) for p in ps])
        out.append("| full slice (6,050 particles), cdt_noreverse, Δt = 1e-8 s, seed_spread | finished | "
                   f"{t1.text()} | " + " | ".join(s_.text() for s_ in spread) + " |")
    out.append("")
    study = rows.get(("cdt", 1e-10))
    ship = rows.get(("cdt_noreverse", 1e-8))
    if study and ship and spread and all(s_.n >= 2 for s_ in spread):
        parts = []
        for j, x in enumerate(at):
            d = study[j] - ship[j]
            lim = 2 * math.sqrt(2) * spread[j].std
            parts.append(f"at {x}: Δ = {g(d, 3)} against 2·sqrt(2)·σ = {g(lim, 2)} "
                         + ("(**beyond**)" if abs(d) > lim else "(within)"))
        out.append("The study's reading (cdt, 1e-10 s) against the shipped one (cdt_noreverse, 1e-8 s), both on the "
                   "sub-slice, one seed each; the spread is the full slice's σ of one seed, times sqrt(2) for a "
                   "difference of two runs (the sub-slice's own spread, with half the particles, is likely larger "
                   "and is not measured): " + "; ".join(parts) + ".\n")


def rotational_section(ss, out):
    out.append("## Rotational energy\n")
    out.append("K* of the total kinetic energy (translational + rotational, normalised by the largest total K of "
               "NSP–NSW of the same seed) against K*_trans of the translational energy alone (normalised by the "
               "largest translational K of that run), seed_spread, mean ± sample std over seeds.\n")
    if ss is None or not any(p.finished for p in ss.points):
        out.append("not measured yet (needs finished seed_spread points)\n")
        return
    out.append("| regime | t/t* | K* (total) | K*_trans (translational) | K* − K*_trans |")
    out.append("|---|---:|---|---|---|")
    for r in REGIMES:
        for t in (48, 100, 150):
            a = seed_stats(ss, f"k_star_at_{t}")[r]
            b = seed_stats(ss, f"k_trans_star_at_{t}")[r]
            ps = sorted((p for p in ss.points if p.finished and p.regime == r), key=lambda p: fnum(p.seed))
            d = Stat([p.m.get(f"k_star_at_{t}", NAN) - p.m.get(f"k_trans_star_at_{t}", NAN) for p in ps])
            out.append(f"| {r} | {t} | {a.text()} | {b.text()} | {d.text(3)} |")
    out.append("")


def runtimes_section(studies, out):
    out.append("## Runtimes\n")
    out.append("From each finished point's summary.json. `wall_seconds` and `particle_steps_per_second` cover the "
               "run's last segment only (`steps_this_segment` steps): for a resumed run they are per-segment "
               "numbers (the sums then hold only the last segments; such points are counted in the column "
               "'resumed'). A point whose summary.json names another run and covers the whole run is a copy of "
               "that run (the finished point of another sweep with the same case, copied in): it is counted in "
               "the last column and not in the sums.\n")
    out.append("| study | points finished / total | wall s, sum | wall s, median | particle-steps/s, median | "
               "resumed (per-segment numbers) | copied from another sweep |")
    out.append("|---|---|---:|---:|---:|---:|---:|")
    for name in STUDIES:
        st = studies.get(name)
        if st is None or st.kind == "absent":
            out.append(f"| {name} | not run yet | | | | | |")
            continue
        fin = [p for p in st.points if p.finished]
        walls, rates, resumed, copied = [], [], 0, 0
        for p in fin:
            s = p.summary
            if not s:
                continue
            seg, steps = fnum(s.get("steps_this_segment")), fnum(s.get("steps"))
            is_resumed = finite(seg) and finite(steps) and seg < steps
            if s.get("name") and s.get("name") != p.name and not is_resumed:
                copied += 1
                continue
            resumed += is_resumed
            w, rt = fnum(s.get("wall_seconds")), fnum(s.get("particle_steps_per_second"))
            if finite(w):
                walls.append(w)
            if finite(rt):
                rates.append(rt)
        src = "" if st.kind == "runs" else " (committed sweep.csv: no summary.json)"
        out.append(f"| {name} | {len(fin)} / {st.total}{src} | {g(sum(walls)) if walls else '—'} | "
                   f"{g(statistics.median(walls)) if walls else '—'} | {g(statistics.median(rates), 3) if rates else '—'} | "
                   f"{resumed} | {copied} |")
    out.append("")


RULES = f"""## How the verdicts are computed

Every verdict is computed by the script from the numbers in its row. σ is the sample standard deviation over
the seeds (seed_spread: three random insertions per regime); a rule that needs a spread gives "not measured
yet (needs ≥ 2 finished seeds ...)" while fewer than two seeds of a group are finished.

- **Time of the first maximum (1a):** agrees if |mean − 36| ≤ 1 + 2σ (the study's "about" read as ±1 t*),
  else disagrees beyond the spread. The first maximum is the first sample with K > 0 that is the largest of
  every sample within ±1 t*.
- **The four regimes are one run before the impacts (1b):** the largest |K − K_NSP–NSW| / K_NSP–NSW over the
  samples (matched by step, same seed) before the first wall impact of either run minus 1 t*; agrees if it is
  ≤ {IDENTICAL_TOL:g} in every seed, else disagrees.
- **NSP–NSW (2):** 2a agrees if mean K* of the first maximum < 1 − 2σ (1.0 means the first maximum is the
  overall maximum); 2b agrees if |mean t/t* of the overall maximum − 48| ≤ 2 + 2σ; 2c agrees if
  mean + 2σ of K*(150) < 1.
- **A difference between two regimes (3a, 3c, interim 4b):** with d the difference of the means in the
  claimed direction and 2σ = 2·sqrt(σ₁² + σ₂²): agrees if d > 2σ; "same sign, within the spread" if
  0 < d ≤ 2σ; "opposite sign, within the spread" if −2σ ≤ d ≤ 0; disagrees beyond the spread if d < −2σ.
- **Highest or lowest of the four (3b):** agrees if the regime is the extreme by its mean and is separated
  from the next by more than 2·sqrt(σ₁² + σ₂²); "extreme but within the spread" otherwise; if another regime
  is the extreme: disagrees beyond the spread when that one is separated from the claimed regime by more
  than 2·sqrt(σ₁² + σ₂²), else "not the extreme, within the spread".
- **Only 2–3 layers (3b-ii):** agrees if 1.5 − 2σ ≤ mean layers_h90 ≤ 3.5 + 2σ (the study counts whole
  layers on its figures, so a count of 2 or 3 is read as 1.5 to 3.5 layers).
- **Equilibrium (4a):** the plateau of `slagdem analyze` (10 t* windows, relative drift and variation below
  5 %; t_eq its start; it reads the whole energy.csv). 4a-i/ii (sticky walls) agree if the fully_developed
  run has a plateau from t/t* ≤ {EQ_STICKY_WALL_BY:g}, else disagree. 4a-iii/iv (NSP–NSW, SP–NSW) agree if no
  run (seed_spread seeds to t/t* = 150; for seed 1 the fully_developed run when finished) has a plateau
  starting at t/t* ≤ {NOT_EQ_AT:g}, disagree if every run has one, "mixed" otherwise. 4a-v-i agrees if the
  SP–NSW fully_developed run's plateau starts later than those of the other three (no plateau: later than any).
  4a-v-ii agrees if the SP–NSW fully_developed run reaches t/t* = {SETTLE_END:g} and has no plateau that begins
  by then (none, or one found later in a run continued past {SETTLE_END:g}), disagrees if one that began by
  {SETTLE_END:g} has held {CONFIRM_PLATEAU:g} t* by the run's end, and is undecided for such a plateau held less long. A
  fully_developed point counts as finished once its plateau began {100:g} t* before its end or it reached
  t/t* = 2000 (the sweep's until_plateau rule).
- **Fully developed levels and shapes (4b, 4c):** one seed, so only the sign or threshold is tested
  ("one seed: no spread"): the equilibrium K* is the plateau mean / K_ref, or without a plateau the mean K*
  over the last {LAST_WINDOW:g} t* of the run; 4b-i compares the lower of the two non-sticky-particle levels
  with the higher of the two sticky-particle levels; 4c-i layers_h90 NSP–NSW > NSP–SW; 4c-ii the
  wall-connected particles of NSP–SW span ≤ {SINGLE_LAYER_MAX:g} layers (layers_connected); 4c-iii SP–NSW has
  the largest cluster of the four. The interim 4b rows apply the two-regime rule to seed_spread's K* at
  t/t* = 150.
- **Readings:** a change against the shipped value "moves it" when |Δ mean| > 2·sqrt(σ₁² + σ₂²), both with
  n ≥ 2; else "within the spread" (or "no spread yet" for n < 2). For the times of the maxima the
  threshold is at least one energy-sample interval (0.05 t*), the resolution of those times.

Layer metrics (in particle diameters d = 2R): layers_h90 = 1 + (h90 − d)/(√(2/3) d), h90 the distance from
the wall holding 90 % of the near-wall particles; the void fraction of the first layer is 1 − the solid
fraction of the shell 0 ≤ s < d; wall coverage is the share of the wall area shadowed by the particles
touching it; the body-force region is ρ < r′ (tools/analysis/README.md).
"""


def cell(text):
    """A markdown table cell: a '|' in the text (as in |x|) would end the cell."""
    return str(text).replace("|", "\\|")


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if (isinstance(v, float) and not math.isfinite(v)) else
                        (f"{v:.9g}" if isinstance(v, float) else v) for v in r])


def main():
    ap = argparse.ArgumentParser(description="the reproduction report of the body-force study")
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "reproduction"), help="sweep folders")
    ap.add_argument("--results", default=os.path.join(ROOT, "results", "reproduction"),
                    help="committed sweep copies and the report's folder")
    ap.add_argument("--slagdem", default=os.environ.get("SLAGDEM") or os.path.join(ROOT, "build", "dem", "slagdem"))
    ap.add_argument("--no-analyze", action="store_true", help="do not run slagdem analyze; use what exists")
    a = ap.parse_args()
    slagdem = a.slagdem if os.path.isabs(a.slagdem) or os.path.exists(a.slagdem) else os.path.join(ROOT, a.slagdem)
    analyzer = Analyzer(os.path.abspath(slagdem), not a.no_analyze)
    runs_dir, results_dir = os.path.abspath(a.runs), os.path.abspath(a.results)

    studies = {}
    try:
        for name in STUDIES:
            st = load_study(name, runs_dir, results_dir)
            studies[name] = st
            if st.kind == "absent":
                continue
            fill_metrics(st, analyzer, (st.spec or {}).get("until_plateau") or
                         ((100.0, 2000.0) if name == "fully_developed" else None))
            if name in ("seed_spread", "full_height"):  # the layers at t/t* = 100, kept beside the results
                keep = os.path.join(results_dir, name, "analysis_t100")
                # (points without their folder here: the analyses kept beside the results)
                t100_from_results(st, keep)
                if st.kind == "runs":
                    analyze_t100(st, analyzer, keep)
            if name == "seed_spread":
                pre_impact_identity(st)
    finally:
        analyzer.close()

    ss = studies.get("seed_spread")
    if ss is not None and ss.kind == "absent":
        ss = None
    fd = studies.get("fully_developed")
    if fd is not None and fd.kind == "absent":
        fd = None
    layer_state = ("t100" if ss is not None and any(getattr(p, "m100", None) for p in ss.points if p.finished)
                   else "final")

    rows = Rows()
    statements(ss, fd, layer_state, rows)

    out = ["# Reproduction report: slagdem against the LIGGGHTS body-force study\n"]
    found = []
    for name in STUDIES:
        st = studies[name]
        if st.kind == "absent":
            found.append(f"`{name}`: not run yet")
        else:
            src = "point folders" if st.kind == "runs" and st.sweep_csv is None else (
                "sweep folder" if st.kind == "runs" else "committed sweep.csv")
            found.append(f"`{name}`: {sum(p.finished for p in st.points)} of {st.total} points finished "
                         f"({relpath(st.folder)}, {src})")
    out.append(
        "This report sets each statement of the reference study (LIGGGHTS DEM of char/ash particles thrown by a "
        "swirl body force against the slag-covered wall of a gasifier, four regimes: non-sticky or sticky "
        "particles (NSP/SP) on a non-sticky or sticky wall (NSW/SW)) against what slagdem gives on the "
        "periodic slice cases (6,050 particles), with the seed-to-seed spread of three random insertions, and "
        "a verdict computed from those numbers by the rules at the end. Rows without data say what they need. "
        "Regenerate it with `/usr/bin/python3 tools/studies/reproduction/report.py` (it reads "
        f"`{relpath(runs_dir)}/<study>/` or, without it, `{relpath(results_dir)}/<study>/`, and writes this file, "
        "statements.csv and seed_spread_summary.csv). Times are t/t*, t* = sqrt(l*/a*) = 2e-4 s; "
        "K* = K / K_ref, K_ref the largest K of the NSP–NSW run of the same seed (and reading). Only finished "
        "points count.\n")
    out.append("Studies found:\n")
    out.extend(f"- {f}" for f in found)
    out.append("")
    if ss is None:
        out.append("No seed_spread data: every statement below is not measured yet.\n")
    elif ss.kind != "runs":
        out.append("No runs folder for seed_spread: the layer metrics of statement 3 are those of sweep.csv, i.e. "
                   "of the final state at t/t* = 150, not t/t* = 100.\n")
    else:
        n100 = sum(1 for p in ss.points if p.m100)
        nfin = sum(1 for p in ss.points if p.finished)
        notes = [f"{p.name}: {p.m100_note}" for p in ss.points if p.finished and not p.m100]
        out.append(f"Layer metrics of statement 3 at t/t* = 100: `slagdem analyze <point> --tstar 100` "
                   f"(`<point>/analysis_t100/`), {n100} of {nfin} finished points"
                   + (" (" + "; ".join(notes) + ")" if notes else "") + ".\n")
    if analyzer.failed:
        out.append("`slagdem analyze` failed for: " + "; ".join(analyzer.failed) + ".\n")

    out.append("## Statements\n")
    out.append("| # | statement (condensed) | slagdem (mean ± sample std, n seeds) | verdict |")
    out.append("|---|---|---|---|")
    for sid, claim, txt, v in rows.md:
        vv = v if v.startswith("not measured") else f"**{v}**"
        out.append("| " + " | ".join(cell(c) for c in (sid, claim, txt, vv)) + " |")
    out.append("")
    counts = {}
    for _, _, _, v in rows.md:
        key = "not measured yet" if v.startswith("not measured") else v.split(" (")[0]
        counts[key] = counts.get(key, 0) + 1
    out.append("Verdicts: " + ", ".join(f"{k}: {n}" for k, n in sorted(counts.items(), key=lambda kv: -kv[1])) + ".\n")

    readings_section(studies, out)
    disagreements_section(studies, rows, out)
    sticky_dt_section(studies.get("sticky_dt"), ss, out)
    full_height_section(studies.get("full_height"), ss, results_dir, out)
    rotational_section(ss, out)
    runtimes_section(studies, out)
    out.append(RULES)

    os.makedirs(results_dir, exist_ok=True)
    with open(os.path.join(results_dir, "report.md"), "w") as f:
        f.write("\n".join(out).rstrip() + "\n")
    write_csv(os.path.join(results_dir, "statements.csv"),
              ["statement", "sub_claim", "regime_or_pair", "quantity", "mean", "std", "n", "verdict"], rows.csv)

    summ = []
    if ss is not None:
        for r in REGIMES:
            for key in SUMMARY_METRICS:
                s = seed_stats(ss, key)[r]
                summ.append([r, "whole run / final state (t/t* = 150)", key, s.mean, s.std, s.n, s.min, s.max])
            for t in sorted({fnum(k[len("k_star_at_"):]) for p in ss.points for k in p.m if k.startswith("k_star_at_")}):
                for pre in ("k_star_at_", "k_trans_star_at_"):
                    key = f"{pre}{label_t(t)}"
                    s = seed_stats(ss, key)[r]
                    summ.append([r, "whole run / final state (t/t* = 150)", key, s.mean, s.std, s.n, s.min, s.max])
            for key in ANALYSIS_T100_METRICS:
                s = seed_stats(ss, key, "t100")[r]
                summ.append([r, "t/t* = 100 (analysis_t100)", key, s.mean, s.std, s.n, s.min, s.max])
    write_csv(os.path.join(results_dir, "seed_spread_summary.csv"),
              ["regime", "state", "metric", "mean", "std", "n", "min", "max"], summ)
    print(f"wrote {relpath(os.path.join(results_dir, 'report.md'))}, statements.csv, seed_spread_summary.csv"
          + (f" ({analyzer.ran} slagdem analyze runs)" if analyzer.ran else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())

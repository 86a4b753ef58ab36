"""Readers of slagdem run folders for the report figures (energy.csv, the analysis CSVs,
summary.json). numpy + csv only; columns are looked up by header name."""
import csv
import json
import os

import numpy as np

ENERGY_REQUIRED = ("step", "time", "kinetic_energy")  # t_over_tstar: only with a t* (a swirl body force)


def read_csv_columns(path, required=(), text_columns=()):
    """Read a headed CSV into {column name: numpy array}.  Columns are looked up
    by header name; every column not in text_columns must be numeric."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    if not rows:
        raise ValueError(f"{path}: empty file (no header row)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; header is {header}")
    body = rows[1:]
    for n, r in enumerate(body, start=2):
        if len(r) != len(header):
            raise ValueError(f"{path}:{n}: {len(r)} fields, header has {len(header)}")
    cols = {}
    for j, name in enumerate(header):
        values = [r[j].strip() for r in body]
        if name in text_columns:
            cols[name] = np.array(values, dtype=str)
        else:
            try:
                cols[name] = np.array(values, dtype=float)
            except ValueError as e:
                raise ValueError(f"{path}: column '{name}' is not numeric ({e})") from None
    return cols


def read_summary(run_dir):
    """summary.json as a dict ({} if the file is absent)."""
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def read_energy(run_dir):
    """energy.csv as {column: float array} (step, time, t_over_tstar, kinetic_energy, ...)."""
    e = read_csv_columns(os.path.join(run_dir, "energy.csv"), ENERGY_REQUIRED)
    if "t_over_tstar" not in e:  # a run without t*: the column is NaN here
        e["t_over_tstar"] = np.full(e["step"].shape, np.nan)
    return e


def run_name(run_dir, summary=None):
    """The run's name: summary.json 'name', else the folder name."""
    summary = read_summary(run_dir) if summary is None else summary
    return str(summary.get("name") or os.path.basename(os.path.normpath(run_dir)))


def run_labels(run_dirs, labels=None):
    """Labels for run_dirs: the given list (must match in length) or the run names."""
    if labels:
        if len(labels) != len(run_dirs):
            raise SystemExit(f"error: {len(labels)} label(s) for {len(run_dirs)} run folder(s)")
        return list(labels)
    return [run_name(d) for d in run_dirs]


def write_csv(path, header, rows):
    """A CSV with a header row; floats written with 9 significant digits."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([f"{v:.9g}" if isinstance(v, (float, np.floating)) else v for v in r])

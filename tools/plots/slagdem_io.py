"""Readers for a slagdem run folder (energy.csv, final_state.csv, summary.json,
case.resolved.yaml, particles.pvd / *.vtp).  numpy + csv only; VTK is imported
lazily by read_vtp so the plotting scripts do not need it."""
import csv
import json
import os
import re
import xml.etree.ElementTree as ET

import numpy as np

ENERGY_REQUIRED = ("step", "time", "t_over_tstar", "kinetic_energy")
STATE_REQUIRED = ("id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "material")
VTP_ARRAYS = {"id": 1, "radius": 1, "material": 1, "velocity": 3, "omega": 3}  # name -> components
VTP_TYPES = {"id": "long long", "radius": "double", "material": "int", "velocity": "double",
             "omega": "double"}  # VTK's GetDataTypeAsString() for Int64/Float64/Int32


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
    return read_csv_columns(os.path.join(run_dir, "energy.csv"), ENERGY_REQUIRED)


def read_final_state(run_dir):
    """final_state.csv as {column: array}; 'material' is a string array, 'id' int64."""
    cols = read_csv_columns(os.path.join(run_dir, "final_state.csv"), STATE_REQUIRED, ("material",))
    cols["id"] = cols["id"].astype(np.int64)
    return cols


def read_cylinder_radius(run_dir, default=0.02):
    """domain: cylinder_radius: from case.resolved.yaml (simple regex), else default."""
    path = os.path.join(run_dir, "case.resolved.yaml")
    if not os.path.exists(path):
        return default
    with open(path) as f:
        text = f.read()
    block = re.search(r"^domain:[ \t]*(?:#.*)?\n((?:[ \t]+.*\n?|[ \t]*\n)*)", text, re.M)
    if block:
        m = re.search(r"^[ \t]+cylinder_radius:[ \t]*([-+0-9.eE]+)", block.group(1), re.M)
        if m:
            return float(m.group(1))
    m = re.search(r"^domain:[ \t]*\{[^}]*cylinder_radius:[ \t]*([-+0-9.eE]+)", text, re.M)  # flow style
    return float(m.group(1)) if m else default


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


def read_pvd(path):
    """The (timestep, absolute .vtp path) entries of a ParaView collection file."""
    root = ET.parse(path).getroot()
    coll = root.find("Collection")
    if root.tag != "VTKFile" or root.get("type") != "Collection" or coll is None:
        raise ValueError(f"{path}: not a VTKFile of type Collection")
    folder = os.path.dirname(os.path.abspath(path))
    out = []
    for ds in coll.findall("DataSet"):
        if ds.get("file") is None:
            raise ValueError(f"{path}: DataSet without a file attribute")
        out.append((float(ds.get("timestep", "nan")), os.path.join(folder, ds.get("file"))))
    return out


def _vtk_messages(text):
    """One line per VTK error: 'vtkClass (0x..): message' -> 'vtkClass: message'."""
    out = []
    for chunk in re.split(r"(?:^|\n)ERROR: In [^\n]*\n", "\n" + text)[1:]:
        line = chunk.strip().splitlines()[0] if chunk.strip() else "unknown error"
        out.append(re.sub(r"^(\w+) \(0x[0-9a-fA-F]+\)", r"\1", line))
    return out


def read_vtp(path):
    """Read a .vtp with vtkXMLPolyDataReader.  Returns (polydata, errors): errors lists the
    error messages VTK reported (the reader's ErrorEvents, plus errors of helper objects such
    as the XML parser caught by a string output window); an empty list means a clean read."""
    import vtk
    if not os.path.isfile(path):
        return None, [f"file not found: {path}"]
    errors = []
    window = vtk.vtkStringOutputWindow()
    previous = vtk.vtkOutputWindow.GetInstance()
    vtk.vtkOutputWindow.SetInstance(window)
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # no duplicate on stderr
    try:
        reader = vtk.vtkXMLPolyDataReader()

        @vtk.calldata_type(vtk.VTK_STRING)
        def on_error(_obj, _event, message):
            errors.extend(_vtk_messages(str(message)) or [str(message).strip()])

        reader.AddObserver(vtk.vtkCommand.ErrorEvent, on_error)
        reader.SetFileName(path)
        reader.Update()
        errors += _vtk_messages(window.GetOutput())
        if reader.GetErrorCode() and not errors:
            errors.append(f"reader error code {reader.GetErrorCode()}")
        return reader.GetOutput(), errors
    finally:
        vtk.vtkOutputWindow.SetInstance(previous)

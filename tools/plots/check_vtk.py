#!/usr/bin/python3
"""Check slagdem particle output with VTK's own XML reader.

  check_vtk.py FILE.pvd|FILE.vtp [--expect-count N]

For a .pvd every referenced .vtp (relative to the .pvd's folder) is checked.  Each .vtp
must read without a VTK error and have: the point-data arrays id (Int64), radius (Float64),
material (Int32), velocity and omega (Float64, 3 components); as many points as id values
(and N if --expect-count); one vertex cell per point; unique ids; radius > 0; no NaN/inf.
Exit 0 with one summary line per file, or 1 with the reasons."""
import argparse
import os
import sys

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtp_io as sio  # noqa: E402


def check_vtp(path, expect_count=None):
    """(problems, summary line) for one .vtp."""
    pd, errors = sio.read_vtp(path)
    if errors:
        return [f"VTK reader: {e}" for e in errors], None
    problems = []
    n = pd.GetNumberOfPoints()
    data = pd.GetPointData()
    arrays = {}
    for name, comps in sio.VTP_ARRAYS.items():
        a = data.GetArray(name)
        if a is None:
            problems.append(f"point-data array '{name}' missing")
            continue
        if a.GetNumberOfComponents() != comps:
            problems.append(f"'{name}' has {a.GetNumberOfComponents()} components, expected {comps}")
        if a.GetDataTypeAsString() != sio.VTP_TYPES[name]:
            problems.append(f"'{name}' is of type {a.GetDataTypeAsString()}, expected {sio.VTP_TYPES[name]}")
        if a.GetNumberOfTuples() != n:
            problems.append(f"'{name}' has {a.GetNumberOfTuples()} values for {n} points")
        arrays[name] = vtk_to_numpy(a)
    if expect_count is not None and n != expect_count:
        problems.append(f"{n} points, expected {expect_count}")
    if pd.GetNumberOfVerts() != n:
        problems.append(f"{pd.GetNumberOfVerts()} vertex cells for {n} points")
    if "id" in arrays and len(np.unique(arrays["id"])) != len(arrays["id"]):
        problems.append("duplicate id values")
    if "radius" in arrays and np.any(arrays["radius"] <= 0):
        problems.append("radius <= 0")
    named = dict(arrays)
    if n:
        named["points"] = vtk_to_numpy(pd.GetPoints().GetData())
    for name, v in named.items():
        bad = int(np.count_nonzero(~np.isfinite(v)))
        if bad:
            problems.append(f"'{name}' has {bad} NaN/inf value(s)")
    speed = np.linalg.norm(arrays["velocity"], axis=1) if "velocity" in arrays and n else np.zeros(1)
    line = f"{n} points, arrays {', '.join(arrays)}, max |v| {speed.max():.4g} m/s"
    return problems, line


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file", help=".pvd collection or .vtp file")
    ap.add_argument("--expect-count", type=int, help="number of particles every file must hold")
    args = ap.parse_args(argv)

    if args.file.lower().endswith(".pvd"):
        try:
            files = [p for _, p in sio.read_pvd(args.file)]
        except Exception as e:  # unreadable XML, wrong root, ...
            print(f"FAIL {args.file}: {e}")
            return 1
        if not files:
            print(f"FAIL {args.file}: collection lists no DataSet")
            return 1
    else:
        files = [args.file]

    failed = 0
    for path in files:
        path = os.path.relpath(path)
        problems, line = check_vtp(path, args.expect_count)
        if problems:
            failed += 1
            print(f"FAIL {path}: " + "; ".join(problems))
        else:
            print(f"ok   {path}: {line}")
    if failed:
        print(f"check_vtk: {failed} of {len(files)} file(s) failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

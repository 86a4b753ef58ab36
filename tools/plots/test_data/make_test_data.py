#!/usr/bin/python3
"""Regenerate the tiny synthetic inputs in this folder (deterministic):
  vtk/particles.pvd + vtk/particles/*.vtp                  valid: ascii and appended raw binary
  vtk/broken_*.vtp                                         invalid files check_vtk.py must reject"""
import os
import struct

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def vtp_arrays(n, seed=3):
    rng = np.random.default_rng(seed)
    return dict(points=rng.uniform(-0.01, 0.01, (n, 3)), id=np.arange(n, dtype=np.int64),
                radius=np.full(n, 1e-4), material=np.zeros(n, dtype=np.int32),
                velocity=rng.uniform(-1, 1, (n, 3)), omega=rng.uniform(-5, 5, (n, 3)))


# (name, VTK type, components); "points" goes into <Points>, the rest into <PointData>
LAYOUT = [("id", "Int64", 1), ("radius", "Float64", 1), ("material", "Int32", 1),
          ("velocity", "Float64", 3), ("omega", "Float64", 3)]


def write_ascii_vtp(path, a, drop=(), npoints=None):
    n = len(a["id"])
    fmt = lambda v: " ".join(f"{x:.9g}" for x in np.ravel(v))
    da = lambda name, t, c: (f'        <DataArray type="{t}" Name="{name}" NumberOfComponents="{c}" '
                             f'format="ascii">{fmt(a[name])}</DataArray>\n')
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
                'header_type="UInt64">\n  <PolyData>\n'
                f'    <Piece NumberOfPoints="{npoints or n}" NumberOfVerts="{n}">\n'
                '      <PointData>\n')
        for name, t, c in LAYOUT:
            if name not in drop:
                f.write(da(name, t, c))
        f.write('      </PointData>\n      <Points>\n'
                f'        <DataArray type="Float64" NumberOfComponents="3" format="ascii">{fmt(a["points"])}'
                '</DataArray>\n      </Points>\n      <Verts>\n'
                f'        <DataArray type="Int64" Name="connectivity" format="ascii">{fmt(np.arange(n))}</DataArray>\n'
                f'        <DataArray type="Int64" Name="offsets" format="ascii">{fmt(np.arange(1, n + 1))}</DataArray>\n'
                '      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n')


def write_binary_vtp(path, a):
    """Appended raw binary, UInt64 block headers (what a C++ writer would produce)."""
    n = len(a["id"])
    blocks = [(name, t, c, a[name]) for name, t, c in LAYOUT]
    blocks += [("points", "Float64", 3, a["points"]),
               ("connectivity", "Int64", 1, np.arange(n, dtype=np.int64)),
               ("offsets", "Int64", 1, np.arange(1, n + 1, dtype=np.int64))]
    dtypes = {"Int64": "<i8", "Int32": "<i4", "Float64": "<f8"}
    xml, raw, off = {}, b"", 0
    for name, t, c, v in blocks:
        data = np.ascontiguousarray(v, dtype=dtypes[t]).tobytes()
        label = "" if name == "points" else f' Name="{name}"'
        xml[name] = f'<DataArray type="{t}"{label} NumberOfComponents="{c}" format="appended" offset="{off}"/>'
        raw += struct.pack("<Q", len(data)) + data
        off += 8 + len(data)
    pd = "\n".join("        " + xml[name] for name, _, _ in LAYOUT)
    with open(path, "wb") as f:
        f.write(('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
                 'header_type="UInt64">\n  <PolyData>\n'
                 f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}">\n'
                 f'      <PointData>\n{pd}\n      </PointData>\n'
                 f'      <Points>\n        {xml["points"]}\n      </Points>\n'
                 f'      <Verts>\n        {xml["connectivity"]}\n        {xml["offsets"]}\n      </Verts>\n'
                 '    </Piece>\n  </PolyData>\n  <AppendedData encoding="raw">\n   _').encode())
        f.write(raw)
        f.write(b"\n  </AppendedData>\n</VTKFile>\n")


def main():
    vdir = os.path.join(HERE, "vtk")
    os.makedirs(os.path.join(vdir, "particles"), exist_ok=True)
    a = vtp_arrays(5)
    write_ascii_vtp(os.path.join(vdir, "particles", "particles_000000.vtp"), a)
    write_binary_vtp(os.path.join(vdir, "particles", "particles_000100.vtp"), a)
    with open(os.path.join(vdir, "particles.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0">\n  <Collection>\n'
                '    <DataSet timestep="0" file="particles/particles_000000.vtp"/>\n'
                '    <DataSet timestep="0.001" file="particles/particles_000100.vtp"/>\n'
                '  </Collection>\n</VTKFile>\n')
    with open(os.path.join(vdir, "broken_truncated.vtp"), "w") as f:      # XML cut off mid-file
        f.write(open(os.path.join(vdir, "particles", "particles_000000.vtp")).read()[:700])
    raw = open(os.path.join(vdir, "particles", "particles_000100.vtp"), "rb").read()
    with open(os.path.join(vdir, "broken_truncated_binary.vtp"), "wb") as f:  # appended block cut short
        f.write(raw[:-200] + b"\n  </AppendedData>\n</VTKFile>\n")
    write_ascii_vtp(os.path.join(vdir, "broken_no_omega.vtp"), a, drop=("omega",))
    bad = dict(a, velocity=a["velocity"].copy())
    bad["velocity"][2, 1] = np.nan
    write_ascii_vtp(os.path.join(vdir, "broken_nan.vtp"), bad)
    with open(os.path.join(vdir, "broken_missing_file.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0">\n  <Collection>\n'
                '    <DataSet timestep="0" file="particles/particles_000000.vtp"/>\n'
                '    <DataSet timestep="1" file="particles/does_not_exist.vtp"/>\n'
                '  </Collection>\n</VTKFile>\n')


if __name__ == "__main__":
    main()

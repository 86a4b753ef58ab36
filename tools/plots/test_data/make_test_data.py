#!/usr/bin/python3
"""Regenerate the tiny synthetic inputs in this folder (deterministic):
  runs/<name>/{energy.csv,final_state.csv,summary.json}   four fake runs
  vtk/particles.pvd + vtk/particles/*.vtp                  valid: ascii and appended raw binary
  vtk/broken_*.vtp                                         invalid files check_vtk.py must reject"""
import json
import os
import struct

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
N = 12  # particles per run


def fake_run(name, seed, decay, peak):
    d = os.path.join(HERE, "runs", name)
    os.makedirs(d, exist_ok=True)
    rng = np.random.default_rng(seed)
    t_star, dt, steps = 0.05, 1e-5, 2000
    tt = np.linspace(0.0, 2.0, 21)                             # t/t*
    k = peak * (1 - np.exp(-tt / 0.1)) * np.exp(-decay * tt)   # rises, then decays by decades
    k[0] = 0.0
    with open(os.path.join(d, "energy.csv"), "w") as f:        # extra columns in a non-standard order
        f.write("step,time,kinetic_energy_rotational,t_over_tstar,kinetic_energy,kinetic_energy_translational\n")
        for i, (a, b) in enumerate(zip(tt, k)):
            f.write(f"{i * 100},{a * t_star:.6g},{0.1 * b:.6g},{a:.6g},{b:.6g},{0.9 * b:.6g}\n")
    r_wall = 0.02
    rad = rng.uniform(2e-4, 6e-4, N)
    phi = rng.uniform(0, 2 * np.pi, N)
    rho = r_wall - rad - rng.uniform(0, 0.3, N) ** 2 * r_wall  # most of them near the wall
    speed = rng.uniform(0, 1.5, N) * decay
    with open(os.path.join(d, "final_state.csv"), "w") as f:
        f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n")
        for i in range(N):
            x, y = rho[i] * np.cos(phi[i]), rho[i] * np.sin(phi[i])
            vx, vy = -speed[i] * np.sin(phi[i]), speed[i] * np.cos(phi[i])
            f.write(f"{i},{x:.5g},{y:.5g},{rng.uniform(0, 1e-3):.4g},{vx:.4g},{vy:.4g},0,0,0,{10 * i},"
                    f"{rad[i]:.4g},particle\n")
    summary = dict(name=name, particles=N, steps=steps, dt=dt, t_star=t_star,
                   max_kinetic_energy=float(k.max()))
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)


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
    for i, (name, decay, peak) in enumerate([("nsp-nsw", 1.0, 2e-6), ("sp-nsw", 2.0, 1.5e-6),
                                             ("nsp-sw", 3.0, 1.8e-6), ("sp-sw", 5.0, 1.2e-6)]):
        fake_run(name, 10 + i, decay, peak)
    with open(os.path.join(HERE, "runs", "sp-sw", "case.resolved.yaml"), "w") as f:
        f.write("name: sp-sw\ndomain:\n  cylinder_radius: 0.021  # m\n  z_min: 0.0\n  z_max: 0.001\n")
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

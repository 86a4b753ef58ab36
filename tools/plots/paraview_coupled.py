"""Load a coupled case in ParaView: the gas fields, the particles and the wall, on one time axis.

  pvpython tools/plots/paraview_coupled.py CASE [--time T] [--screenshot OUT.png] [--state OUT.pvsm]

CASE is a coupled case folder (cases/coupled/<regime>/<variant> after its Allrun): the gas from its
time folders (OpenFOAM reader; an empty CASE/case.foam is made for it if there is none), the
particles from CASE/dem/particles.pvd as spheres of their radius coloured by |v|, and the wall
surface CASE/dem/wall.vtp, half transparent. The gas is shown as the mid-height slice of the mesh
coloured by |U| of the gas. The particle frames are written at the gas write times, so both
readers step together in ParaView's time controls.

--time T       show the state at time T [s] (default: the last time)
--screenshot   render the view into a PNG (needs an OpenGL context: a display, or ParaView built
               for offscreen rendering)
--state        save a ParaView state file, to open the same view in the ParaView GUI
               (File > Load State)

It prints what it loaded: the times, the gas cells, the particles and the wall facets at the shown
time. Runs with ParaView 5.11's pvpython (Debian: paraview, python3-paraview).
"""
import argparse
import os
import sys

from paraview import simple as pv  # noqa: E402  (pvpython)


def load(case, time=None):
    foam = os.path.join(case, "case.foam")
    if not os.path.exists(foam):
        open(foam, "w").close()
    dem = os.path.join(case, "dem")
    for f in ("particles.pvd", "wall.vtp"):
        if not os.path.isfile(os.path.join(dem, f)):
            raise SystemExit(f"{os.path.join(dem, f)}: not found (run the case first: {case}/Allrun)")

    gas = pv.OpenFOAMReader(registrationName="gas", FileName=foam)
    gas.MeshRegions = ["internalMesh"]
    gas.CellArrays = ["U", "p", "alpha.gas"]
    particles = pv.PVDReader(registrationName="particles", FileName=os.path.join(dem, "particles.pvd"))
    wall = pv.XMLPolyDataReader(registrationName="wall", FileName=[os.path.join(dem, "wall.vtp")])

    times = sorted(set(gas.TimestepValues or []) | set(particles.TimestepValues or []))
    t = times[-1] if time is None and times else time
    scene = pv.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    if t is not None:
        scene.AnimationTime = t

    view = pv.GetActiveViewOrCreate("RenderView")
    wall.UpdatePipeline()
    wb = wall.GetDataInformation().GetBounds()
    zmid = 0.5 * (wb[4] + wb[5])
    mid = pv.Slice(registrationName="gas at mid-height", Input=gas)
    mid.SliceType = "Plane"
    mid.SliceType.Origin = [0.0, 0.0, zmid]
    mid.SliceType.Normal = [0.0, 0.0, 1.0]
    gd = pv.Show(mid, view)
    pv.ColorBy(gd, ("CELLS", "U", "Magnitude"))
    gd.SetScalarBarVisibility(view, True)

    spheres = pv.Glyph(registrationName="particles as spheres", Input=particles, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius"]
    spheres.ScaleFactor = 2.0  # the sphere source has diameter 1: scaled by the radius, x2
    spheres.GlyphMode = "All Points"
    pd = pv.Show(spheres, view)
    pv.ColorBy(pd, ("POINTS", "velocity", "Magnitude"))

    wd = pv.Show(wall, view)
    wd.Opacity = 0.3
    view.CameraPosition = [0.0, 0.0, 0.12]
    view.CameraFocalPoint = [0.0, 0.0, zmid]
    view.CameraViewUp = [0.0, 1.0, 0.0]

    for s in (gas, particles, wall, mid):
        s.UpdatePipeline(t if t is not None else 0.0)
    info = {
        "times": times,
        "time": t,
        "gas_cells": gas.GetDataInformation().GetNumberOfCells(),
        "particles": particles.GetDataInformation().GetNumberOfPoints(),
        "wall_facets": wall.GetDataInformation().GetNumberOfCells(),
        "wall_bounds": list(wall.GetDataInformation().GetBounds()),
        "particle_arrays": [particles.PointData.GetArray(k).GetName() for k in range(len(particles.PointData))],
    }
    return view, info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", help="coupled case folder (after its Allrun)")
    ap.add_argument("--time", type=float, help="time to show [s] (default: the last)")
    ap.add_argument("--screenshot", help="write the view to this PNG")
    ap.add_argument("--state", help="save a ParaView state file (.pvsm)")
    a = ap.parse_args(argv)
    case = os.path.abspath(a.case)
    if not os.path.isdir(case):
        raise SystemExit(f"{a.case}: no such case folder")
    view, info = load(case, a.time)
    print(f"times [s]: {', '.join(f'{t:.6g}' for t in info['times'])}; shown: {info['time']}")
    print(f"gas: {info['gas_cells']} cells; particles: {info['particles']} "
          f"({', '.join(info['particle_arrays'])}); wall: {info['wall_facets']} facets, bounds {info['wall_bounds']}")
    if a.state:
        pv.SaveState(a.state)
        print(f"wrote {a.state}")
    if a.screenshot:
        pv.SaveScreenshot(a.screenshot, view, ImageResolution=[1200, 1000])
        print(f"wrote {a.screenshot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

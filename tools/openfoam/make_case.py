#!/usr/bin/python3
# slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes a slagdemFoam case of the periodic cylinder slice (0/, constant/, system/).

    tools/openfoam/make_case.py --out DIR [mesh options of cylinder_mesh.py]
        [--nu 1e-5] [--rho 5] [--turbulence laminar|kEpsilon|kOmegaSST|realizableKE]
        [--swirl meanVelocity --utheta 5 [--uz 0]] | [--swirl fixedForce --force 1]
        [--dt 1e-4 --end-time 0.01 --write-interval 0.01]
        [--coupling none --drag-law SchillerNaumann --void-fraction centre
         --coupling-interval 100 --momentum-form B --alpha-min 0.3 --smoothing-length SIGMA
         --dem-case dem.yaml]
        [--alpha 1.0] [--ksl 0]

Then, in DIR:  blockMesh && slagdemFoam   (with WM_PROJECT_DIR=/usr/share/openfoam, see
solver/README.md). The gas defaults are the hot syngas of slagdem's coupled cases:
rho = 5 kg/m^3, mu = 5e-5 Pa s (nu = 1e-5 m^2/s). --alpha and --ksl write uniform fields
0/alpha.gas and 0/Ksl (without them the solver takes alpha = 1 and K_sl = 0). The DEM entries are
those of constant/couplingProperties (solver/README.md). The time step of a coupled case is its DEM
case's time.dt: --dt (deltaT) must then be --coupling-interval DEM steps of it (the solver checks).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cylinder_mesh  # noqa: E402

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    location    "{loc}";
    object      {obj};
}}
// written by tools/openfoam/make_case.py
"""


def foam_file(path, cls, obj, body):
    loc = os.path.basename(os.path.dirname(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER.format(cls=cls, loc=loc, obj=obj) + "\n" + body)


def field(path, obj, cls, dims, internal, wall):
    body = (f"dimensions      {dims};\n\ninternalField   {internal};\n\nboundaryField\n{{\n"
            f"    wall\n    {{\n{wall}    }}\n"
            "    zMin\n    {\n        type cyclic;\n    }\n"
            "    zMax\n    {\n        type cyclic;\n    }\n}\n")
    foam_file(path, cls, obj, body)


def smoothing_length(a):
    """sigma of the particle-cell Gaussian kernel: --smoothing-length, else the core's cell size h
    (the cell-scale imprint of the mesh then damped by exp(-2 pi^2 sigma^2 / h^2) ~ 3e-9)."""
    return a.smoothing_length if a.smoothing_length is not None else a.cell_size


def coupling_properties(a):
    swirl = [f"    type        {a.swirl};"]
    if a.swirl == "meanVelocity":
        swirl.append(f"    Utheta      {a.utheta:.12g};")
        if a.uz is not None:
            swirl.append(f"    Uz          {a.uz:.12g};")
        swirl.append(f"    relaxation  {a.relaxation:.12g};")
    elif a.swirl == "fixedForce":
        swirl.append(f"    force       {a.force:.12g};")
        if a.axial_force is not None:
            swirl.append(f"    axialForce  {a.axial_force:.12g};")
    return (
        f'demCase          "{a.dem_case}";   // the DEM case (YAML), relative to this case\n'
        f'demOutput        "{a.dem_output}";        // the DEM run folder (as `slagdem run --out`)\n'
        f"coupling         {a.coupling};       // none | oneWay | twoWay\n"
        f"dragLaw          {a.drag_law};  // a drag law of the coupling layer (coupling/README.md)\n"
        f"voidFraction     {a.void_fraction};     // centre | divided\n"
        f"couplingInterval {a.coupling_interval};        // DEM steps per gas step: deltaT = couplingInterval x time.dt of demCase\n"
        f"dragInterval     {a.drag_interval};        // DEM steps per drag evaluation (divides couplingInterval)\n"
        f"momentumForm     {a.momentum_form};          // A: -alpha grad(p), B: -grad(p) (Zhou et al. 2010)\n"
        f"alphaMin         {a.alpha_min:.12g};\n"
        f"smoothingLength  {smoothing_length(a):.12g};  // sigma [m] of the particle-cell kernel (0: none)\n\n"
        "swirl\n{\n" + "\n".join(swirl) + "\n}\n")


def write_case(a):
    out = a.out
    os.makedirs(out, exist_ok=True)
    text, layout = cylinder_mesh.block_mesh_dict(a.radius, a.height, a.cell_size, a.wall_grading,
                                                 a.core, a.core_bulge)
    os.makedirs(os.path.join(out, "system"), exist_ok=True)
    with open(os.path.join(out, "system", "blockMeshDict"), "w") as f:
        f.write(text)

    write_interval = a.write_interval if a.write_interval else a.end_time
    # a coupled case's time step is its DEM case's (OpenFOAM's Time and utilities still read deltaT)
    dt_note = ("   // = couplingInterval x time.dt of the DEM case (constant/couplingProperties)"
               if a.coupling != "none" else "")
    foam_file(os.path.join(out, "system", "controlDict"), "dictionary", "controlDict", f"""\
application     slagdemFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {a.end_time:.12g};
deltaT          {a.dt:.12g};{dt_note}
writeControl    adjustableRunTime;
writeInterval   {write_interval:.12g};
purgeWrite      0;
writeFormat     ascii;
writePrecision  {a.write_precision};
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
adjustTimeStep  no;
""")
    # for a parallel run (decomposePar, then slagdemFoam -parallel): the slice cut into slabs across y,
    # i.e. half-discs for 2 processes, as the DEM's azimuthal sectors; any decomposition works (the
    # coupling looks particles up across processors), this one keeps most of them local
    foam_file(os.path.join(out, "system", "decomposeParDict"), "dictionary", "decomposeParDict", f"""\
numberOfSubdomains {a.processors};
method          simple;
coeffs
{{
    n           (1 {a.processors} 1);
}}
""")
    turb_div = "Gauss limitedLinear 1" if a.turbulence != "laminar" else "Gauss linear"
    foam_file(os.path.join(out, "system", "fvSchemes"), "dictionary", "fvSchemes", f"""\
ddtSchemes      {{ default {a.ddt}; }}
gradSchemes     {{ default Gauss linear; }}
divSchemes
{{
    default                  Gauss linear;
    div(alphaPhi,U)      {a.div_u};
    div(alphaPhi,k)      {turb_div};
    div(alphaPhi,epsilon) {turb_div};
    div(alphaPhi,omega)  {turb_div};
}}
laplacianSchemes {{ default Gauss linear corrected; }}
interpolationSchemes {{ default linear; }}
snGradSchemes   {{ default corrected; }}
wallDist        {{ method meshWave; }}
""")
    foam_file(os.path.join(out, "system", "fvSolution"), "dictionary", "fvSolution", f"""\
solvers
{{
    p
    {{
        solver          GAMG;
        smoother        DIC;
        tolerance       1e-9;
        relTol          0.01;
    }}
    pFinal
    {{
        $p;
        relTol          0;
    }}
    "(U|k|epsilon|omega)"
    {{
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-10;
        relTol          0.01;
    }}
    "(U|k|epsilon|omega)Final"
    {{
        $U;
        relTol          0;
    }}
}}
PIMPLE
{{
    momentumPredictor        yes;
    nOuterCorrectors         {a.outer};
    nCorrectors              2;
    nNonOrthogonalCorrectors 1;
    pRefCell                 0;
    pRefValue                0;
}}
""")
    foam_file(os.path.join(out, "constant", "transportProperties"), "dictionary",
              "transportProperties", f"""\
transportModel  Newtonian;
nu              {a.nu:.12g};   // m^2/s (mu {a.nu * a.rho:.6g} Pa s)
rho             {a.rho:.12g};   // kg/m^3, converts K_sl to the kinematic equations
""")
    if a.turbulence == "laminar":
        turb = "simulationType  laminar;\nlaminar\n{\n    laminarModel Stokes;\n}\n"
    else:
        turb = (f"simulationType  RAS;\nRAS\n{{\n    RASModel    {a.turbulence};\n"
                "    turbulence  on;\n    printCoeffs on;\n}\n")
    foam_file(os.path.join(out, "constant", "turbulenceProperties"), "dictionary",
              "turbulenceProperties", turb)
    foam_file(os.path.join(out, "constant", "couplingProperties"), "dictionary",
              "couplingProperties", coupling_properties(a))

    zero = os.path.join(out, "0")
    field(os.path.join(zero, "U"), "U", "volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
          "        type noSlip;\n")
    field(os.path.join(zero, "p"), "p", "volScalarField", "[0 2 -2 0 0 0 0]", "uniform 0",
          "        type zeroGradient;\n")
    if a.turbulence != "laminar":
        # a turbulence intensity of 5 % of the target speed, mixing length 0.07 x diameter
        u = max(abs(a.utheta or 0.0), 1e-3)
        k = 1.5 * (0.05 * u) ** 2
        ell = 0.07 * 2 * a.radius
        eps = 0.09 ** 0.75 * k ** 1.5 / ell
        omega = eps / (0.09 * k)
        field(os.path.join(zero, "k"), "k", "volScalarField", "[0 2 -2 0 0 0 0]",
              f"uniform {k:.6g}", f"        type kqRWallFunction;\n        value uniform {k:.6g};\n")
        field(os.path.join(zero, "nut"), "nut", "volScalarField", "[0 2 -1 0 0 0 0]", "uniform 0",
              "        type nutkWallFunction;\n        value uniform 0;\n")
        if a.turbulence in ("kEpsilon", "realizableKE"):
            field(os.path.join(zero, "epsilon"), "epsilon", "volScalarField", "[0 2 -3 0 0 0 0]",
                  f"uniform {eps:.6g}",
                  f"        type epsilonWallFunction;\n        value uniform {eps:.6g};\n")
        else:
            field(os.path.join(zero, "omega"), "omega", "volScalarField", "[0 0 -1 0 0 0 0]",
                  f"uniform {omega:.6g}",
                  f"        type omegaWallFunction;\n        value uniform {omega:.6g};\n")
    if a.alpha is not None:
        field(os.path.join(zero, "alpha.gas"), "alpha.gas", "volScalarField", "[0 0 0 0 0 0 0]",
              f"uniform {a.alpha:.12g}", "        type zeroGradient;\n")
    if a.ksl is not None:
        field(os.path.join(zero, "Ksl"), "Ksl", "volScalarField", "[1 -3 -1 0 0 0 0]",
              f"uniform {a.ksl:.12g}", "        type zeroGradient;\n")
    return layout


def parser():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--radius", type=float, default=0.02)
    ap.add_argument("--height", type=float, default=1e-3)
    ap.add_argument("--cell-size", type=float, default=1e-3)
    ap.add_argument("--wall-grading", type=float, default=1.5)
    ap.add_argument("--core", type=float, default=0.4)
    ap.add_argument("--core-bulge", type=float, default=0.3)
    ap.add_argument("--particle-diameter", type=float, default=2e-4)
    ap.add_argument("--min-cell-diameters", type=float, default=3.0)
    ap.add_argument("--nu", type=float, default=1e-5)
    ap.add_argument("--rho", type=float, default=5.0)
    ap.add_argument("--turbulence", default="laminar",
                    choices=["laminar", "kEpsilon", "kOmegaSST", "realizableKE"])
    ap.add_argument("--swirl", default="meanVelocity", choices=["none", "fixedForce", "meanVelocity"])
    ap.add_argument("--utheta", type=float, default=5.0, help="target mean u_theta [m/s]")
    ap.add_argument("--uz", type=float, default=None, help="target mean u_z [m/s]")
    ap.add_argument("--relaxation", type=float, default=1.0)
    ap.add_argument("--force", type=float, default=1.0, help="fixed azimuthal force [m/s^2]")
    ap.add_argument("--axial-force", type=float, default=None)
    ap.add_argument("--dt", type=float, default=1e-4)
    ap.add_argument("--end-time", type=float, default=0.01)
    ap.add_argument("--write-interval", type=float, default=None)
    ap.add_argument("--write-precision", type=int, default=12)
    ap.add_argument("--processors", type=int, default=2, help="numberOfSubdomains of system/decomposeParDict")
    ap.add_argument("--ddt", default="Euler")
    ap.add_argument("--div-u", default="Gauss linear")
    ap.add_argument("--outer", type=int, default=1, help="PIMPLE outer correctors")
    ap.add_argument("--coupling", default="none")
    ap.add_argument("--dem-case", default="dem.yaml")
    ap.add_argument("--dem-output", default="dem", help="the DEM run folder, relative to the case")
    ap.add_argument("--drag-law", default="SchillerNaumann")
    ap.add_argument("--void-fraction", default="centre")
    ap.add_argument("--coupling-interval", type=int, default=100)
    ap.add_argument("--drag-interval", type=int, default=1)
    ap.add_argument("--momentum-form", default="B")
    ap.add_argument("--alpha-min", type=float, default=0.3)
    ap.add_argument("--smoothing-length", type=float, default=None,
                    help="sigma [m] of the particle-cell Gaussian kernel (default: --cell-size; 0: none)")
    ap.add_argument("--alpha", type=float, default=None, help="uniform gas volume fraction")
    ap.add_argument("--ksl", type=float, default=None, help="uniform K_sl [kg/(m^3 s)]")
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    if a.smoothing_length is not None and not (a.smoothing_length >= 0 and math.isfinite(a.smoothing_length)):
        print(f"make_case: --smoothing-length: expected a length >= 0 in m (0: no smoothing), got {a.smoothing_length:g}",
              file=sys.stderr)
        return 2
    try:
        layout = cylinder_mesh.layout(a.radius, a.height, a.cell_size, a.wall_grading, a.core,
                                      a.core_bulge)
    except ValueError as e:
        print(f"make_case: {e}", file=sys.stderr)
        return 2
    smallest = min(layout["wall_cell"], layout["core_cell"], layout["tangential_wall"], layout["dz"])
    limit = a.min_cell_diameters * a.particle_diameter
    if smallest < limit * (1 - 1e-9):
        print(f"make_case: the smallest cell edge {smallest:.4g} m is below {a.min_cell_diameters:g} "
              f"particle diameters ({limit:.4g} m)", file=sys.stderr)
        return 2
    write_case(a)
    print(f"make_case: wrote {a.out} ({layout['n_side']}x{layout['n_side']} core, "
          f"4 x {layout['n_side']}x{layout['n_rad']} outer, {layout['n_z']} in z)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

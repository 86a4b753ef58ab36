#!/usr/bin/env python3
# slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the coupled swirl-flow cases cases/coupled/<regime>/{quick,slice}/.

Each case is a slagdemFoam case (0/, constant/, system/ from make_case.py) with the DEM case
dem.yaml: the particles, materials, interactions and models of cases/body-force/<regime>/slice.yaml,
with body_force none (the gas drives the particles), and Allrun / Allclean. The settings of the
variants are in VARIANTS below; cases/coupled/README.md explains them.

    tools/openfoam/make_coupled_cases.py            # rewrites every case
    tools/openfoam/make_coupled_cases.py --utheta 8 --out /tmp/c --regimes nsp-nsw --variants slice
"""
import argparse
import math
import os
import re
import shutil
import stat
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import make_case  # noqa: E402

REGIMES = ["nsp-nsw", "nsp-sw", "sp-nsw", "sp-sw"]
DEM_DT = 1e-8
# the target mean azimuthal gas velocity [m/s] of each regime: the first wall impacts of its slice over
# the whole run then have the mean speed of its body-force slice case, within 10 % (calibrate_swirl.py;
# cases/coupled/README.md: Calibration of the swirl). One swirl does not serve all four.
UTHETA = {"nsp-nsw": 8.0, "nsp-sw": 16.0, "sp-nsw": 7.0, "sp-sw": 14.0}
VARIANTS = {
    # a few coupling intervals: CI
    "quick": {"interval": 100, "drag": 10, "intervals": 5, "write_every": 5, "void": "divided"},
    # research: 9e6 DEM steps (90 ms) in 9000 gas steps of 1e-5 s
    "slice": {"interval": 1000, "drag": 1000, "intervals": 9000, "write_every": 300, "void": "centre"},
}

ALLRUN = """#!/bin/sh
# Runs this coupled case: the mesh, then slagdemFoam (gas + DEM). The DEM run folder is dem/.
#   ./Allrun [--force] [-np N]
#     -np N     N processes: decomposePar (system/decomposeParDict, numberOfSubdomains set to N),
#               mpirun -np N slagdemFoam -parallel, reconstructPar
#     --force   start again from time 0 (./Allclean first) when the case has run to its end
# A case stopped before its end (a signal, a time limit) continues from its latest time and the
# DEM's checkpoint; a finished one is refused without --force, so that its results stay.
# $MPIRUN replaces "mpirun" (e.g. "srun" under SLURM); by default mpirun may place more processes
# than cores, and runs as root.
cd "$(dirname "$0")" || exit 1
NP=1
FORCE=0
while [ $# -gt 0 ]; do
    case "$1" in
        -np) NP=$2; shift 2 || { echo "Allrun: -np needs a number of processes" >&2; exit 2; } ;;
        --force) FORCE=1; shift ;;
        *) echo "Allrun: unknown argument '$1' (usage: ./Allrun [--force] [-np N])" >&2; exit 2 ;;
    esac
done
case "$NP" in
    ''|*[!0-9]*|0) echo "Allrun: -np needs a number of processes >= 1, got '$NP'" >&2; exit 2 ;;
esac
if [ -f dem/summary.json ]; then
    if [ "$FORCE" -eq 0 ]; then
        echo "Allrun: $(pwd) has run to its end (dem/summary.json); its results are kept." >&2
        echo "  To run it again from time 0: ./Allrun --force (removes them first, as ./Allclean does)." >&2
        echo "  To go further: raise endTime in system/controlDict and run the solver again (see README)." >&2
        exit 2
    fi
    ./Allclean
fi
: "${WM_PROJECT_DIR:=/usr/share/openfoam}"
: "${FOAM_ETC:=$WM_PROJECT_DIR/etc}"
export WM_PROJECT_DIR FOAM_ETC
# the solver: $SLAGDEM_FOAM, else the build of this checkout, else slagdemFoam on the PATH
SOLVER=${SLAGDEM_FOAM:-../../../../build/solver/slagdemFoam}
[ -x "$SOLVER" ] || SOLVER=slagdemFoam
command -v "$SOLVER" > /dev/null 2>&1 || {
    echo "Allrun: slagdemFoam not found: build it (tools/build.sh), install it (cmake --install), or set SLAGDEM_FOAM" >&2
    exit 2
}
# a stopped case continues: its solver log grows instead of being replaced
APPEND=0
[ -d dem ] && APPEND=1 && echo "Allrun: continuing $(pwd) from its latest time"
# runs the solver into log.slagdemFoam and shows its progress lines (Coupling: DEM step ...) here
run_logged() {
    { "$@" 2>&1; echo $? > .allrun.status; } \\
        | if [ "$APPEND" -eq 1 ]; then tee -a log.slagdemFoam; else tee log.slagdemFoam; fi \\
        | { grep --line-buffered '^Coupling: DEM step' || true; }
    read -r rc < .allrun.status; rm -f .allrun.status
    return "$rc"
}
blockMesh > log.blockMesh 2>&1 || { echo "blockMesh failed: see log.blockMesh"; exit 1; }
if [ "$NP" -eq 1 ]; then
    run_logged "$SOLVER" || { echo "slagdemFoam failed: see log.slagdemFoam"; tail -20 log.slagdemFoam; exit 1; }
else
    DICT=system/decomposeParDict
    if [ "$NP" -ne 2 ]; then  # the committed dictionary is for 2
        DICT=system/decomposeParDict.np$NP
        sed -e "s/^numberOfSubdomains .*/numberOfSubdomains $NP;/" \\
            -e "s/^\\( *n  *\\)(1 [0-9]* 1);/\\1(1 $NP 1);/" system/decomposeParDict > "$DICT"
    fi
    [ -d processor0 ] || decomposePar -force -decomposeParDict "$DICT" > log.decomposePar 2>&1 \\
        || { echo "decomposePar failed: see log.decomposePar"; exit 1; }
    if [ -z "$MPIRUN" ]; then
        MPIRUN="mpirun --oversubscribe"
        [ "$(id -u)" -eq 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
    fi
    run_logged $MPIRUN -np "$NP" "$SOLVER" -parallel -decomposeParDict "$DICT" \\
        || { echo "slagdemFoam -parallel failed: see log.slagdemFoam"; tail -20 log.slagdemFoam; exit 1; }
    reconstructPar > log.reconstructPar 2>&1 || { echo "reconstructPar failed: see log.reconstructPar"; exit 1; }
fi
tail -3 log.slagdemFoam
"""

ALLCLEAN = """#!/bin/sh
# Removes everything Allrun wrote (the mesh, the time folders, the DEM run folder, the logs).
cd "$(dirname "$0")" || exit 1
for d in [0-9]*; do [ "$d" = 0 ] || rm -rf "$d"; done
rm -rf constant/polyMesh dem log.* coupling.csv processor* system/decomposeParDict.np* case.foam VTK
"""


def body_force_tstar(case):
    """t* = sqrt(l*/a*) of a body-force case (l* = R_p, a* = (1 + a) w^2 r'), as slagdem derives it."""
    with open(case) as f:
        c = yaml.safe_load(f)
    b = c["body_force"]
    a_star = (1.0 + b["tangential_ratio"]) * b["omega"] * b["omega"] * b["cutoff_radius"]
    return math.sqrt(c["particles"]["radius"] / a_star)


def dem_yaml(regime, variant, steps):
    src = os.path.join(ROOT, "cases", "body-force", regime, "slice.yaml")
    with open(src) as f:
        text = f.read()
    tstar = body_force_tstar(src)
    body = text.split("\nname:", 1)[1]
    body = "name:" + body
    body = re.sub(r"^name: .*$", f"name: {regime}-coupled-{variant}", body, count=1, flags=re.M)
    body = re.sub(r"^body_force: .*$", "body_force: {type: none}   # the swirling gas drives the particles",
                  body, count=1, flags=re.M)
    body = re.sub(r"^time: .*$", f"time: {{dt: {DEM_DT:g}, steps: {steps}, t_star: {tstar!r}}}   # the gas run (endTime) "
                  "decides the end; t*: the body-force case's, for t/t* and the analyses", body, count=1, flags=re.M)
    body = re.sub(r"^output: .*$", "output: {energy_every: 1000, frame_every_tstar: 0, checkpoint_every_tstar: 0}"
                  "   # frames at the start and end, checkpoints at the gas write times",
                  body, count=1, flags=re.M)
    head = (f"# {regime.upper()} regime, coupled swirl flow ({variant}): the particles, materials, interactions\n"
            f"# and models of cases/body-force/{regime}/slice.yaml, without the body force.\n"
            "# Generated by tools/openfoam/make_coupled_cases.py.\n")
    return head + body


def write(out, regime, variant, utheta):
    v = VARIANTS[variant]
    dt_gas = v["interval"] * DEM_DT
    end = v["intervals"] * dt_gas
    shutil.rmtree(out, ignore_errors=True)
    args = ["--out", out, "--radius", "0.02", "--height", "1e-3", "--cell-size", "1e-3",
            "--wall-grading", "1.5", "--nu", "1e-5", "--rho", "5", "--turbulence", "kOmegaSST",
            "--swirl", "meanVelocity", "--utheta", f"{utheta:g}", "--dt", f"{dt_gas:.12g}",
            "--end-time", f"{end:.12g}", "--write-interval", f"{v['write_every'] * dt_gas:.12g}",
            "--div-u", "Gauss linearUpwind grad(U)",
            "--coupling", "twoWay", "--dem-case", "dem.yaml", "--dem-output", "dem",
            "--drag-law", "DiFelice", "--void-fraction", v["void"],
            "--coupling-interval", str(v["interval"]), "--drag-interval", str(v["drag"]),
            "--momentum-form", "B", "--alpha-min", "0.3", "--write-precision", "17"]
    if make_case.main(args) != 0:
        raise SystemExit(f"make_case failed for {out}")
    with open(os.path.join(out, "dem.yaml"), "w") as f:
        f.write(dem_yaml(regime, variant, v["interval"] * v["intervals"]))
    for name, text in (("Allrun", ALLRUN), ("Allclean", ALLCLEAN)):
        p = os.path.join(out, name)
        with open(p, "w") as f:
            f.write(text)
        os.chmod(p, os.stat(p).st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "cases", "coupled"))
    ap.add_argument("--utheta", type=float, default=None,
                    help="target <u_theta> [m/s] of every case written (default: each regime's, UTHETA)")
    ap.add_argument("--regimes", nargs="*", default=REGIMES)
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS))
    a = ap.parse_args(argv)
    for r in a.regimes:
        for v in a.variants:
            write(os.path.join(a.out, r, v), r, v, UTHETA[r] if a.utheta is None else a.utheta)
    return 0


if __name__ == "__main__":
    sys.exit(main())

# slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of the coupled runs (slagdemFoam + the slagdem DEM) on the quick cases of cases/coupled/.

Environment as test_slagdemfoam.py: SLAGDEM_FOAM, SLAGDEM_SOURCE, SLAGDEM_WORK, WM_PROJECT_DIR.

- Quick: each regime's quick case, generated as cases/coupled/ is (tools/openfoam/make_coupled_cases.py),
  runs with its Allrun and writes the gas fields and the DEM run folder; over every coupling interval
  the momentum the particles received (measured by the DEM bridge from the kicks it applied) and the
  one the gas received (sum_c V_c K_c (U_s,c - u_c) dt_g) cancel to 1e-8 of the gas's; for the last
  interval the gas's sum is recomputed here from the written fields Ksl, Us, U and cell volumes.
- VoidFraction: sum_c (1 - alpha_c) V_c from the written alpha.gas and cell volumes equals the
  particles' volume sum 4/3 pi r^3 (from final_state.csv) to 1e-10, for centre and divided.
- OneWay: the gas of a one-way run is the gas of an uncoupled run (the same fields, digit for digit),
  and the particles are dragged.
- Parallel: each quick case decomposed on 2 processes (gas and DEM) gives the serial run's gas fields
  and particles (see the class for the tolerances and why).
- Restart: a coupled run continued from a gas write time is byte for byte the run that never stopped
  (one and two processes); a DEM folder that does not match the gas's start time is refused.
- BadDemInput: a DEM case that does not fit the mesh, or is invalid, stops the solver before its
  first step with a FatalIOError naming the entry.
"""
import csv
import glob
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import unittest

SOURCE = os.environ.get("SLAGDEM_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tools", "openfoam"))
import foam_fields  # noqa: E402
import make_coupled_cases  # noqa: E402

FOAM = os.environ.get("SLAGDEM_FOAM", "slagdemFoam")
WORK = os.path.join(os.environ.get("SLAGDEM_WORK", "/tmp/slagdemFoam-tests"), "coupled")
QUICK = make_coupled_cases.VARIANTS["quick"]
DT_GAS = QUICK["interval"] * make_coupled_cases.DEM_DT
END_TIME = f"{QUICK['intervals'] * DT_GAS:g}"
PROGRESS = re.compile(r"^Coupling: DEM step (\d+) of (\d+) \(([\d.]+) %\), t = \S+ s, \|P \+ G\|/\|G\| \S+, "
                      r"min alpha \S+, K \S+ J, impacts \d+; .* elapsed, (done|.* left)$")


MPIRUN = os.environ.get("MPIRUN", "mpirun --oversubscribe")  # Allrun -np uses $MPIRUN


def run(cmd, cwd, check=True):
    env = dict(os.environ, SLAGDEM_FOAM=FOAM, MPIRUN=MPIRUN)
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       stdin=subprocess.DEVNULL, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed in {cwd} (exit {p.returncode}):\n" + p.stdout[-3000:])
    return p


def case_files_only(folder, names):
    """copytree's ignore: what Allrun writes into a case (a run of the case in the source tree must
    not change what the tests see): the time folders but 0, the mesh, dem/, logs, processor*/."""
    if os.path.basename(folder) == "constant":
        return {n for n in names if n == "polyMesh"}
    if os.path.basename(folder) == "system":
        return {n for n in names if n.startswith("decomposeParDict.np")}
    if not os.path.isfile(os.path.join(folder, "Allrun")):
        return set()
    return {n for n in names if n in ("dem", "coupling.csv", "case.foam", "VTK") or n.startswith(("log.", "processor"))
            or (n != "0" and re.fullmatch(r"[0-9.e+-]+", n))}


def quick_case(regime, name=None, edit=None):
    """A fresh copy of the committed quick case cases/coupled/<regime>/quick, optionally edited."""
    d = os.path.join(WORK, name or regime)
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(os.path.join(SOURCE, "cases", "coupled", regime, "quick"), d, symlinks=True,
                    ignore=case_files_only)
    if edit:
        edit(d)
    return d


def set_entry(d, key, value):
    path = os.path.join(d, "constant", "couplingProperties")
    with open(path) as f:
        text = f.read()
    new = re.sub(rf"^{key}\s+[^;]*;", f"{key} {value};", text, count=1, flags=re.M)
    assert new != text, key
    with open(path, "w") as f:
        f.write(new)


def vec(text):
    return [float(x) for x in text.split()]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def balance_lines(d):
    """(DEM step, momentum the particles received, momentum the gas received) of every coupling
    interval, from the case's coupling.csv (full precision)."""
    with open(os.path.join(d, "coupling.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return [(int(r["step"]), [float(r[f"particles_p{c}"]) for c in "xyz"], [float(r[f"gas_p{c}"]) for c in "xyz"])
            for r in rows]


def cell_volumes(d, time):
    run(["postProcess", "-func", "writeCellVolumes", "-time", time], d)
    return foam_fields.read_internal(os.path.join(d, time, "V"))


def particle_volume(d):
    with open(os.path.join(d, "dem", "final_state.csv")) as f:
        return sum(4.0 / 3.0 * math.pi * float(r["radius"]) ** 3 for r in csv.DictReader(f))


class Quick(unittest.TestCase):
    """Each regime's quick case runs, writes its outputs and conserves momentum per interval."""

    def check_regime(self, regime):
        d = quick_case(regime)
        run([os.path.join(d, "Allrun")], d)
        # the gas fields, as OpenFOAM writes them
        for field in ("U", "p", "alpha.gas", "Ksl", "Us", "k", "omega", "nut"):
            self.assertTrue(os.path.isfile(os.path.join(d, END_TIME, field)), field)
        # the DEM run folder, as `slagdem run` writes it
        dem = os.path.join(d, "dem")
        steps = QUICK["interval"] * QUICK["intervals"]
        for f in ("case.resolved.yaml", "energy.csv", "final_state.csv", "particles.pvd",
                  "summary.json", "wall_impacts.csv"):
            self.assertTrue(os.path.isfile(os.path.join(dem, f)), f)
        frames = glob.glob(os.path.join(dem, "particles", "*.vtp"))
        self.assertEqual([os.path.basename(f) for f in frames], [f"frame-{steps:012d}.vtp"])
        with open(os.path.join(dem, "particles.pvd")) as f:
            self.assertIn(f"particles/frame-{steps:012d}.vtp", f.read())
        self.assertTrue(glob.glob(os.path.join(dem, "checkpoints", "*.ckpt")))
        with open(os.path.join(dem, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["steps"], steps)
        self.assertEqual(summary["particles"], 6050)
        with open(os.path.join(dem, "final_state.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 6050)
        # the gas swirls the particles: they move azimuthally, counter-clockwise like the gas
        lz = sum(float(r["x"]) * float(r["vy"]) - float(r["y"]) * float(r["vx"]) for r in rows)
        self.assertGreater(lz, 0.0)

        # the log: short progress lines (the first and the last interval at least), never the
        # 17-digit vectors; the last one at 100 %
        with open(os.path.join(d, "log.slagdemFoam")) as f:
            log = f.read().splitlines()
        progress = [PROGRESS.match(l) for l in log if l.startswith("Coupling: DEM step")]
        self.assertTrue(progress and all(progress), "every 'Coupling: DEM step' line is a progress line")
        self.assertLessEqual(max(len(l) for l in log if l.startswith("Coupling: DEM step")), 200)
        self.assertEqual(int(progress[0].group(1)), QUICK["interval"])
        last = progress[-1]
        self.assertEqual((int(last.group(1)), int(last.group(2)), last.group(3), last.group(4)),
                         (steps, steps, "100.0", "done"))
        # momentum over every interval: what the particles received = - what the gas received
        lines = balance_lines(d)
        self.assertEqual([s for s, _, _ in lines], [QUICK["interval"] * (k + 1) for k in range(QUICK["intervals"])])
        worst = 0.0
        for _, P, G in lines:
            self.assertGreater(norm(G), 0.0)
            worst = max(worst, norm([p + g for p, g in zip(P, G)]) / norm(G))
        # the last interval's gas side recomputed from the written fields (17 digits)
        V = cell_volumes(d, END_TIME)
        n = len(V)
        K = foam_fields.read_internal(os.path.join(d, END_TIME, "Ksl"), n)
        Us = foam_fields.read_internal(os.path.join(d, END_TIME, "Us"), n)
        U = foam_fields.read_internal(os.path.join(d, END_TIME, "U"), n)
        G = [sum(v * k * (us[i] - u[i]) * DT_GAS for v, k, us, u in zip(V, K, Us, U) if k > 0) for i in range(3)]
        P = lines[-1][1]
        fields = norm([p + g for p, g in zip(P, G)]) / norm(G)
        print(f"{regime}: {len(lines)} intervals, worst |P + G|/|G| {worst:.2e} (log), "
              f"last interval from the written fields {fields:.2e}")
        self.assertLess(worst, 1e-8)
        self.assertLess(fields, 1e-8)

    def test_committed_cases_are_the_generated_ones(self):
        out = os.path.join(WORK, "generated")
        shutil.rmtree(out, ignore_errors=True)
        make_coupled_cases.main(["--out", out])
        for regime in make_coupled_cases.REGIMES:
            for variant in make_coupled_cases.VARIANTS:
                gen = os.path.join(out, regime, variant)
                committed = os.path.join(SOURCE, "cases", "coupled", regime, variant)
                for root, _, files in os.walk(gen):
                    for f in files:
                        rel = os.path.relpath(os.path.join(root, f), gen)
                        with open(os.path.join(gen, rel)) as a, open(os.path.join(committed, rel)) as b:
                            self.assertEqual(a.read(), b.read(), f"{regime}/{variant}/{rel}")

    def test_nsp_nsw(self):
        self.check_regime("nsp-nsw")

    def test_nsp_sw(self):
        self.check_regime("nsp-sw")

    def test_sp_nsw(self):
        self.check_regime("sp-nsw")

    def test_sp_sw(self):
        self.check_regime("sp-sw")

    def test_gas_step_is_the_dem_cases(self):
        """The gas runs with couplingInterval x time.dt of the DEM case: a deltaT in system/controlDict
        that is that value to round-off gives the run of the exact one, byte for byte."""
        exact = quick_case("nsp-nsw", "dt-exact")
        rounded = quick_case("nsp-nsw", "dt-rounded", lambda d: set_control(d, deltaT="1.0000000001e-06"))
        for d in (exact, rounded):
            run([os.path.join(d, "Allrun")], d)
        for f in ("U", "p", "alpha.gas", "Ksl", "Us", "uniform/time"):
            with open(os.path.join(exact, END_TIME, f), "rb") as a, open(os.path.join(rounded, END_TIME, f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        for f in ("energy.csv", "final_state.csv"):
            with open(os.path.join(exact, "dem", f), "rb") as a, open(os.path.join(rounded, "dem", f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)


def tighten_solvers(d, tolerance="1e-13"):
    """Linear solvers converged to round-off (absolute tolerance, relTol 0 everywhere)."""
    path = os.path.join(d, "system", "fvSolution")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"tolerance\s+[^;]*;", f"tolerance {tolerance}; maxIter 2000;", text)
    text = re.sub(r"relTol\s+[^;]*;", "relTol 0;", text)
    with open(path, "w") as f:
        f.write(text)


def relative_l2(a, b):
    """|a - b| / |a| over every component of two equally long lists of numbers or tuples."""
    flat = lambda v: [x for t in v for x in (t if isinstance(t, tuple) else (t,))]  # noqa: E731
    fa, fb = flat(a), flat(b)
    assert len(fa) == len(fb)
    den = math.sqrt(sum(x * x for x in fa))
    num = math.sqrt(sum((x - y) ** 2 for x, y in zip(fa, fb)))
    return num / den if den > 0 else num


def final_state(d):
    with open(os.path.join(d, "dem", "final_state.csv")) as f:
        return list(csv.DictReader(f))


def energies(d):
    with open(os.path.join(d, "dem", "energy.csv")) as f:
        return [(int(r["step"]), float(r["kinetic_energy"])) for r in csv.DictReader(f)]


class Parallel(unittest.TestCase):
    """The decomposed quick case on 2 processes (Allrun -np 2: decomposePar, slagdemFoam -parallel with
    the DEM in azimuthal sectors on the same processes, reconstructPar) against the serial run.

    With the linear solvers converged to round-off (tighten_solvers) every difference left is that of
    the order of floating-point sums (measured: gas U 1e-13, particle velocities 3e-14, positions 3e-18
    relative L2): the tolerance 1e-9 catches a particle lost, counted twice or kicked on the wrong
    process. With the shipped solver settings (tolerance 1e-9/1e-10, relTol 0.01) the processor-wise
    preconditioners converge to another point within the tolerance (measured 1.1e-7 on U and the particle
    velocities): they must agree to 1e-5.
    """

    def pair(self, regime, edit=None, end=END_TIME):
        ser = quick_case(regime, f"{regime}-serial", edit)
        par = quick_case(regime, f"{regime}-np2", edit)
        run([os.path.join(ser, "Allrun")], ser)
        run([os.path.join(par, "Allrun"), "-np", "2"], par)
        with open(os.path.join(par, "log.slagdemFoam")) as f:
            self.assertIn("DEM and gas on 2 processes", f.read())
        self.assertTrue(os.path.isdir(os.path.join(par, "processor1", end)))
        return ser, par

    def compare(self, regime, ser, par, tol, intervals=QUICK["intervals"], end=END_TIME):
        n = len(foam_fields.read_internal(os.path.join(ser, end, "p")))
        worst = {}
        for field in ("U", "p", "alpha.gas", "Ksl", "Us"):
            a = foam_fields.read_internal(os.path.join(ser, end, field), n)
            b = foam_fields.read_internal(os.path.join(par, end, field), n)
            worst[field] = relative_l2(a, b)
        A, B = final_state(ser), final_state(par)
        # every particle exactly once, in id order, on both
        self.assertEqual([r["id"] for r in A], [r["id"] for r in B])
        self.assertEqual(len(A), 6050)
        for name, cols in (("x", ("x", "y", "z")), ("v", ("vx", "vy", "vz"))):
            worst[name] = relative_l2([tuple(float(r[c]) for c in cols) for r in A],
                                      [tuple(float(r[c]) for c in cols) for r in B])
        ea, eb = energies(ser), energies(par)
        self.assertEqual([s for s, _ in ea], [s for s, _ in eb])
        worst["K"] = max(abs(a - b) / a for (_, a), (_, b) in zip(ea, eb) if a > 0)
        print(f"{regime}: serial vs 2 processes, relative L2 " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
        for k, v in worst.items():
            # the pressure is defined up to its level, fixed at one reference cell: it carries the
            # most of the solver's residual
            self.assertLess(v, 100 * tol if k == "p" else tol, k)
        # the exchange stays balanced on 2 processes
        lines = balance_lines(par)
        self.assertEqual(len(lines), intervals)
        for _, P, G in lines:
            self.assertLess(norm([p + g for p, g in zip(P, G)]) / norm(G), 1e-8)

    def check_converged(self, regime):
        ser, par = self.pair(regime, tighten_solvers)
        self.compare(regime, ser, par, 1e-9)

    def test_nsp_nsw(self):
        self.check_converged("nsp-nsw")

    def test_nsp_sw(self):
        self.check_converged("nsp-sw")

    def test_sp_nsw(self):
        self.check_converged("sp-nsw")

    def test_sp_sw(self):
        self.check_converged("sp-sw")

    def test_moving_particles(self):
        """Particles that collide and cross between the DEM's sectors inside the coupling intervals.

        SP-SW's particles (cohesive, friction 5e3: the tangential histories matter), started from the
        quick case's positions with a solid-body rotation of 2000 rad/s about the axis (10 m/s at the
        insertion radius) plus random velocities of 1 m/s (seeded), for 10 intervals of 100 DEM steps:
        the neighbour lists are rebuilt and particles change process in the middle of intervals."""
        base = quick_case("sp-sw", "moving-base")
        run([os.path.join(base, "Allrun")], base)
        rng = random.Random(7)
        rows = final_state(base)
        start = os.path.join(WORK, "moving-start.csv")
        with open(start, "w") as f:
            f.write(",".join(rows[0].keys()) + "\n")
            for r in rows:
                x, y = float(r["x"]), float(r["y"])
                r["vx"] = repr(-2000.0 * y + rng.uniform(-1, 1))
                r["vy"] = repr(2000.0 * x + rng.uniform(-1, 1))
                r["vz"] = repr(rng.uniform(-1, 1))
                f.write(",".join(r.values()) + "\n")
        intervals = 10
        end = f"{intervals * DT_GAS:g}"

        def edit(d):
            tighten_solvers(d)
            with open(os.path.join(d, "dem.yaml")) as f:
                text = f.read()
            text = re.sub(r"insertion:\n(    .*\n)+", f"insertion: {{type: file, path: {start}}}\n", text)
            text = re.sub(r"steps: \d+", f"steps: {intervals * QUICK['interval']}", text)
            text = re.sub(r"energy_every: \d+", "energy_every: 100", text)
            with open(os.path.join(d, "dem.yaml"), "w") as f:
                f.write(text)
            path = os.path.join(d, "system", "controlDict")
            with open(path) as f:
                text = f.read()
            text = re.sub(r"^endTime .*$", f"endTime {end};", text, flags=re.M)
            text = re.sub(r"^writeInterval .*$", f"writeInterval {end};", text, flags=re.M)
            with open(path, "w") as f:
                f.write(text)

        ser, par = self.pair("sp-sw", edit, end)
        with open(os.path.join(par, "dem", "summary.json")) as f:
            summary = json.load(f)
        migrated = summary.get("migrations_this_segment", 0)
        with open(os.path.join(ser, "dem", "energy.csv")) as f:
            contacts = [int(r["pair_contacts"]) for r in csv.DictReader(f)]
        print(f"moving particles: {migrated} migrations, up to {max(contacts)} pair contacts")
        self.assertGreater(max(contacts), 100)
        self.assertGreater(migrated, 100)
        self.compare("sp-sw (moving particles)", ser, par, 1e-9, intervals, end)

    def test_restart(self):
        Restart.runs(self, 2)

    def test_shipped_solver_settings(self):
        ser, par = self.pair("nsp-nsw")
        self.compare("nsp-nsw (shipped solver settings)", ser, par, 1e-5)


def set_control(d, **entries):
    path = os.path.join(d, "system", "controlDict")
    with open(path) as f:
        text = f.read()
    for k, v in entries.items():
        text = re.sub(rf"^{k} .*$", f"{k} {v};", text, count=1, flags=re.M)
    with open(path, "w") as f:
        f.write(text)


def set_energy_every(d, n):
    path = os.path.join(d, "dem.yaml")
    with open(path) as f:
        text = f.read()
    new = re.sub(r"energy_every: [0-9]+", f"energy_every: {n}", text, count=1)
    assert new != text
    with open(path, "w") as f:
        f.write(new)


def energy_steps(d):
    with open(os.path.join(d, "dem", "energy.csv")) as f:
        return [int(line.split(",", 1)[0]) for line in f.read().splitlines()[1:]]


class Restart(unittest.TestCase):
    """A coupled run continued from a gas write time (startFrom latestTime; the DEM from its checkpoint
    of that time) is the run that never stopped: 10 intervals straight against 5 + 5, every gas field
    of the last time and every DEM output (energy.csv, final_state.csv, wall_impacts.csv, the frames,
    particles.pvd) byte for byte, on one process (here) and on two (Parallel.test_restart: the
    continuation on the decomposed case)."""

    def runs(self, np, energy_every=None):
        tag = f"np{np}" + (f"-e{energy_every}" if energy_every else "")
        full = quick_case("sp-sw", f"restart-full-{tag}")
        half = quick_case("sp-sw", f"restart-half-{tag}")
        for d in (full, half):
            set_control(d, endTime="1e-05", writeInterval="5e-06")
            if energy_every:
                set_energy_every(d, energy_every)
        np_args = ["-np", str(np)] if np > 1 else []
        run([os.path.join(full, "Allrun")] + np_args, full)
        set_control(half, endTime="5e-06")
        run([os.path.join(half, "Allrun")] + np_args, half)
        set_control(half, endTime="1e-05")
        cmd = [FOAM] if np == 1 else MPIRUN.split() + ["-np", str(np), FOAM, "-parallel"]
        p = run(cmd, half)
        self.assertIn("Continuing the DEM run folder", p.stdout)
        self.assertIn("from its checkpoint at DEM step 500", p.stdout)
        if np > 1:
            run(["reconstructPar", "-latestTime"], half)
        for f in ("U", "p", "phi", "k", "omega", "nut", "alpha.gas", "Ksl", "Us", "uniform/swirlDrive"):
            with open(os.path.join(full, "1e-05", f), "rb") as a, open(os.path.join(half, "1e-05", f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        names = ["energy.csv", "final_state.csv", "wall_impacts.csv", "particles.pvd"]
        frames = sorted(os.listdir(os.path.join(full, "dem", "particles")))
        self.assertEqual(frames, ["frame-000000000500.vtp", "frame-000000001000.vtp"])
        self.assertEqual(sorted(os.listdir(os.path.join(half, "dem", "particles"))), frames)
        for f in names + [os.path.join("particles", n) for n in frames]:
            with open(os.path.join(full, "dem", f), "rb") as a, open(os.path.join(half, "dem", f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        for d in (full, half):  # one row per step, the last one included
            steps = energy_steps(d)
            self.assertEqual(len(steps), len(set(steps)), f"{d}/dem/energy.csv repeats a step")
            self.assertEqual(steps[-1], 1000)
        return full

    def test_one_process(self):
        self.runs(1)

    def test_energy_row_every_interval(self):
        """energy_every = the coupling interval (as the slice cases have it): a row at every interval's
        end, before its kick, and one only at the end of each segment too."""
        full = self.runs(1, energy_every=100)
        self.assertEqual(energy_steps(full), list(range(0, 1001, 100)))

    def test_dem_checkpoint_of_another_time(self):
        """The DEM folder's newest checkpoint is not at the gas's start time: stop, naming demOutput."""
        d = quick_case("sp-sw", "restart-mismatch")
        set_control(d, endTime="1e-05", writeInterval="5e-06")
        run([os.path.join(d, "Allrun")], d)
        shutil.copytree(os.path.join(d, "1e-05"), os.path.join(d, "2e-05"))  # a gas time the DEM never reached
        set_control(d, endTime="3e-05")
        p = run([FOAM], d, check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("FOAM FATAL IO ERROR", p.stdout)
        self.assertIn("entry 'demOutput'", p.stdout)
        self.assertIn("is at DEM step 1000", p.stdout)

    def test_allrun_keeps_a_finished_case(self):
        """Allrun on a case that has run to its end refuses (exit 2) and changes nothing; --force runs
        it again from time 0."""
        d = quick_case("nsp-sw", "allrun-again")
        run([os.path.join(d, "Allrun")], d)
        kept = {f: open(os.path.join(d, f), "rb").read() for f in ("log.slagdemFoam", "dem/energy.csv", "dem/summary.json")}
        p = run([os.path.join(d, "Allrun")], d, check=False)
        self.assertEqual(p.returncode, 2, p.stdout)
        self.assertIn("has run to its end", p.stdout)
        self.assertIn("./Allrun --force", p.stdout)
        for f, text in kept.items():
            self.assertEqual(open(os.path.join(d, f), "rb").read(), text, f)
        p = run([os.path.join(d, "Allrun"), "--force"], d)
        self.assertNotIn("continuing", p.stdout)
        with open(os.path.join(d, "dem", "energy.csv"), "rb") as f:
            self.assertEqual(f.read(), kept["dem/energy.csv"])  # the same run again, from time 0

    def test_case_copies_leave_run_outputs_behind(self):
        """What Allrun writes into a case in the source tree does not reach the tests' copies."""
        src = os.path.join(WORK, "outputs-in-tree")
        shutil.rmtree(src, ignore_errors=True)
        for sub in ("0", "1e-05", "constant/polyMesh", "dem/particles", "processor0", "system"):
            os.makedirs(os.path.join(src, sub))
        for f in ("Allrun", "log.slagdemFoam", "0/U", "constant/couplingProperties", "system/controlDict",
                  "system/decomposeParDict.np3", "dem/energy.csv"):
            open(os.path.join(src, f), "w").close()
        dst = src + "-copy"
        shutil.rmtree(dst, ignore_errors=True)
        shutil.copytree(src, dst, ignore=case_files_only)
        got = sorted(os.path.relpath(os.path.join(r, f), dst) for r, _, fs in os.walk(dst) for f in fs)
        self.assertEqual(got, ["0/U", "Allrun", "constant/couplingProperties", "system/controlDict"])

    def test_no_dem_folder(self):
        d = quick_case("sp-sw", "restart-no-dem")
        set_control(d, endTime="1e-05", writeInterval="5e-06")
        run([os.path.join(d, "Allrun")], d)
        shutil.rmtree(os.path.join(d, "dem"))
        set_control(d, endTime="2e-05")
        p = run([FOAM], d, check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("entry 'demOutput'", p.stdout)
        self.assertIn("cannot be continued", p.stdout)


def write_axial_state(path, n=1500, seed=11):
    """n particles of radius 1e-4 m inside rho < 12 mm of the 1 mm periodic slice, apart from each
    other, all moving along the axis at 0.5 m/s."""
    rng = random.Random(seed)
    pts = []
    while len(pts) < n:
        rho, phi, z = 0.012 * math.sqrt(rng.random()), rng.uniform(0, 2 * math.pi), rng.uniform(0, 0.001)
        p = (rho * math.cos(phi), rho * math.sin(phi), z)
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + min(abs(p[2] - q[2]), 0.001 - abs(p[2] - q[2])) ** 2 > 4.4e-8
               for q in pts):
            pts.append(p)
    with open(path, "w") as f:
        f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n")
        for k, p in enumerate(pts):
            f.write(f"{k + 1},{p[0]!r},{p[1]!r},{p[2]!r},0,0,0.5,0,0,0,0.0001,particle\n")


class MomentumConservation(unittest.TestCase):
    """An independent momentum test. A closed system: the periodic slice with a slip wall for the gas
    and frictionless particle-wall contacts, no swirl drive, laminar gas, the linear solvers converged
    to round-off. Its only axial force is the exchange between gas and particles (the wall pushes
    radially, the pressure's axial force cancels over the periodic faces). The particles start moving
    along the axis through gas at rest. The total axial momentum, the gas's from its own written fields
    (rho_g sum alpha U_z V over the cells) and the particles' from their own state (sum m v_z of the
    DEM frames), is compared at every gas write time with the start: what the gas gained must be what
    the particles lost, to 1e-6 of it (a dropped exchange term in the gas equation gives 1, a flipped
    one 2)."""

    def test_axial_momentum_of_gas_and_particles(self):
        def edit(d):
            for path, old, new in (
                    ("0/U", "type noSlip;", "type slip;"),
                    ("constant/turbulenceProperties", "simulationType  RAS;", "simulationType  laminar;")):
                with open(os.path.join(d, path)) as f:
                    text = f.read()
                assert old in text, (path, old)
                with open(os.path.join(d, path), "w") as f:
                    f.write(text.replace(old, new))
            with open(os.path.join(d, "constant", "couplingProperties")) as f:
                text = f.read()
            text = re.sub(r"swirl\s*\{[^}]*\}", "swirl\n{\n    type none;\n}", text)
            with open(os.path.join(d, "constant", "couplingProperties"), "w") as f:
                f.write(text)
            write_axial_state(os.path.join(d, "start.csv"))
            with open(os.path.join(d, "dem.yaml")) as f:
                text = f.read()
            text = text.replace("friction: 5000.0, rolling_friction: 5000.0", "friction: 0.0, rolling_friction: 0.0")
            text = re.sub(r"  count: 6050\n", "", text)
            text = re.sub(r"  insertion:\n    type: random_cylinder\n.*\n.*\n", "  insertion: {type: file, path: start.csv}\n", text)
            with open(os.path.join(d, "dem.yaml"), "w") as f:
                f.write(text)
            tighten_solvers(d)
            set_control(d, endTime="2e-05", writeInterval="5e-06")

        d = quick_case("nsp-nsw", "momentum", edit)
        run([os.path.join(d, "Allrun")], d)
        rho_g = 5.0  # constant/transportProperties
        with open(os.path.join(d, "constant", "transportProperties")) as f:
            self.assertRegex(f.read(), r"rho\s+5;")
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy

        def particles(step):
            r = vtk.vtkXMLPolyDataReader()
            r.SetFileName(os.path.join(d, "dem", "particles", f"frame-{step:012d}.vtp"))
            r.Update()
            pd = r.GetOutput().GetPointData()
            v, rad = vtk_to_numpy(pd.GetArray("velocity")), vtk_to_numpy(pd.GetArray("radius"))
            return float(sum(1100.0 * 4.0 / 3.0 * math.pi * rr ** 3 * vz for rr, vz in zip(rad, v[:, 2])))

        def gas(time):
            V = cell_volumes(d, time)
            n = len(V)
            U = foam_fields.read_internal(os.path.join(d, time, "U"), n)
            alpha = foam_fields.read_internal(os.path.join(d, time, "alpha.gas"), n)
            return rho_g * sum(a * u[2] * v for a, u, v in zip(alpha, U, V))

        with open(os.path.join(d, "start.csv")) as f:  # the start (coupled runs write no frame at step 0)
            p0 = float(sum(1100.0 * 4.0 / 3.0 * math.pi * float(r["radius"]) ** 3 * float(r["vz"]) for r in csv.DictReader(f)))
        worst = 0.0
        for k, time in enumerate(("5e-06", "1e-05", "1.5e-05", "2e-05"), 1):
            pp, pg = particles(500 * k), gas(time)
            lost = p0 - pp
            self.assertGreater(lost, 0.0, time)
            ratio = abs(pg - lost) / lost
            print(f"t = {time} s: particles lost {lost:.6e}, gas gained {pg:.6e} kg m/s, |total - start| / lost {ratio:.2e}")
            worst = max(worst, ratio)
        self.assertLess(worst, 1e-6)


class ParaView(unittest.TestCase):
    """tools/plots/paraview_coupled.py (pvpython) loads a coupled run's gas, particles and wall together
    (registered when ParaView's pvpython is found)."""

    def test_gas_particles_and_wall(self):
        d = quick_case("nsp-sw", "paraview")
        run([os.path.join(d, "Allrun")], d)
        p = run([os.environ["PVPYTHON"], os.path.join(SOURCE, "tools", "plots", "paraview_coupled.py"), d,
                 "--state", os.path.join(d, "view.pvsm")], d)
        self.assertIn("particles: 6050 (contacts, force, id, material, omega, radius, velocity, wall_contact)", p.stdout)
        self.assertIn("wall: 128 facets, bounds [-0.02, 0.02, -0.02, 0.02, 0.0, 0.001]", p.stdout)
        cells = int(re.search(r"gas: (\d+) cells", p.stdout).group(1))
        with open(os.path.join(d, "constant", "polyMesh", "owner")) as f:
            self.assertIn(f"nCells:{cells} ", f.read(2000).replace("  ", " "))
        self.assertTrue(os.path.getsize(os.path.join(d, "view.pvsm")) > 1000)


class VoidFraction(unittest.TestCase):
    """sum (1 - alpha) V over the fvMesh = the particles' volume, to 1e-10."""

    def check(self, model):
        d = quick_case("nsp-nsw", f"void-{model}", lambda d: set_entry(d, "voidFraction", model))
        run([os.path.join(d, "Allrun")], d)
        V = cell_volumes(d, END_TIME)
        alpha = foam_fields.read_internal(os.path.join(d, END_TIME, "alpha.gas"), len(V))
        solid = sum((1.0 - a) * v for a, v in zip(alpha, V))
        vp = particle_volume(d)
        rel = abs(solid - vp) / vp
        print(f"void fraction {model}: sum (1 - alpha) V = {solid:.17g}, particles {vp:.17g}, "
              f"relative {rel:.2e}, min alpha {min(alpha):.4f}")
        self.assertLess(rel, 1e-10)
        # the particles (32 % of the insertion cylinder) are on the cells, not spread thin
        self.assertLess(min(alpha), 0.8)
        return alpha

    def test_centre(self):
        self.check("centre")

    def test_divided(self):
        self.check("divided")


class OneWay(unittest.TestCase):
    """One-way: the gas does not feel the particles; the particles feel the gas."""

    def test_gas_as_uncoupled(self):
        one = quick_case("nsp-nsw", "oneway", lambda d: set_entry(d, "coupling", "oneWay"))
        none = quick_case("nsp-nsw", "uncoupled", lambda d: set_entry(d, "coupling", "none"))
        run([os.path.join(one, "Allrun")], one)
        run([os.path.join(none, "Allrun")], none)
        for field in ("U", "p"):
            with open(os.path.join(one, END_TIME, field)) as f:
                a = f.read()
            with open(os.path.join(none, END_TIME, field)) as f:
                b = f.read()
            self.assertEqual(a, b, field)
        self.assertFalse(os.path.exists(os.path.join(none, "dem")))
        with open(os.path.join(one, "dem", "summary.json")) as f:
            self.assertGreater(json.load(f)["final_kinetic_energy"], 0.0)


class BadDemInput(unittest.TestCase):
    """A DEM case that does not fit stops the solver before its first step."""

    def run_bad(self, name, edit):
        d = quick_case("nsp-nsw", "bad-" + name, edit)
        run(["blockMesh"], d)
        p = run([FOAM], d, check=False)
        self.assertNotEqual(p.returncode, 0, p.stdout[-2000:])
        self.assertIn("FOAM FATAL IO ERROR", p.stdout)
        self.assertNotIn("Starting time loop", p.stdout)
        self.assertFalse([t for t in os.listdir(d) if re.fullmatch(r"[0-9.e-]+", t) and float(t) > 0])
        return p.stdout

    @staticmethod
    def edit_dem(old, new):
        def edit(d):
            path = os.path.join(d, "dem.yaml")
            with open(path) as f:
                text = f.read()
            assert old in text
            with open(path, "w") as f:
                f.write(text.replace(old, new, 1))
        return edit

    def test_cylinder_radius_differs_from_mesh(self):
        out = self.run_bad("radius", self.edit_dem("cylinder_radius: 0.02 ", "cylinder_radius: 0.021 "))
        self.assertIn("entry 'demCase': the cylinder radius of the DEM case", out)
        self.assertRegex(out, r"\(0\.0210*\d* m\) does not match the mesh \(patch .wall. at radius 0\.020*\d* m\)")

    def test_height_differs_from_mesh(self):
        out = self.run_bad("height", self.edit_dem("z_max: 0.001 ", "z_max: 0.002 "))
        self.assertIn("does not match the mesh", out)

    def test_invalid_dem_case(self):
        out = self.run_bad("yaml", self.edit_dem("restitution: 0.9, friction: 0.3, rolling_friction: 0.0",
                                                 "restitution: 0.9, fricton: 0.3, rolling_friction: 0.0"))
        self.assertIn("entry 'demCase'", out)
        self.assertIn("fricton", out)          # the case reader's message, with the key
        self.assertIn("dem.yaml:", out)        # and the file position

    def test_body_force_in_coupled_case(self):
        # the body-force case's lines (its swirl defines t*, so without the coupled case's time.t_star)
        def edit(d):
            self.edit_dem("body_force: {type: none}", "body_force: {type: swirl}")(d)
            path = os.path.join(d, "dem.yaml")
            with open(path) as f:
                text = f.read()
            new = re.sub(r", t_star: [0-9.e+-]+", "", text, count=1)
            self.assertNotEqual(new, text)
            with open(path, "w") as f:
                f.write(new)
        out = self.run_bad("bodyforce", edit)
        self.assertIn("has a swirl body force", out)

    def test_time_scale_beside_a_body_force(self):
        # with the coupled case's time.t_star left in: the case reader names the key
        out = self.run_bad("bodyforce-tstar", self.edit_dem("body_force: {type: none}", "body_force: {type: swirl}"))
        self.assertIn("at key 'time.t_star'", out)
        self.assertIn("the swirl defines t*", out)

    def test_drag_interval_does_not_divide(self):
        out = self.run_bad("draginterval", lambda d: set_entry(d, "dragInterval", "7"))
        self.assertIn("entry 'dragInterval'", out)
        self.assertIn("divides couplingInterval 100", out)

    def test_dem_time_step_differs(self):
        """The time step is the DEM case's: deltaT of system/controlDict must be couplingInterval x time.dt."""
        out = self.run_bad("demdt", self.edit_dem("time: {dt: 1e-08,", "time: {dt: 2e-08,"))
        self.assertRegex(out, r"entry 'deltaT' 1e-06 s of \S*system/controlDict\S* is not the gas step of the "
                              r"coupled case: couplingInterval 100 \(\S*constant/couplingProperties\S*\) DEM steps "
                              r"of time.dt 2e-08 s \(the DEM case \S*dem.yaml\S*\) = 2e-06 s")
        self.assertIn("set deltaT 2e-06;", out)

    def test_coupling_interval_does_not_give_the_gas_step(self):
        out = self.run_bad("interval", lambda d: (set_entry(d, "couplingInterval", "7"),
                                                  set_entry(d, "dragInterval", "1")))
        self.assertIn("entry 'deltaT' 1e-06 s of", out)
        self.assertIn("couplingInterval 7", out)
        self.assertIn("set deltaT 7e-08;", out)

    def test_old_dem_time_step_entry(self):
        out = self.run_bad("demtimestep", lambda d: set_entry(d, "couplingInterval", "100;\ndemTimeStep 1e-08"))
        self.assertIn("entry 'demTimeStep' is not read any more", out)

    def test_existing_dem_output(self):
        out = self.run_bad("output", lambda d: os.makedirs(os.path.join(d, "dem", "old")))
        self.assertIn("entry 'demOutput'", out)
        self.assertIn("the output folder exists", out)


class Calibration(unittest.TestCase):
    """tools/openfoam/calibrate_swirl.py: a point of the sweep (the NSP-NSW coupled slice case at
    <u_theta> = 6 m/s, 4000 DEM steps) run, kept, its state saved, restored into another folder (as on
    another machine) and continued to a later end: the same DEM state, energies and gas velocity as the
    point run there in one go, bit for bit. The report against a body-force run of known impacts, and
    the interpolated <u_theta> between two whole runs."""

    TOOL = os.path.join(SOURCE, "tools", "openfoam", "calibrate_swirl.py")

    def tool(self, *args, check=True):
        # the solver's path relative to where the tool runs (as the README writes build/solver/slagdemFoam)
        os.makedirs(WORK, exist_ok=True)
        env_foam = os.environ.get("SLAGDEM_FOAM")
        os.environ["SLAGDEM_FOAM"] = os.path.relpath(FOAM, WORK) if os.path.isabs(FOAM) else FOAM
        try:
            p = subprocess.run([sys.executable, self.TOOL, *args], cwd=WORK, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
        finally:
            if env_foam is None:
                os.environ.pop("SLAGDEM_FOAM", None)
            else:
                os.environ["SLAGDEM_FOAM"] = env_foam
        if check and p.returncode != 0:
            raise AssertionError(f"calibrate_swirl.py {' '.join(args)} failed (exit {p.returncode}):\n" + p.stdout[-3000:])
        return p

    def point(self, out):
        return os.path.join(WORK, "calibration", out, "u6", "nsp-nsw", "slice")

    def test_run_save_restore_continue_report(self):
        base = os.path.join(WORK, "calibration")
        shutil.rmtree(base, ignore_errors=True)
        state = os.path.join(base, "state")
        common = ["--utheta", "6", "--regimes", "nsp-nsw", "--state", state]
        p = self.tool("run", *common, "--end-time", "2e-5", "--out", os.path.join(base, "A"))
        self.assertIn("finished at t = 2e-05 s; state saved", p.stdout)
        saved = os.path.join(state, "u6", "nsp-nsw")
        for f in ("2e-05/U.gz", "dem/checkpoints/step-000000002000.ckpt.gz", "dem/energy.csv.gz",
                  "dem/summary.json", "coupling.csv.gz"):
            self.assertTrue(os.path.isfile(os.path.join(saved, f)), f)
        p = self.tool("run", *common, "--end-time", "2e-5", "--out", os.path.join(base, "A"))
        self.assertIn("finished at t = 2e-05 s, kept", p.stdout)
        with open(os.path.join(self.point("A"), "system", "controlDict")) as f:  # (kept as it ran)
            self.assertRegex(f.read(), r"(?m)^writeInterval\s+2e-05;")
        # another machine: the state restored into a new folder, continued to 4e-5 s
        p = self.tool("run", *common, "--end-time", "4e-5", "--out", os.path.join(base, "B"))
        self.assertIn("restored from", p.stdout)
        self.assertIn("from t = 2e-05 s to 4e-05 s", p.stdout)
        # the same point in one go
        self.tool("run", "--utheta", "6", "--regimes", "nsp-nsw", "--state", os.path.join(base, "state2"),
                  "--end-time", "4e-5", "--out", os.path.join(base, "C"))
        b, c = self.point("B"), self.point("C")
        for f in ("dem/final_state.csv", "dem/energy.csv", "4e-05/U"):
            with open(os.path.join(b, f), "rb") as fb, open(os.path.join(c, f), "rb") as fc:
                self.assertEqual(fb.read(), fc.read(), f)
        with open(os.path.join(b, "dem", "energy.csv")) as f:
            self.assertEqual(int(list(csv.DictReader(f))[-1]["step"]), 4000)
        # the report: a body-force run whose first impacts have speeds 2 and 4 m/s (mean 3)
        bf = os.path.join(base, "body-force", "nsp-nsw-slice")
        os.makedirs(bf)
        with open(os.path.join(bf, "wall_impacts.csv"), "w") as f:
            f.write("id,step,time,x,y,z,normal_speed,tangential_speed,speed,angle_deg,wall\n1,1,0.01,0,0,0,1,1,2,30,cylinder\n"
                    "2,2,0.02,0,0,0,1,1,4,50,cylinder\n")
        md = os.path.join(base, "calibration.md")
        self.tool("report", "--regimes", "nsp-nsw", "--state", state, "--out", os.path.join(base, "B"),
                  "--body-force", os.path.join(base, "body-force"), "--markdown", md)
        with open(md) as f:
            text = f.read()
        self.assertIn("2 impacts, speed mean / std 3 / 1 m/s", text)
        self.assertIn("| 6 | whole run | 0 |", text)  # no particle reaches the wall in 40 us
        self.assertIn("none (no two whole runs bracket it)", text)
        p = self.tool("run", "--regimes", "nsp-nsw", "--out", os.path.join(base, "B"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("give --utheta", p.stdout)

    def test_until_plateau(self):
        """--until-plateau: on in chunks of t* (the coupled case's time.t_star) until the detector's
        plateau or --max-tstar; here 0.3 t* is far too short for a plateau, so the run stops there."""
        base = os.path.join(WORK, "calibration-plateau")
        shutil.rmtree(base, ignore_errors=True)
        p = self.tool("run", "--utheta", "6", "--regimes", "nsp-nsw", "--state", os.path.join(base, "state"),
                      "--out", os.path.join(base, "A"), "--end-time", "2e-5", "--until-plateau",
                      "--after-tstar", "0.05", "--chunk-tstar", "0.1", "--max-tstar", "0.3")
        self.assertIn("at t = 2e-05 s: t/t* = 0.1, no plateau", p.stdout)
        self.assertIn("on to t = 4e-05 s", p.stdout)
        self.assertIn("at t = 6e-05 s: no plateau followed by 0.05 t* by t/t* = 0.3 (--max-tstar): done", p.stdout)
        self.assertTrue(os.path.isdir(os.path.join(base, "state", "u6", "nsp-nsw", "6e-05")))

    def test_shipped(self):
        """--shipped runs each regime at the swirl of its committed case (make_coupled_cases.UTHETA)."""
        base = os.path.join(WORK, "calibration-shipped")
        shutil.rmtree(base, ignore_errors=True)
        u = make_coupled_cases.UTHETA["sp-sw"]
        p = self.tool("run", "--shipped", "--regimes", "sp-sw", "--state", os.path.join(base, "state"),
                      "--out", os.path.join(base, "A"), "--end-time", "1e-5")
        self.assertIn(f"u{u:g} sp-sw: finished at t = 1e-05 s", p.stdout)
        with open(os.path.join(base, "A", f"u{u:g}", "sp-sw", "slice", "constant", "couplingProperties")) as f:
            self.assertRegex(f.read(), rf"(?m)^\s+Utheta\s+{u:g};")
        with open(os.path.join(SOURCE, "cases", "coupled", "sp-sw", "slice", "constant", "couplingProperties")) as f:
            self.assertRegex(f.read(), rf"(?m)^\s+Utheta\s+{u:g};")  # (the committed case has it too)
        p = self.tool("run", "--shipped", "--utheta", "6", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("not both", p.stdout)

    def test_matching_utheta(self):
        sys.path.insert(0, os.path.join(SOURCE, "tools", "openfoam"))
        import calibrate_swirl
        pts = [(6.0, {"speed_mean": 3.0}), (10.0, {"speed_mean": 5.0}), (8.0, {"speed_mean": 4.0})]
        self.assertAlmostEqual(calibrate_swirl.matching_utheta(pts, 3.5), 7.0, places=12)
        self.assertAlmostEqual(calibrate_swirl.matching_utheta(pts, 4.5), 9.0, places=12)
        self.assertIsNone(calibrate_swirl.matching_utheta(pts, 5.5))


class Sensitivity(unittest.TestCase):
    """tools/openfoam/sensitivity.py: the points of a small sensitivity sweep (NSP-NSW at 8 m/s, Di Felice
    and Gidaspow two-way, Di Felice one-way, seeds 1 and 2, 2000 DEM steps) carry their drag law, coupling
    and insertion seed into the case; the seed changes the insertion, the drag law and the coupling the
    particles' motion; each point's analysis is kept; the report made from the saved states alone is the
    report made from the run folders; the rule of the verdict; bad arguments exit with 2."""

    TOOL = os.path.join(SOURCE, "tools", "openfoam", "sensitivity.py")

    def tool(self, *args, check=True):
        p = subprocess.run([sys.executable, self.TOOL, *args], cwd=WORK, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL)
        if check and p.returncode != 0:
            raise AssertionError(f"sensitivity.py {' '.join(args)} failed (exit {p.returncode}):\n" + p.stdout[-3000:])
        return p

    def test_points_state_report(self):
        base = os.path.join(WORK, "sensitivity")
        shutil.rmtree(base, ignore_errors=True)
        os.makedirs(base)
        sel = ["--seeds", "1", "2", "--drag-laws", "DiFelice", "Gidaspow", "--end-time", "2e-5",
               "--out", os.path.join(base, "runs"), "--state", os.path.join(base, "state")]
        self.tool("run", *sel, "-j", "2")
        top = os.path.join(base, "runs", "nsp-nsw", "u8")
        names = sorted(os.listdir(top))
        self.assertEqual(names, [f"drag={d}_coupling={c}_seed={s}" for d, c in
                                 (("DiFelice", "oneWay"), ("DiFelice", "twoWay"), ("Gidaspow", "twoWay")) for s in (1, 2)])
        finals = {}
        for n in names:
            law, cpl, seed = re.match(r"drag=(\w+)_coupling=(\w+)_seed=(\d+)", n).groups()
            with open(os.path.join(top, n, "constant", "couplingProperties")) as f:
                props = f.read()
            self.assertRegex(props, rf"(?m)^dragLaw\s+{law};")
            self.assertRegex(props, rf"(?m)^coupling\s+{cpl};")
            with open(os.path.join(top, n, "dem", "case.resolved.yaml")) as f:
                self.assertRegex(f.read(), rf"insertion: {{[^}}]*seed: {seed},")
            with open(os.path.join(top, n, "dem", "final_state.csv")) as f:
                finals[n] = f.read()
            self.assertTrue(os.path.isfile(os.path.join(base, "metrics", "nsp-nsw", "u8", n + ".csv")), n)
        one = "drag=DiFelice_coupling=twoWay_seed=1"
        for other in ("drag=DiFelice_coupling=twoWay_seed=2", "drag=Gidaspow_coupling=twoWay_seed=1",
                      "drag=DiFelice_coupling=oneWay_seed=1"):
            self.assertNotEqual(finals[one], finals[other], other)
        a, b = os.path.join(base, "a.csv"), os.path.join(base, "b.csv")
        self.tool("report", *sel, "--csv", a, "--markdown", os.path.join(base, "a.md"))
        shutil.move(os.path.join(base, "runs"), os.path.join(base, "runs.away"))  # (another machine)
        self.tool("report", *sel, "--csv", b)
        with open(a) as fa, open(b) as fb:
            ta = fa.read()
            self.assertEqual(ta, fb.read())
        rows = list(csv.DictReader(ta.splitlines()))
        self.assertEqual({(r["drag_law"], r["coupling"]) for r in rows},
                         {("DiFelice", "twoWay"), ("Gidaspow", "twoWay"), ("DiFelice", "oneWay")})
        self.assertTrue(all(r["n"] == "2" for r in rows if r["metric"] == "impacts"))
        alpha = [r for r in rows if r["metric"] == "min_alpha"]
        self.assertTrue(all(0.3 < float(r["mean"]) < 1 for r in alpha if r["coupling"] == "twoWay"))
        self.assertEqual([r["n"] for r in alpha if r["coupling"] == "oneWay"], ["0"])  # (no alpha field)
        # a finished point's state has no checkpoint; restored elsewhere it is kept, not run again
        saved = os.path.join(base, "state", "nsp-nsw", "u8", one)
        self.assertFalse(os.path.isdir(os.path.join(saved, "dem", "checkpoints")))
        self.assertTrue(os.path.isfile(os.path.join(saved, "2e-05", "U.gz")))
        p = self.tool("run", *sel)
        self.assertEqual(p.stdout.count("restored from"), 6, p.stdout)
        self.assertEqual(p.stdout.count("finished at t = 2e-05 s, kept"), 6, p.stdout)
        self.assertNotIn("from t = 0 s", p.stdout)
        for n in names:  # (saved again from the restored folders: still at their end, still lean)
            saved = os.path.join(base, "state", "nsp-nsw", "u8", n)
            self.assertTrue(os.path.isfile(os.path.join(saved, "2e-05", "U.gz")), n)
            self.assertFalse(os.path.exists(os.path.join(saved, "dem", "checkpoints")), n)
            self.assertFalse(os.path.exists(os.path.join(saved, "coupling.csv.gz")), n)
        # asked to go further elsewhere, a finished point saved without its checkpoint runs again from 0
        shutil.rmtree(os.path.join(base, "runs"))
        p = self.tool("run", "--seeds", "1", "--drag-laws", "DiFelice", "--no-one-way", "--end-time", "4e-5",
                      "--out", os.path.join(base, "runs"), "--state", os.path.join(base, "state"))
        self.assertIn("kept no checkpoint: run again from the start to t = 4e-05 s", p.stdout)
        self.assertIn("from t = 0 s to 4e-05 s", p.stdout)
        self.assertIn("finished at t = 4e-05 s", p.stdout)

    def test_verdict_rule(self):
        sys.path.insert(0, os.path.join(SOURCE, "tools", "openfoam"))
        import sensitivity
        base = (1.0, 0.1, 3)
        d, v = sensitivity.compare(base, (2.0, 0.1, 3))  # 1 > 2 sqrt(0.02) = 0.283
        self.assertAlmostEqual(d, 1.0)
        self.assertEqual(v, "moves")
        self.assertEqual(sensitivity.compare(base, (1.25, 0.1, 3))[1], "within")
        self.assertEqual(sensitivity.compare(base, (1.3, 0.1, 3))[1], "moves")
        self.assertEqual(sensitivity.compare(base, (9.0, 0.1, 1))[1], "no spread yet")

    def test_bad_arguments(self):
        os.makedirs(WORK, exist_ok=True)
        for args, msg in ((["--seeds", "1", "1"], "--seeds must be distinct"), (["--utheta", "0"], "--utheta must be > 0"),
                          (["-j", "0"], "-j must be >= 1")):
            p = self.tool("run", *args, check=False)
            self.assertEqual(p.returncode, 2, args)
            self.assertIn(msg, p.stdout)
        p = self.tool("run", "--drag-laws", "Stokes", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("invalid choice: 'Stokes'", p.stdout)


if __name__ == "__main__":
    unittest.main()

# slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of the gas solver slagdemFoam against analytic swirl flows in the cylinder slice.

Environment: SLAGDEM_FOAM (the solver), SLAGDEM_SOURCE (the checkout), SLAGDEM_WORK (a scratch
folder), WM_PROJECT_DIR (Debian's OpenFOAM: /usr/share/openfoam).

Analytic references (R the cylinder radius, nu the kinematic viscosity):
- a uniform azimuthal force f per unit mass: nu (u'' + u'/r - u/r^2) = -f, u(0) = u(R) = 0, so
  u_theta = f r (R - r)/(3 nu), whose area mean is f R^2/(18 nu);
- no force, exchange with particles in solid-body rotation U_s = Omega r e_theta at a uniform
  gas fraction alpha: alpha nu (u'' + u'/r - u/r^2) = K/rho (u - Omega r), so
  u_theta = Omega r - Omega R I1(k r)/I1(k R), k^2 = K/(rho alpha nu).
Errors are L2 norms over the cells (volume-weighted): |u - u_exact|_2 / |u_exact|_2.
"""
import math
import os
import re
import shutil
import subprocess
import sys
import unittest

SOURCE = os.environ.get("SLAGDEM_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tools", "openfoam"))
import foam_fields  # noqa: E402
import make_case  # noqa: E402

FOAM = os.environ.get("SLAGDEM_FOAM", "slagdemFoam")
WORK = os.environ.get("SLAGDEM_WORK", "/tmp/slagdemFoam-tests")
R = 0.02


def run(cmd, cwd, check=True):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       stdin=subprocess.DEVNULL)
    with open(os.path.join(cwd, "log." + os.path.basename(cmd[0])), "a") as f:
        f.write(p.stdout)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed in {cwd} (exit {p.returncode}):\n"
                             + p.stdout[-3000:])
    return p


def new_case(name, *args):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    if make_case.main(["--out", d, *args]) != 0:
        raise AssertionError(f"make_case {args} failed")
    run(["blockMesh"], d)
    return d


def latest_time(d):
    times = [t for t in os.listdir(d) if _is_number(t) and float(t) > 0]
    return max(times, key=float)


def _is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def cells(d, time):
    """Cell centres, volumes and velocities of a written time."""
    run(["postProcess", "-func", "writeCellCentres", "-time", time], d)
    run(["postProcess", "-func", "writeCellVolumes", "-time", time], d)
    C = foam_fields.read_internal(os.path.join(d, time, "C"))
    V = foam_fields.read_internal(os.path.join(d, time, "V"))
    U = foam_fields.read_internal(os.path.join(d, time, "U"), len(C))
    return C, V, U


def u_theta(c, u):
    r = math.hypot(c[0], c[1])
    return r, (0.0 if r == 0 else (-c[1] * u[0] + c[0] * u[1]) / r)


def l2_error(C, V, U, exact):
    num = den = 0.0
    for c, v, u in zip(C, V, U):
        r, ut = u_theta(c, u)
        ue = exact(r)
        num += v * (ut - ue) ** 2
        den += v * ue ** 2
    return math.sqrt(num / den)


def mean_u_theta(C, V, U):
    return sum(v * u_theta(c, u)[1] for c, v, u in zip(C, V, U)) / sum(V)


def bessel_i1(x):
    """Modified Bessel function I1 by its power series (x up to ~20)."""
    term = x / 2
    total = term
    k = 0
    while abs(term) > 1e-17 * abs(total):
        k += 1
        term *= (x / 2) ** 2 / (k * (k + 1))
        total += term
    return total


def last_drive_line(d):
    with open(os.path.join(d, "log." + os.path.basename(FOAM))) as f:
        lines = [l for l in f if l.startswith("Swirl drive: mean u_theta")]
    parts = lines[-1].replace(",", " ").split()
    return float(parts[parts.index("force") + 2])


class LaminarProfile(unittest.TestCase):
    """Uniform azimuthal force: u_theta(r) = f r (R - r)/(3 nu) within 1 % (L2)."""

    def test_uniform_force_profile(self):
        nu, f = 1e-3, 1.0
        # 2813 cells; 600 steps of 5e-4 s: the slowest mode decays as exp(-14.7 nu t/R^2), 1e-4 by 0.25 s
        d = new_case("laminar-profile", "--radius", str(R), "--cell-size", "7e-4", "--core", "0.5", "--wall-grading", "1.1",
                     "--nu", str(nu), "--swirl", "fixedForce", "--force", str(f),
                     "--dt", "5e-4", "--end-time", "0.3")
        run([FOAM], d)
        C, V, U = cells(d, latest_time(d))
        err = l2_error(C, V, U, lambda r: f * r * (R - r) / (3 * nu))
        print(f"laminar profile: {len(C)} cells, L2 error {err:.4%}")
        self.assertLess(err, 0.01)
        # and the flow is purely azimuthal: no radial or axial velocity to speak of
        umax = f * R * R / (12 * nu)
        ur = max(abs(u[0] * c[0] + u[1] * c[1]) / max(math.hypot(c[0], c[1]), 1e-12)
                 for c, u in zip(C, U))
        self.assertLess(ur, 0.01 * umax)
        self.assertLess(max(abs(u[2]) for u in U), 1e-6 * umax)


class SwirlDrive(unittest.TestCase):
    """The swirl drive holds its target mean azimuthal velocity (within 0.5 %)."""

    def check_mean(self, d, target):
        C, V, U = cells(d, latest_time(d))
        mean = mean_u_theta(C, V, U)
        print(f"{os.path.basename(d)}: mean u_theta {mean:.6g} m/s, target {target:g} m/s")
        self.assertLess(abs(mean - target), 0.005 * abs(target))
        return C, V, U

    def test_laminar_drive_reaches_the_analytic_force(self):
        # steady: u = f r (R - r)/(3 nu) with mean f R^2/(18 nu), so f = 18 nu Ubar/R^2
        nu, target = 1e-3, 0.02
        d = new_case("drive-laminar", "--radius", str(R), "--cell-size", "1e-3", "--core", "0.5",
                     "--nu", str(nu), "--swirl", "meanVelocity", "--utheta", str(target),
                     "--dt", "1e-3", "--end-time", "0.3")
        run([FOAM], d)
        C, V, U = self.check_mean(d, target)
        force = last_drive_line(d)
        exact = 18 * nu * target / R ** 2
        print(f"drive-laminar: force {force:.6g} m/s^2, analytic {exact:.6g} m/s^2")
        self.assertLess(abs(force - exact), 0.02 * exact)
        err = l2_error(C, V, U, lambda r: exact * r * (R - r) / (3 * nu))
        self.assertLess(err, 0.015)

    def run_ras(self, model):
        # the hot syngas (nu = 1e-5 m^2/s) at 5 m/s: Re = 2e4 on the diameter
        target = 5.0
        d = new_case(f"drive-{model}", "--radius", str(R), "--cell-size", "1e-3", "--core", "0.5",
                     "--turbulence", model, "--swirl", "meanVelocity", "--utheta", str(target),
                     "--dt", "1e-4", "--end-time", "0.01", "--div-u", "Gauss linearUpwind grad(U)")
        run([FOAM], d)
        self.check_mean(d, target)
        time = latest_time(d)
        nut = foam_fields.read_internal(os.path.join(d, time, "nut"), 1)
        print(f"drive-{model}: max nut/nu {max(nut) / 1e-5:.3g}, force {last_drive_line(d):.4g} m/s^2")
        self.assertGreater(max(nut), 10 * 1e-5)           # the turbulence model is at work
        self.assertTrue(all(math.isfinite(x) for x in nut))
        self.assertGreater(last_drive_line(d), 0.0)

    def test_kEpsilon(self):
        self.run_ras("kEpsilon")

    def test_kOmegaSST(self):
        self.run_ras("kOmegaSST")


class Exchange(unittest.TestCase):
    """Implicit exchange -K/rho (U - U_s) at alpha = 0.5: the Bessel profile within 1 %."""

    def test_solid_body_particles(self):
        nu, rho, alpha, omega, k = 1e-3, 5.0, 0.5, 1.0, 150.0
        K = k * k * rho * alpha * nu
        d = new_case("exchange", "--radius", str(R), "--cell-size", "1e-3", "--core", "0.5",
                     "--nu", str(nu), "--rho", str(rho), "--swirl", "none",
                     "--alpha", str(alpha), "--ksl", str(K), "--dt", "1e-3", "--end-time", "0.3")
        run(["postProcess", "-func", "writeCellCentres", "-time", "0"], d)
        C = foam_fields.read_internal(os.path.join(d, "0", "C"))
        with open(os.path.join(d, "0", "Us"), "w") as f:
            f.write("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class volVectorField;\n"
                    "    object Us;\n}\ndimensions [0 1 -1 0 0 0 0];\n"
                    f"internalField nonuniform List<vector> {len(C)}\n(\n")
            for c in C:
                f.write(f"({-omega * c[1]:.12g} {omega * c[0]:.12g} 0)\n")
            f.write(")\n;\nboundaryField\n{\n    wall { type zeroGradient; }\n"
                    "    zMin { type cyclic; }\n    zMax { type cyclic; }\n}\n")
        run([FOAM], d)
        C, V, U = cells(d, latest_time(d))
        i1R = bessel_i1(k * R)
        err = l2_error(C, V, U, lambda r: omega * r - omega * R * bessel_i1(k * r) / i1R)
        # the same without the alpha weighting of the viscous term (k^2 = K/(rho nu)) is far off
        k0 = math.sqrt(K / (rho * nu))
        err0 = l2_error(C, V, U, lambda r: omega * r - omega * R * bessel_i1(k0 * r) / bessel_i1(k0 * R))
        print(f"exchange: L2 error {err:.4%} (against the profile without alpha weighting: {err0:.2%})")
        self.assertLess(err, 0.01)
        self.assertGreater(err0, 0.05)


class BadInput(unittest.TestCase):
    """Bad couplingProperties stop the solver before its first step with a FatalIOError."""

    @classmethod
    def setUpClass(cls):
        cls.base = new_case("bad-input-base", "--radius", str(R), "--cell-size", "2e-3",
                            "--dt", "1e-4", "--end-time", "1e-3", "--coupling-interval", "100")

    def run_with(self, name, edit):
        d = os.path.join(WORK, "bad-" + name)
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(self.base, d)
        path = os.path.join(d, "constant", "couplingProperties")
        with open(path) as f:
            text = f.read()
        new = edit(text)
        self.assertNotEqual(new, text, "the edit changed nothing")
        with open(path, "w") as f:
            f.write(new)
        p = run([FOAM], d, check=False)
        self.assertNotEqual(p.returncode, 0, p.stdout[-2000:])
        self.assertIn("FOAM FATAL IO ERROR", p.stdout)
        self.assertIn("couplingProperties", p.stdout)
        self.assertNotIn("Starting time loop", p.stdout)
        self.assertFalse([t for t in os.listdir(d) if _is_number(t) and float(t) > 0])
        return p.stdout

    @staticmethod
    def sub(old, new):
        return lambda text: text.replace(old, new, 1)

    def test_missing_entry(self):
        out = self.run_with("missing", lambda t: "\n".join(
            l for l in t.split("\n") if not l.startswith("dragLaw")))
        self.assertIn("'dragLaw'", out)

    def test_misspelt_entry(self):
        out = self.run_with("misspelt", self.sub("voidFraction ", "voidFractoin "))
        self.assertIn("unknown entry 'voidFractoin'", out)
        self.assertIn("valid entries: demCase coupling dragLaw voidFraction", out)

    def test_unknown_drag_law(self):
        out = self.run_with("drag", self.sub("SchillerNaumann;", "Stokes;"))
        self.assertIn("entry 'dragLaw': unknown choice 'Stokes'", out)
        self.assertIn("valid choices for dragLaw: SchillerNaumann DiFelice Gidaspow KochHill Beetstra",
                      out)

    def test_unknown_void_fraction(self):
        out = self.run_with("voidfraction", self.sub("centre;", "bigParticle;"))
        self.assertIn("entry 'voidFraction': unknown choice 'bigParticle'", out)
        self.assertIn("valid choices for voidFraction: centre divided", out)

    def test_negative_smoothing_length(self):
        out = self.run_with("smoothing", lambda t: re.sub(r"smoothingLength\s+[^;]*;", "smoothingLength  -1e-3;", t, count=1))
        self.assertIn("entry 'smoothingLength' (sigma of the particle-cell Gaussian kernel, in m) must be a "
                      "length >= 0 (0: no smoothing), not -0.001", out)

    def test_unknown_coupling_mode(self):
        out = self.run_with("coupling", self.sub("coupling         none;", "coupling         both;"))
        self.assertIn("valid choices for coupling: none oneWay twoWay", out)

    def test_unknown_momentum_form(self):
        out = self.run_with("form", self.sub("momentumForm     B;", "momentumForm     C;"))
        self.assertIn("valid choices for momentumForm: A B", out)

    def test_old_dem_time_step_entry(self):
        """The time step is the DEM case's: a demTimeStep of an older couplingProperties is refused
        (test_coupled.BadDemInput checks deltaT against couplingInterval x time.dt)."""
        out = self.run_with("demtimestep", self.sub("couplingInterval 100;",
                                                    "couplingInterval 100;\ndemTimeStep      1e-06;"))
        self.assertIn("entry 'demTimeStep' is not read any more: the time step is the DEM case's", out)
        self.assertIn("remove demTimeStep from", out)

    def test_entry_given_twice(self):
        # OpenFOAM's reader would let the second win
        out = self.run_with("twice", self.sub("alphaMin", "dragLaw          Gidaspow;\nalphaMin"))
        self.assertRegex(out, r"entry 'dragLaw' is given twice in \S*constant/couplingProperties\S*: "
                              r"at line 14 and at line 19")

    def test_swirl_entry_given_twice(self):
        out = self.run_with("twice-swirl", self.sub("    type        meanVelocity;",
                                                    "    Utheta      3;\n    type        meanVelocity;"))
        self.assertRegex(out, r"entry 'swirl/Utheta' is given twice in \S*couplingProperties\S*: "
                              r"at line \d+ and at line \d+")

    def test_comments_and_strings_are_not_entries(self):
        """A key inside a comment or a string is not a second entry (the file is read as OpenFOAM's
        tokenizer reads it): the solver starts."""
        d = os.path.join(WORK, "bad-not-twice")
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(self.base, d)
        path = os.path.join(d, "constant", "couplingProperties")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text.replace("alphaMin", "// dragLaw Gidaspow;\n/* dragLaw\n KochHill; */\nalphaMin", 1)
                    .replace('"dem.yaml"', '"dragLaw.yaml"', 1))
        p = run([FOAM], d, check=False)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:])

    def test_missing_dem_case_when_coupled(self):
        out = self.run_with("demcase", self.sub("coupling         none;", "coupling         twoWay;"))
        self.assertIn("entry 'demCase'", out)
        self.assertIn("does not exist", out)

    def test_unknown_swirl_type(self):
        out = self.run_with("swirl", self.sub("type        meanVelocity;", "type        torque;"))
        self.assertIn("valid choices for type: none fixedForce meanVelocity", out)


if __name__ == "__main__":
    unittest.main()

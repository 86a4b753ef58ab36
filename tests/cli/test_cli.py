"""Tests of the `slagdem` command: bad input, `check`, short runs of the shipped cases, restart.

Run by CTest as: /usr/bin/python3 -m unittest test_cli.<Class> with SLAGDEM (the binary) and
SLAGDEM_SOURCE (the source tree) in the environment; the ExactRestartOnTwo tests also need MPIRUN
(mpirun with its options, e.g. "mpirun --oversubscribe").
"""
import csv
import json
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import time
import unittest

import numpy as np

SLAGDEM = os.environ.get("SLAGDEM", "build/dem/slagdem")
SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
PY = "/usr/bin/python3"
MPIRUN = shlex.split(os.environ.get("MPIRUN", "mpirun --oversubscribe"))
REGIMES = ["nsp-nsw", "nsp-sw", "sp-nsw", "sp-sw"]
ENERGY_COLUMNS = ["step", "time", "t_over_tstar", "kinetic_energy"]
STATE_COLUMNS = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material".split(",")


def slagdem(*args, check=False, np=1):
    """Runs the slagdem command; on `np` processes through MPIRUN when np > 1."""
    cmd = [SLAGDEM, *args] if np == 1 else [*MPIRUN, "-np", str(np), SLAGDEM, *args]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return r


def case_path(regime, variant="slice"):
    return os.path.join(SRC, "cases", "body-force", regime, f"{variant}.yaml")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


BASE_CASE = open(case_path("nsp-nsw")).read()


def small_run(tmp):
    """A finished 20-step run of 50 particles of the NSP-NSW slice in tmp/r."""
    d = os.path.join(tmp, "r")
    slagdem("run", case_path("nsp-nsw"), "--out", d, "--quiet", "--set", "time.steps=20",
            "--set", "particles.count=50", check=True)
    return d


class BadInput(unittest.TestCase):
    """Every malformed input gives exit 2, a message naming file, line and key, and writes nothing."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-cli-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def expect_error(self, text, patterns, extra=(), name="bad.yaml"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        out = os.path.join(self.tmp, "out")
        r = slagdem("run", path, "--out", out, "--quiet", *extra)
        self.assertEqual(r.returncode, 2, f"expected exit 2, got {r.returncode}: {r.stderr}")
        for p in patterns:
            self.assertRegex(r.stderr, p)
        self.assertFalse(os.path.exists(out), "a run folder was written for bad input")
        self.assertEqual(sorted(os.listdir(self.tmp)), sorted(os.listdir(self.tmp)))
        leftovers = [e for e in os.listdir(self.tmp) if e not in (name, "start.csv")]
        self.assertEqual(leftovers, [], f"files left behind: {leftovers}")
        return r

    def replaced(self, old, new):
        self.assertIn(old, BASE_CASE)
        return BASE_CASE.replace(old, new, 1)

    def line_of(self, text, needle):
        for k, line in enumerate(text.splitlines(), 1):
            if needle in line:
                return k
        raise AssertionError(needle)

    def test_yaml_syntax(self):
        self.expect_error(self.replaced("z_boundary: periodic", "z_boundary: [periodic"), [r"bad\.yaml:\d+"])

    def test_unknown_key_suggests_nearest(self):
        t = self.replaced("restitution: 0.9, friction: 0.3, rolling_friction: 0.3",
                          "restitutoin: 0.9, friction: 0.3, rolling_friction: 0.3")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'restitutoin')}:", r"restitutoin", r"did you mean 'restitution'"])

    def test_wrong_type(self):
        t = self.replaced("count: 6050", "count: many")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'count: many')}:", r"particles\.count"])

    def test_negative_radius(self):
        t = self.replaced("radius: 1.0e-4", "radius: -1.0e-4")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'radius: -1.0e-4')}:", r"particles\.radius", r"> 0"])

    def test_restitution_out_of_range(self):
        t = self.replaced("restitution: 0.9, friction: 0.3, rolling_friction: 0.3",
                          "restitution: 1.5, friction: 0.3, rolling_friction: 0.3")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'restitution: 1.5')}:", r"restitution", r"\(0, 1\]"])

    def test_negative_friction(self):
        t = self.replaced("friction: 0.3, rolling_friction: 0.0", "friction: -0.3, rolling_friction: 0.0")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'friction: -0.3')}:", r"friction", r">= 0"])

    def test_cutoff_beyond_cylinder(self):
        t = self.replaced("cutoff_radius: 0.019", "cutoff_radius: 0.02")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'cutoff_radius: 0.02')}:", r"cutoff_radius", r"cylinder_radius"])

    def test_missing_material(self):
        t = self.replaced("  wall:     {density: 1100", "  slag:     {density: 1100")
        self.expect_error(t, [r"bad\.yaml:\d+", r"wall"])

    def test_repeated_pair(self):
        t = self.replaced("  - {pair: particle-wall,", "  - {pair: particle-particle, restitution: 0.5, friction: 0.1}\n  - {pair: particle-wall,")
        self.expect_error(t, [rf"bad\.yaml:\d+", r"particle-particle", r"(repeat|twice|more than once|duplicate)"])

    def test_missing_pair(self):
        t = re.sub(r"\n  - \{pair: particle-wall,[^\n]*", "", BASE_CASE)
        self.expect_error(t, [r"bad\.yaml", r"particle-wall"])

    def test_unknown_model_lists_choices(self):
        t = self.replaced("rolling: cdt", "rolling: cdtt")
        self.expect_error(t, [rf"bad\.yaml:{self.line_of(t, 'rolling: cdtt')}:", r"models\.rolling", r"epsd2"])

    def test_bad_override(self):
        self.expect_error(BASE_CASE, [r"--set", r"time\.dtt"], extra=("--set", "time.dtt=1e-9"))

    def test_impossible_insertion(self):
        t = self.replaced("count: 6050", "count: 12000")
        self.expect_error(t, [r"only \d+ of the 12000 particles fit"], extra=("--set", "particles.insertion.max_attempts_per_particle=2000"))

    def particle_file_case(self, rows):
        with open(os.path.join(self.tmp, "start.csv"), "w") as f:
            f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n" + "".join(r + "\n" for r in rows))
        return re.sub(r"  count: 6050\n", "", BASE_CASE).replace(
            "    type: random_cylinder\n    radius: 0.005              # m, R_ins\n    seed: 1\n",
            "    type: file\n    path: start.csv\n")

    def test_particle_file_bad_row(self):
        t = self.particle_file_case(["1,0.001,0,0.0005,0,0,0,0,0,0,1e-4,particle",
                                     "2,0.003,zero,0.0005,0,0,0,0,0,0,1e-4,particle"])
        self.expect_error(t, [r"start\.csv:3:3:", r"'y'", r"not a number"])

    def test_particle_file_nan(self):
        t = self.particle_file_case(["1,0.001,0,0.0005,nan,0,0,0,0,0,1e-4,particle"])
        self.expect_error(t, [r"start\.csv:2:5:", r"finite"])

    def test_particle_file_outside(self):
        t = self.particle_file_case(["1,0.01998,0,0.0005,0,0,0,0,0,0,1e-4,particle"])
        self.expect_error(t, [r"start\.csv:2:", r"not inside the cylinder"])

    def test_particle_touching_the_wall_is_accepted(self):
        # a saved state has wall contacts: an overlap of 0.2 R (below the 0.5 R guard) is valid
        t = self.particle_file_case(["1,0.01992,0,0.0005,0,0,0,0,0,0,1e-4,particle"])
        path = os.path.join(self.tmp, "touch.yaml")
        with open(path, "w") as f:
            f.write(t)
        r = slagdem("check", path)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 particles, valid", r.stdout)

    def test_existing_output_not_overwritten(self):
        out = os.path.join(self.tmp, "out")
        os.makedirs(out)
        with open(os.path.join(out, "keep.txt"), "w") as f:
            f.write("precious")
        r = slagdem("run", case_path("nsp-nsw"), "--out", out, "--quiet", "--set", "time.steps=10")
        self.assertEqual(r.returncode, 2)
        self.assertRegex(r.stderr, r"exists.*--force")
        self.assertEqual(os.listdir(out), ["keep.txt"])


class Check(unittest.TestCase):
    def test_every_shipped_case(self):
        for regime in REGIMES:
            for variant in ("slice", "full"):
                r = slagdem("check", case_path(regime, variant), check=True)
                # derived numbers of the study's setup: t* = 2.0e-4 s (the study's Section 3)
                m = re.search(r"t\* = sqrt\(l\*/a\*\)\s+([0-9.eE+-]+) s", r.stdout)
                self.assertIsNotNone(m, r.stdout)
                self.assertAlmostEqual(float(m.group(1)) / 2.0e-4, 1.0, delta=0.005)
                self.assertIn(f"name: {regime}-{variant}", r.stdout)


class SliceRuns(unittest.TestCase):
    """Each slice case for 2,000 steps: every output of the contract, readable by VTK."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-runs-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_slices_2000_steps(self):
        for regime in REGIMES:
            with self.subTest(regime=regime):
                out = os.path.join(self.tmp, regime)
                slagdem("run", case_path(regime), "--out", out, "--quiet", "--set", "time.steps=2000",
                        "--set", "output.energy_every=100", check=True)
                for f in ("case.resolved.yaml", "energy.csv", "particles.pvd", "final_state.csv", "summary.json", "wall_impacts.csv"):
                    self.assertTrue(os.path.isfile(os.path.join(out, f)), f)
                head, rows = read_csv(os.path.join(out, "energy.csv"))
                self.assertEqual(head[:4], ENERGY_COLUMNS)
                self.assertEqual([int(r[0]) for r in rows], list(range(0, 2001, 100)))
                head, rows = read_csv(os.path.join(out, "final_state.csv"))
                self.assertEqual(head, STATE_COLUMNS)
                self.assertEqual([int(r[0]) for r in rows], list(range(1, 6051)))
                self.assertTrue(all(r[11] == "particle" for r in rows))
                s = json.load(open(os.path.join(out, "summary.json")))
                self.assertEqual((s["particles"], s["steps"], s["dt"]), (6050, 2000, 1e-8))
                self.assertGreater(s["particle_steps_per_second"], 0)
                self.assertTrue(os.listdir(os.path.join(out, "checkpoints")))
                # the resolved case reads back and is valid
                slagdem("check", os.path.join(out, "case.resolved.yaml"), check=True)
                r = subprocess.run([PY, os.path.join(SRC, "tools", "plots", "check_vtk.py"),
                                    os.path.join(out, "particles.pvd"), "--expect-count", "6050"],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)


    def test_summary_is_json_for_any_name(self):
        # quotes, a backslash, a newline and non-ASCII text in the run's name
        name = 'a "quoted" \\ name\nwith a second line, 60° ü'
        case = os.path.join(self.tmp, "named.yaml")
        with open(case, "w", encoding="utf-8") as f:
            f.write(BASE_CASE.replace("name: nsp-nsw-slice", "name: " + json.dumps(name)))
        out = os.path.join(self.tmp, "named")
        slagdem("run", case, "--out", out, "--quiet", "--set", "time.steps=10", "--set", "particles.count=50", check=True)
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            s = json.load(f)
        self.assertEqual(s["name"], name)
        self.assertEqual(s["steps"], 10)


class Restart(unittest.TestCase):
    """N steps in one go and N/2 + restart N/2 give the same files, bit for bit."""

    def test_restart_continues_exactly(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-restart-")
        try:
            # particles on rings next to the wall with random velocities and spins, so that wall and
            # pair contacts (and their histories), neighbour rebuilds and particle re-sorting are all
            # in play across the restart
            write_wall_state(os.path.join(tmp, "start.csv"))
            case = file_start_case(tmp)
            common = ["--quiet", "--set", "output.energy_every=50", "--set", "neighbor.sort_every=2"]
            a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            slagdem("run", case, "--out", a, "--set", "time.steps=3000", *common, check=True)
            slagdem("run", case, "--out", b, "--set", "time.steps=1500", *common, check=True)
            slagdem("restart", b, "--steps", "1500", "--quiet", check=True)
            for f in ("final_state.csv", "energy.csv", "wall_impacts.csv"):
                with open(os.path.join(a, f)) as fa, open(os.path.join(b, f)) as fb:
                    self.assertEqual(fa.read(), fb.read(), f)
            head, rows = read_csv(os.path.join(b, "energy.csv"))
            steps = [int(r[0]) for r in rows]
            self.assertEqual(steps, list(range(0, 3001, 50)))  # no gap, no repeated row
            with open(os.path.join(a, "summary.json")) as f:
                sa = json.load(f)
            self.assertGreater(sa["wall_impacts"], 100, "the restart test must have wall contacts in play")
            self.assertGreater(sa["pair_impacts"], 100, "the restart test must have pair contacts in play")
            self.assertGreater(sa["particle_sorts"], 0)
        finally:
            shutil.rmtree(tmp)

    def test_impossible_ends_are_refused(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-restart-")
        try:
            d = small_run(tmp)
            before = {f: open(os.path.join(d, f), "rb").read() for f in ("energy.csv", "summary.json", "final_state.csv")}
            for args, what in ((["--end-tstar", "nan"], "--end-tstar"), (["--end-tstar", "inf"], "--end-tstar"),
                               (["--end-tstar", "1e300"], "at most"), (["--steps", "9000000000000000000"], "at most")):
                with self.subTest(args=args):
                    r = slagdem("restart", d, *args, "--quiet")
                    self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
                    self.assertIn(what, r.stderr)
                    for f, text in before.items():
                        self.assertEqual(open(os.path.join(d, f), "rb").read(), text, f)
        finally:
            shutil.rmtree(tmp)

    def test_finished_run_with_nothing_to_do(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-restart-")
        try:
            d = small_run(tmp)
            files = ("energy.csv", "summary.json", "final_state.csv", "wall_impacts.csv")
            before = {f: open(os.path.join(d, f), "rb").read() for f in files}
            r = slagdem("restart", d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("is finished at step 20", r.stderr)
            self.assertIn("nothing to do", r.stderr)
            self.assertIn(f"slagdem restart {d} --steps N", r.stderr)
            self.assertIn("--end-tstar T", r.stderr)
            for f, text in before.items():
                self.assertEqual(open(os.path.join(d, f), "rb").read(), text, f)
            # told how, it continues
            slagdem("restart", d, "--steps", "10", "--quiet", check=True)
            with open(os.path.join(d, "summary.json")) as f:
                self.assertEqual(json.load(f)["steps"], 30)
        finally:
            shutil.rmtree(tmp)


    def test_frames_carry_forces_and_contacts(self):
        """Each VTK frame holds every particle's force and contact counts of its step's force
        evaluation: the counts add up to energy.csv's pair_contacts (each pair twice) and
        wall_contacts of that step, and a particle with no contact carries the swirl force
        m w^2 (x - a y, y + a x, 0) inside r' and none outside it; wall.vtp is the cylinder."""
        import math
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
        tmp = tempfile.mkdtemp(prefix="slagdem-frames-")
        try:
            start = os.path.join(tmp, "start.csv")
            write_wall_state(start)
            with open(start, "a") as f:  # 24 particles at rest in the body-force region, far apart
                for k in range(24):
                    phi = 2 * math.pi * k / 24
                    f.write(f"{100000 + k},{0.01 * math.cos(phi)!r},{0.01 * math.sin(phi)!r},0.0005,0,0,0,0,0,0,0.0001,particle\n")
            case = file_start_case(tmp)
            run = os.path.join(tmp, "run")
            slagdem("run", case, "--out", run, "--quiet", "--set", "time.steps=1000", "--set",
                    "output={energy_every: 100, frame_every_tstar: 0.0025, checkpoint_every_tstar: 0}", check=True)
            head, rows = read_csv(os.path.join(run, "energy.csv"))
            energy = {int(r[0]): (int(r[head.index("pair_contacts")]), int(r[head.index("wall_contacts")])) for r in rows}
            frames = sorted(f for f in os.listdir(os.path.join(run, "particles")) if f.endswith(".vtp"))
            m = 1100 * 4 / 3 * math.pi * 1e-4 ** 3
            w2, a, cut = 200.0 ** 2, 2.29, 0.019
            checked = touching = 0
            for name in frames:
                step = int(name[6:-4])
                if step not in energy:
                    continue
                r = vtk.vtkXMLPolyDataReader()
                r.SetFileName(os.path.join(run, "particles", name))
                r.Update()
                pd, pts = r.GetOutput().GetPointData(), vtk_to_numpy(r.GetOutput().GetPoints().GetData())
                contacts = vtk_to_numpy(pd.GetArray("contacts"))
                wall = vtk_to_numpy(pd.GetArray("wall_contact"))
                force = vtk_to_numpy(pd.GetArray("force"))
                self.assertEqual((int(contacts.sum()), int(wall.sum())), (2 * energy[step][0], energy[step][1]), name)
                touching += int(contacts.sum()) + int(wall.sum())
                free = (contacts == 0) & (wall == 0)
                x, y = pts[free, 0], pts[free, 1]
                inside = (x * x + y * y < cut * cut)[:, None]
                want = np.where(inside, m * w2 * np.column_stack([x - a * y, y + a * x, 0 * x]), 0.0)
                np.testing.assert_allclose(force[free], want, rtol=1e-12, atol=1e-18, err_msg=name)
                self.assertGreaterEqual(int(inside.sum()), 24, name)
                checked += 1
            self.assertGreaterEqual(checked, 3)
            self.assertGreater(touching, 100, "the frames must hold contacts of both kinds")
            r = vtk.vtkXMLPolyDataReader()
            r.SetFileName(os.path.join(run, "wall.vtp"))
            r.Update()
            np.testing.assert_allclose(r.GetOutput().GetBounds(), (-0.02, 0.02, -0.02, 0.02, 0.0, 0.001), atol=1e-12)
        finally:
            shutil.rmtree(tmp)

    def test_energy_columns_without_tstar(self):
        """Without a swirl body force there is no t*: energy.csv has no t_over_tstar column, and a folder
        of an older slagdem that has it (with zeros) is continued with it."""
        tmp = tempfile.mkdtemp(prefix="slagdem-restart-")
        try:
            d = os.path.join(tmp, "r")
            slagdem("run", case_path("nsp-nsw"), "--out", d, "--quiet", "--set", "time.steps=20", "--set",
                    "particles.count=50", "--set", "body_force.type=none",
                    "--set", "output={energy_every: 10, frame_every_tstar: 0, checkpoint_every_tstar: 0}", check=True)
            head, rows = read_csv(os.path.join(d, "energy.csv"))
            self.assertNotIn("t_over_tstar", head)
            self.assertEqual([len(r) for r in rows], [len(head)] * 3)
            slagdem("restart", d, "--steps", "10", "--quiet", check=True)
            head, rows = read_csv(os.path.join(d, "energy.csv"))
            self.assertNotIn("t_over_tstar", head)
            self.assertEqual([int(r[0]) for r in rows], [0, 10, 20, 30])
            # the older layout: a t_over_tstar column of zeros, kept when the run goes on
            with open(os.path.join(d, "energy.csv")) as f:
                lines = f.read().splitlines()
            legacy = [lines[0].replace("step,time,", "step,time,t_over_tstar,")]
            legacy += [",".join(r.split(",")[:2] + ["0"] + r.split(",")[2:]) for r in lines[1:]]
            with open(os.path.join(d, "energy.csv"), "w") as f:
                f.write("\n".join(legacy) + "\n")
            slagdem("restart", d, "--steps", "10", "--quiet", check=True)
            head, rows = read_csv(os.path.join(d, "energy.csv"))
            self.assertEqual(head[:4], ENERGY_COLUMNS)
            self.assertEqual([int(r[0]) for r in rows], [0, 10, 20, 30, 40])
            self.assertEqual([len(r) for r in rows], [len(head)] * 5)
            self.assertEqual(rows[-1][2], "0")
        finally:
            shutil.rmtree(tmp)


class StepLimit(unittest.TestCase):
    """SLAGDEM_MAX_STEPS: runs for trying commands, shortened and marked as such."""

    def run_limited(self, n, *args):
        env = dict(os.environ, SLAGDEM_MAX_STEPS=str(n))
        return subprocess.run([SLAGDEM, *args], capture_output=True, text=True, timeout=600, env=env)

    def test_runs_restarts_and_times_beyond_them(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-limit-")
        try:
            d = os.path.join(tmp, "r")
            r = self.run_limited(30, "run", case_path("nsp-nsw"), "--out", d, "--set", "particles.count=50")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("SLAGDEM_MAX_STEPS=30: this run ends at step 30 (t/t* = 0.0015)", r.stderr)
            with open(os.path.join(d, "summary.json")) as f:
                j = json.load(f)
            self.assertEqual((j["steps"], j["shortened_by_max_steps"]), (30, 30))
            _, rows = read_csv(os.path.join(d, "energy.csv"))
            self.assertEqual(int(rows[-1][0]), 30)
            # a restart goes 30 steps further, towards the end asked for
            r = self.run_limited(30, "restart", d, "--end-tstar", "150", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d, "summary.json")) as f:
                self.assertEqual(json.load(f)["steps"], 60)
            # a time beyond the shortened run: its last frame, with a warning; refused without the variable
            r = self.run_limited(30, "analyze", d, "--tstar", "50", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertRegex(r.stderr, r"SLAGDEM_MAX_STEPS=30 is set, so the nearest one, 0\.003\d*, is used")
            r = slagdem("analyze", d, "--tstar", "50", "--quiet")
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("no frame near t/t* = 50", r.stderr)
            # unshortened (no variable), the run goes to the end asked for and loses the mark
            slagdem("restart", d, "--steps", "10", "--quiet", check=True)
            with open(os.path.join(d, "summary.json")) as f:
                j = json.load(f)
            self.assertEqual(j["steps"], 70)
            self.assertNotIn("shortened_by_max_steps", j)
            # a limit beyond the run's end changes nothing
            d2 = os.path.join(tmp, "r2")
            r = self.run_limited(1000, "run", case_path("nsp-nsw"), "--out", d2, "--quiet", "--set", "time.steps=20",
                                 "--set", "particles.count=50")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(d2, "summary.json")) as f:
                j = json.load(f)
            self.assertEqual(j["steps"], 20)
            self.assertNotIn("shortened_by_max_steps", j)
        finally:
            shutil.rmtree(tmp)

    def test_bad_values_are_refused_before_anything_is_written(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-limit-")
        try:
            for bad in ("0", "-5", "2k", "1e3", " "):
                d = os.path.join(tmp, "r")
                r = self.run_limited(bad, "run", case_path("nsp-nsw"), "--out", d, "--quiet")
                self.assertEqual(r.returncode, 2, (bad, r.stderr))
                self.assertIn(f"SLAGDEM_MAX_STEPS (environment): expected a whole number of steps >= 1, got '{bad}'",
                              r.stderr)
                self.assertFalse(os.path.exists(d), bad)
        finally:
            shutil.rmtree(tmp)


class PhysicalFaults(unittest.TestCase):
    """A run that goes physically wrong stops with exit 3 and a message naming the particle, where it is,
    the step and time, and what to change; never NaN in the outputs."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-faults-")

    def test_non_finite_states_stop_the_run(self):
        # extreme densities (a mass of ~1e-312 kg or ~1e297 kg) make velocities or positions non-finite
        # within a step; the run must stop with exit 3 naming a particle, and write no NaN
        for density in ("1e-300", "1e308"):
            with self.subTest(density=density):
                out = os.path.join(self.tmp, "dens" + density)
                r = slagdem("run", case_path("nsp-nsw"), "--out", out, "--quiet", "--set",
                            f"materials.particle.density={density}", "--set", "time.steps=3000",
                            "--set", "particles.count=500")
                self.assertEqual(r.returncode, 3, r.stderr)
                self.assertRegex(r.stderr, r"particle \d+ .*has a non-finite (mass, )?position, velocity or spin")
                for f in ("energy.csv", "final_state.csv", "summary.json"):
                    p = os.path.join(out, f)
                    if os.path.exists(p):
                        self.assertNotRegex(open(p).read().lower(), r"\bnan\b|\binf\b", f)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_rows(self, rows, *extra):
        start = os.path.join(self.tmp, "start.csv")
        with open(start, "w") as f:
            f.write(",".join(STATE_COLUMNS) + "\n" + "".join(r + "\n" for r in rows))
        out = os.path.join(self.tmp, "out")
        r = slagdem("run", case_path("nsp-nsw"), "--out", out, "--quiet", "--set", "body_force.type=none",
                    "--set", f"particles.insertion={{type: file, path: {start}}}", "--set", f"particles.count={len(rows)}",
                    "--set", "time.steps=3000", "--set", "output={energy_every: 100}", *extra)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("slagdem: physical fault: ", r.stderr)
        self.assertNotRegex(r.stderr, r"(?i)\bnan\b|Traceback|terminate called")
        energy = os.path.join(out, "energy.csv")
        if os.path.exists(energy):
            with open(energy) as f:
                self.assertNotIn("nan", f.read().lower())
        return r.stderr, out

    def test_excessive_overlap(self):
        # a head-on impact at 10 m/s against an overlap guard of 1 % of R
        err, out = self.run_rows(["1,0.001,0,0.0005,5,0,0,0,0,0,1e-4,particle", "2,0.00125,0,0.0005,-5,0,0,0,0,0,1e-4,particle"],
                                 "--set", "guards.max_overlap_fraction=0.01")
        self.assertRegex(err, r"excessive overlap at step \d+ \(t = [0-9.e-]+ s\): particle 1 at \(0\.001\d*, 0, 0\.0005\) m "
                              r"overlaps particle 2 by [0-9.e-]+ m = 0\.01\d* R \(limit 0\.01 R\)")
        self.assertIn("reduce time.dt (now 1e-08 s)", err)
        self.assertIn(f"`slagdem restart` continues", err)
        self.assertTrue(os.path.isfile(os.path.join(out, "case.resolved.yaml")))
        self.assertFalse(os.path.exists(os.path.join(out, "final_state.csv")), "a faulted run looks finished")

    def test_particle_through_the_wall(self):
        # 20 km/s outward next to the wall: two radii per step, through the wall within a step
        err, out = self.run_rows(["1,0.0197,0,0.0005,20000,0,0,0,0,0,1e-4,particle"])
        self.assertRegex(err, r"at step \d+ \(t = [0-9.e-]+ s\): particle 1 at \(0\.020\d*, 0, 0\.0005\) m overlaps the "
                              r"cylinder wall")
        self.assertRegex(err, r"Particle 1 is outside the cylinder \(at radius 0\.020\d* m > 0\.02 m\): it went through "
                              r"the wall within one step; it moves at 2e\+04 m/s")
        self.assertIn("reduce time.dt", err)
        self.assertFalse(os.path.exists(os.path.join(out, "final_state.csv")))

    def test_time_step_too_large_for_the_contact_time(self):
        # at 5e-7 s a wall contact at 20 m/s lasts two steps: refused before anything is written
        err, out = self.run_rows(["1,0.0198,0,0.0005,20,0,0,0,0,0,1e-4,particle"], "--set", "time.dt=5e-7")
        self.assertRegex(err, r"time step too large for the contact time, at step 0 \(the start\): particle 1 at "
                              r"\(0\.0198, 0, 0\.0005\) m, moving at 20 m/s at the start hits the wall in a Hertz contact "
                              r"of [0-9.e-]+ s, 1\.9 steps of time\.dt = 5e-07 s \(--set time\.dt=5e-7\)")
        self.assertRegex(err, r"Set time\.dt to at most 9\.\de-08 s")
        self.assertFalse(os.path.exists(out), "a run folder was written for a refused time step")


class Matching(unittest.TestCase):
    """time.t_star (the t* of a case without a turning swirl, as the coupled cases give it) and
    `analyze --wall-reached N` (the state at which N particles had reached the wall)."""

    def test_time_scale_without_the_swirl(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-tstar-")
        try:
            d = os.path.join(tmp, "r")
            slagdem("run", case_path("nsp-nsw"), "--out", d, "--quiet", "--set", "time.steps=20", "--set",
                    "particles.count=50", "--set", "body_force.type=none", "--set", "time.t_star=2e-4",
                    "--set", "output={energy_every: 10, frame_every_tstar: 0, checkpoint_every_tstar: 0}", check=True)
            head, rows = read_csv(os.path.join(d, "energy.csv"))
            self.assertEqual(head[:4], ENERGY_COLUMNS)
            self.assertAlmostEqual(float(rows[-1][2]), 20 * 1e-8 / 2e-4, delta=1e-15)
            r = slagdem("analyze", d, "--quiet", check=True)
            with open(os.path.join(d, "analysis", "analysis.json")) as f:
                a = json.load(f)
            self.assertEqual(a["run"]["t_star"], 2e-4)
            self.assertNotIn("no t*", a["equilibrium"]["reason"])
            r = slagdem("run", case_path("nsp-nsw"), "--out", os.path.join(tmp, "bad"), "--set", "time.t_star=2e-4")
            self.assertEqual(r.returncode, 2)
            self.assertIn("at key 'time.t_star'", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(tmp, "bad")))
        finally:
            shutil.rmtree(tmp)

    def test_wall_reached(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-reached-")
        try:
            start = os.path.join(tmp, "start.csv")
            write_wall_state(start)
            run = os.path.join(tmp, "run")
            slagdem("run", file_start_case(tmp), "--out", run, "--quiet", "--set", "time.steps=1000", "--set",
                    "output={energy_every: 100, frame_every_tstar: 0.0025, checkpoint_every_tstar: 0}", check=True)
            _head, rows = read_csv(os.path.join(run, "wall_impacts.csv"))
            steps = sorted(int(r[1]) for r in rows)
            self.assertGreater(len(steps), 100)
            frames = sorted(int(f[6:-4]) for f in os.listdir(os.path.join(run, "particles")) if f.endswith(".vtp"))
            for n in (1, 50, len(steps)):
                out = os.path.join(tmp, f"a{n}")
                slagdem("analyze", run, "--wall-reached", str(n), "--out", out, "--quiet", check=True)
                with open(os.path.join(out, "analysis.json")) as f:
                    frame = json.load(f)["frame"]
                want = min(frames, key=lambda s: (abs(s - steps[n - 1]), s))
                self.assertEqual(frame["step"], want, f"--wall-reached {n}: particle {n} at step {steps[n - 1]}")
                self.assertEqual(frame["kind"], "frame (--wall-reached)")
            r = slagdem("analyze", run, "--wall-reached", str(len(steps) + 1), "--out", os.path.join(tmp, "x"))
            self.assertEqual(r.returncode, 2)
            self.assertIn(f"only {len(steps)} particles have reached the wall", r.stderr)
            r = slagdem("compare", run, run, "--labels", "a", "b", "--wall-reached", "50", "--out",
                        os.path.join(tmp, "cmp"), "--no-plots", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
        finally:
            shutil.rmtree(tmp)


def first_difference(a, b):
    """The first line where two texts differ, for a readable failure message."""
    la, lb = a.splitlines(), b.splitlines()
    for k, (x, y) in enumerate(zip(la, lb), 1):
        if x != y:
            return f"line {k}: {x!r} != {y!r}"
    return f"{len(la)} lines against {len(lb)}"


def assert_same_run(test, a, b, label=""):
    """Two run folders hold the same outputs bit for bit: energy.csv, final_state.csv, wall_impacts.csv,
    the frame list and every frame, and summary.json except its timings."""
    for f in ("energy.csv", "final_state.csv", "wall_impacts.csv", "particles.pvd"):
        with open(os.path.join(a, f), "rb") as fa, open(os.path.join(b, f), "rb") as fb:
            ta, tb = fa.read(), fb.read()
        test.assertTrue(ta == tb, f"{label}{f} differs: {first_difference(ta.decode(), tb.decode())}")
    fa = sorted(os.listdir(os.path.join(a, "particles")))
    test.assertEqual(fa, sorted(os.listdir(os.path.join(b, "particles"))), f"{label}frame files differ")
    for f in fa:
        with open(os.path.join(a, "particles", f), "rb") as x, open(os.path.join(b, "particles", f), "rb") as y:
            test.assertTrue(x.read() == y.read(), f"{label}frame {f} differs")
    timing = ("wall_seconds", "particle_steps_per_second", "steps_this_segment", "compute_seconds_per_process",
              "communication_seconds_per_process", "imbalance_compute_seconds", "migrations_this_segment")
    with open(os.path.join(a, "summary.json")) as x, open(os.path.join(b, "summary.json")) as y:
        sa, sb = json.load(x), json.load(y)
    test.assertEqual({k: v for k, v in sa.items() if k not in timing},
                     {k: v for k, v in sb.items() if k not in timing}, f"{label}summary.json differs")


class ExactRestart(unittest.TestCase):
    """Each regime's slice case: N steps in one go, and N/2 steps followed by `slagdem restart` for N/2,
    give the same outputs bit for bit. The output intervals (energy every 70 steps, a frame every ~700
    steps, a checkpoint every ~1000) do not divide N/2, so the restart must carry the output schedule
    and drop the rows and frames that only the end of the first half wrote.
    Two starts per regime: the shipped random insertion, and particles next to the wall (from
    write_wall_state), so that each regime's wall and pair contact histories are in play."""

    N = 3000
    NP = 1  # processes of every run
    SCHEDULE = ["--quiet", "--set", "output.energy_every=70", "--set", "output.frame_every_tstar=0.035",
                "--set", "output.checkpoint_every_tstar=0.05"]

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-exact-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def compare(self, regime, start, extra):
        a, b = os.path.join(self.tmp, f"{start}-a"), os.path.join(self.tmp, f"{start}-b")
        case = case_path(regime)
        np = self.NP
        slagdem("run", case, "--out", a, "--set", f"time.steps={self.N}", *self.SCHEDULE, *extra, check=True, np=np)
        slagdem("run", case, "--out", b, "--set", f"time.steps={self.N // 2}", *self.SCHEDULE, *extra, check=True, np=np)
        slagdem("restart", b, "--steps", str(self.N - self.N // 2), "--quiet", check=True, np=np)
        assert_same_run(self, a, b, f"{regime} ({start}): ")
        head, rows = read_csv(os.path.join(b, "energy.csv"))
        self.assertEqual([int(r[0]) for r in rows], list(range(0, self.N, 70)) + [self.N])
        return a, rows

    def check_regime(self, regime):
        self.compare(regime, "insertion", [])
        state = os.path.join(self.tmp, "start.csv")
        write_wall_state(state)
        with open(state) as f:
            n = sum(1 for _ in f) - 1
        a, rows = self.compare(regime, "wall", ["--set", f"particles.insertion={{type: file, path: {state}}}",
                                                "--set", f"particles.count={n}", "--set", "neighbor.sort_every=2"])
        # contacts of both kinds are open at the restart step
        half = [r for r in rows if int(r[0]) == self.N // 2 - self.N // 2 % 70]
        self.assertGreater(int(half[0][6]), 0, "no pair contact open near the restart")
        self.assertGreater(int(half[0][7]), 0, "no wall contact open near the restart")
        with open(os.path.join(a, "summary.json")) as f:
            s = json.load(f)
        self.assertGreater(s["wall_impacts"], 100)
        self.assertGreater(s["pair_impacts"], 100)
        self.assertGreater(s["particle_sorts"], 0)
        self.assertEqual(s.get("processes", 1), self.NP, "the runs went on the wrong number of processes")

    def test_nsp_nsw(self):
        self.check_regime("nsp-nsw")

    def test_nsp_sw(self):
        self.check_regime("nsp-sw")

    def test_sp_nsw(self):
        self.check_regime("sp-nsw")

    def test_sp_sw(self):
        self.check_regime("sp-sw")


class ExactRestartOnTwo(ExactRestart):
    """The same comparisons with every run and restart on two processes (mpirun -np 2, two azimuthal
    sectors): each process's particles, their pair and wall histories and the ghosts across the sector
    boundaries go through the checkpoint and come back the same."""

    NP = 2


class CrashSafety(unittest.TestCase):
    """A run killed with SIGKILL in the middle of a checkpoint, stopped by SIGINT/SIGTERM, left with a
    damaged newest checkpoint, or stopped by a full disk continues with `slagdem restart` to the outputs
    of the run that never stopped (the nsp-nsw slice case from particles next to the wall, 3,000 steps,
    a checkpoint every 1,000)."""

    N = 3000

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-crash-")
        state = os.path.join(cls.tmp, "start.csv")
        write_wall_state(state)
        with open(state) as f:
            n = sum(1 for _ in f) - 1
        cls.args = ["--quiet", "--set", f"particles.insertion={{type: file, path: {state}}}", "--set", f"particles.count={n}",
                    "--set", "output.energy_every=70", "--set", "output.frame_every_tstar=0.035",
                    "--set", "output.checkpoint_every_tstar=0.05"]
        cls.ref = os.path.join(cls.tmp, "ref")
        slagdem("run", case_path("nsp-nsw"), "--out", cls.ref, "--set", f"time.steps={cls.N}", *cls.args, check=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def ckpt(self, run, step):
        return os.path.join(run, "checkpoints", f"step-{step:012d}.ckpt")

    def test_a_checkpoint_belongs_to_its_run(self):
        # three ways to hand a run a checkpoint that is not its own; each refused with exit 2, the folder kept
        base = os.path.join(self.tmp, "own")
        slagdem("run", case_path("nsp-nsw"), "--out", base, "--set", "time.steps=2000", *self.args, check=True)
        other = os.path.join(self.tmp, "other")
        slagdem("run", case_path("nsp-nsw"), "--out", other, "--quiet", "--set", "time.steps=2000",
                "--set", "particles.count=300", "--set", "output.checkpoint_every_tstar=0.05", check=True)

        def fresh(name):
            d = os.path.join(self.tmp, name)
            shutil.rmtree(d, ignore_errors=True)
            shutil.copytree(base, d)
            return d

        # (1) another run's checkpoint (another particle count and case) copied in as the newest
        d = fresh("foreign")
        shutil.copy(self.ckpt(other, 2000), self.ckpt(d, 2500))
        # (2) case.resolved.yaml edited after the run started
        e = fresh("edited")
        path = os.path.join(e, "case.resolved.yaml")
        text = open(path).read()
        with open(path, "w") as f:
            f.write(text.replace("restitution: 0.9", "restitution: 0.5", 1))
        # (3) a checkpoint renamed to a later step
        n = fresh("renamed")
        os.rename(self.ckpt(n, 2000), self.ckpt(n, 2600))
        for run, says in ((d, "written by a run of another case"), (e, "case.resolved.yaml was edited"),
                          (n, "the file's name says step 2600, its content step 2000")):
            with self.subTest(run=os.path.basename(run)):
                before = {f: open(os.path.join(run, f), "rb").read() for f in ("energy.csv", "case.resolved.yaml")}
                r = slagdem("restart", run, "--steps", "100", "--quiet")
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(says, r.stderr)
                for f, b in before.items():
                    self.assertEqual(open(os.path.join(run, f), "rb").read(), b, f)

    def test_one_writer_per_run_folder(self):
        # a second process that would write the folder of a running run (restart, run --force) is refused
        # and changes nothing; a run killed with SIGKILL leaves no lock behind
        run = os.path.join(self.tmp, "locked")
        p = subprocess.Popen([SLAGDEM, "run", case_path("nsp-nsw"), "--out", run, "--set", "time.end_tstar=40",
                              "--quiet", "--set", "particles.count=2000"], stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.time() + 60
            while not os.path.isfile(os.path.join(run, "energy.csv")) and time.time() < deadline:
                time.sleep(0.02)
            case_text = open(os.path.join(run, "case.resolved.yaml")).read()
            for args in (["restart", run, "--quiet"],
                         ["run", case_path("sp-sw"), "--out", run, "--force", "--quiet", "--set", "time.steps=5"]):
                with self.subTest(args=args[0]):
                    r = slagdem(*args)
                    self.assertEqual(r.returncode, 2, r.stderr)
                    self.assertIn("being written by another slagdem process", r.stderr)
                    self.assertEqual(open(os.path.join(run, "case.resolved.yaml")).read(), case_text)
            self.assertIsNone(p.poll(), "the first run must still be running")
        finally:
            p.kill()
            p.wait()
        # the lock died with the killed process: the folder can be replaced now
        r = slagdem("run", case_path("nsp-nsw"), "--out", run, "--force", "--quiet", "--set", "time.steps=5")
        self.assertEqual(r.returncode, 0, r.stderr)

    def no_temporary_files(self, run):
        left = [os.path.join(d, f) for d, _, fs in os.walk(run) for f in fs if f.endswith(".tmp")]
        self.assertEqual(left, [], "temporary files left behind")

    def test_sigkill_in_the_middle_of_a_checkpoint(self):
        run = os.path.join(self.tmp, "killed")
        env = dict(os.environ, SLAGDEM_TEST_ABORT_IN_CHECKPOINT="2")  # the checkpoint at step 2000
        r = subprocess.run([SLAGDEM, "run", case_path("nsp-nsw"), "--out", run, "--set", f"time.steps={self.N}", *self.args],
                           env=env, capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, -9, f"expected death by SIGKILL: {r.returncode} {r.stderr}")
        self.assertTrue(os.path.isfile(self.ckpt(run, 1000)))
        self.assertFalse(os.path.exists(self.ckpt(run, 2000)), "a half-written checkpoint took the checkpoint's name")
        self.assertTrue(0 < os.path.getsize(self.ckpt(run, 2000) + ".tmp") < os.path.getsize(self.ckpt(run, 1000)))
        self.assertFalse(os.path.exists(os.path.join(run, "final_state.csv")))
        with open(os.path.join(run, "energy.csv"), "a") as f:
            f.write("21")  # as if the kill had come while a row was being written
        r = slagdem("restart", run)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("from step-000000001000.ckpt", r.stderr)
        assert_same_run(self, self.ref, run, "killed mid-checkpoint: ")
        self.no_temporary_files(run)

    def test_damaged_newest_checkpoint(self):
        for damage in ("truncated", "checksum mismatch"):
            with self.subTest(damage=damage):
                run = os.path.join(self.tmp, damage.replace(" ", "-"))
                slagdem("run", case_path("nsp-nsw"), "--out", run, "--set", "time.steps=2500", *self.args, check=True)
                newest = self.ckpt(run, 2500)
                self.assertEqual(sorted(os.listdir(os.path.dirname(newest))),
                                 [os.path.basename(self.ckpt(run, 2000)), os.path.basename(newest)])
                with open(newest, "r+b") as f:
                    size = os.path.getsize(newest)
                    if damage == "truncated":
                        f.truncate(size // 2)
                    else:
                        f.seek(size // 2)
                        b = f.read(1)
                        f.seek(size // 2)
                        f.write(bytes([b[0] ^ 0x10]))
                r = slagdem("restart", run, "--steps", str(self.N - 2000))
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertRegex(r.stderr, rf"warning: checkpoint {re.escape(newest)} is unusable: {damage}.*"
                                           r"trying the previous one")
                self.assertIn("from step-000000002000.ckpt", r.stderr)
                self.assertTrue(os.path.isfile(newest + ".damaged"), "the damaged checkpoint was not set aside")
                assert_same_run(self, self.ref, run, f"{damage}: ")

    def test_every_checkpoint_damaged(self):
        """Both checkpoints damaged: refused (exit 2) with the true reason, without advising --force (which
        would replace the run folder), the folder and its outputs kept."""
        run = os.path.join(self.tmp, "all-damaged")
        slagdem("run", case_path("nsp-nsw"), "--out", run, "--set", "time.steps=2500", *self.args, check=True)
        ckpts = [self.ckpt(run, 2000), self.ckpt(run, 2500)]
        for c in ckpts:
            with open(c, "r+b") as f:
                f.truncate(os.path.getsize(c) // 2)
        before = {f: open(os.path.join(run, f), "rb").read() for f in ("energy.csv", "final_state.csv", "summary.json")}
        r = slagdem("restart", run, "--steps", "500")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("every checkpoint in", r.stderr)
        self.assertIn("is damaged", r.stderr)
        self.assertNotIn("--force", r.stderr)
        self.assertIn(f"slagdem run {run}/case.resolved.yaml --out", r.stderr)
        for f, b in before.items():
            self.assertEqual(open(os.path.join(run, f), "rb").read(), b, f"{f} changed")
        for c in ckpts:
            self.assertTrue(os.path.isfile(c + ".damaged"), c)

    def test_sigint_and_sigterm_stop_with_a_checkpoint(self):
        import signal
        import time
        for sig in (signal.SIGINT, signal.SIGTERM):
            with self.subTest(signal=sig.name):
                run = os.path.join(self.tmp, sig.name)
                p = subprocess.Popen([SLAGDEM, "run", case_path("nsp-nsw"), "--out", run, "--set", f"time.steps={self.N}",
                                      *self.args], stderr=subprocess.PIPE, text=True)
                while p.poll() is None and not os.path.exists(self.ckpt(run, 1000)):
                    time.sleep(0.001)
                # held while the signal is sent, so that it arrives well before the run's end (step 3000)
                p.send_signal(signal.SIGSTOP)
                p.send_signal(sig)
                p.send_signal(signal.SIGCONT)
                err = p.communicate(timeout=600)[1]
                self.assertNotEqual(p.returncode, 0, "the run ended before the signal came: the test did not test the stop")
                self.assertEqual(p.returncode, 130, err)
                m = re.search(rf"stopped by signal {int(sig)} at step (\d+); checkpoint written\. Resume with: "
                              rf"slagdem restart {re.escape(run)}\n", err)
                self.assertIsNotNone(m, err)
                self.assertTrue(os.path.isfile(self.ckpt(run, int(m.group(1)))))
                self.assertFalse(os.path.exists(os.path.join(run, "final_state.csv")))
                slagdem("restart", run, "--quiet", check=True)
                assert_same_run(self, self.ref, run, f"{sig.name}: ")

    def test_full_disk_while_running(self):
        # (a failure, not a skip, where there is no /dev/full: the test would otherwise pass unchecked)
        self.assertTrue(os.path.exists("/dev/full"), "this test needs /dev/full, the device whose writes fail with ENOSPC")
        run = os.path.join(self.tmp, "full")
        slagdem("run", case_path("nsp-nsw"), "--out", run, "--set", "time.steps=2000", *self.args, check=True)
        trap = self.ckpt(run, 3000) + ".tmp"
        os.symlink("/dev/full", trap)  # the next checkpoint is written into a full device
        r = slagdem("restart", run, "--steps", "1000", "--quiet")
        self.assertEqual(r.returncode, 4, r.stderr)
        self.assertIn(f"cannot write {trap}: No space left on device", r.stderr)
        self.assertIn(f"continue with `slagdem restart {run}`", r.stderr)
        self.assertNotRegex(r.stderr, r"Traceback|terminate called|Aborted|what\(\)")
        self.assertFalse(os.path.exists(self.ckpt(run, 3000)))
        self.assertFalse(os.path.lexists(trap), "the failed temporary file was left behind")
        slagdem("restart", run, "--steps", "1000", "--quiet", check=True)  # from the checkpoint at step 2000
        assert_same_run(self, self.ref, run, "after a full disk: ")

    def test_file_size_limit_while_running(self):
        """A file-size limit (ulimit -f) is reported like a full disk: exit 4, the file named, the folder
        continued from its last checkpoint once the limit is lifted."""
        import resource
        run = os.path.join(self.tmp, "fsize")
        slagdem("run", case_path("nsp-nsw"), "--out", run, "--set", "time.steps=2000", *self.args, check=True)
        limit = os.path.getsize(self.ckpt(run, 2000)) - 1  # the next checkpoint (no smaller) cannot be written

        def limited():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
        r = subprocess.run([SLAGDEM, "restart", run, "--steps", "1000", "--quiet"], capture_output=True, text=True,
                           preexec_fn=limited, timeout=600)
        self.assertEqual(r.returncode, 4, r.stderr)
        self.assertIn("File too large", r.stderr)
        self.assertIn(f"continue with `slagdem restart {run}`", r.stderr)
        self.assertNotRegex(r.stderr, r"Traceback|terminate called|Aborted|what\(\)")
        self.assertFalse(os.path.exists(self.ckpt(run, 3000)))
        slagdem("restart", run, "--steps", "1000", "--quiet", check=True)  # from the checkpoint at step 2000
        assert_same_run(self, self.ref, run, "after a file-size limit: ")


def file_start_case(tmp):
    """tmp/case.yaml: the SP-SW slice case with its particles from tmp/start.csv."""
    text = re.sub(r"  count: 6050\n", "", open(case_path("sp-sw")).read()).replace(
        "    type: random_cylinder\n    radius: 0.005              # m, R_ins\n    seed: 1\n",
        "    type: file\n    path: start.csv\n")
    case = os.path.join(tmp, "case.yaml")
    with open(case, "w") as f:
        f.write(text)
    return case


def write_wall_state(path, seed=7):
    """Particles of radius 1e-4 m on rings near the wall (non-overlapping), random velocities
    of ~2 m/s with an outward part, random spins of ~1e3 rad/s."""
    import math
    import random
    rng = random.Random(seed)
    rows, pid = [], 1
    for ring in range(4):
        rho = 0.01989 - ring * 0.00024
        n = int(2 * math.pi * rho / 0.00024)
        for k in range(n):
            for z in (0.00015, 0.00048, 0.00081):
                phi = 2 * math.pi * (k + 0.5 * (ring % 2)) / n
                x, y = rho * math.cos(phi), rho * math.sin(phi)
                vr, vt, vz = rng.uniform(0.5, 2.0), rng.uniform(-2, 2), rng.uniform(-1, 1)
                vx = vr * math.cos(phi) - vt * math.sin(phi)
                vy = vr * math.sin(phi) + vt * math.cos(phi)
                w = [rng.uniform(-1e3, 1e3) for _ in range(3)]
                rows.append(f"{pid},{x!r},{y!r},{z!r},{vx!r},{vy!r},{vz!r},{w[0]!r},{w[1]!r},{w[2]!r},0.0001,particle")
                pid += 1
    with open(path, "w") as f:
        f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n" + "\n".join(rows) + "\n")


if __name__ == "__main__":
    unittest.main()

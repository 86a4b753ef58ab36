"""Runs of `slagdem` on several processes (mpirun -np K), compared with runs on one.

Run by CTest as: /usr/bin/python3 -m unittest -v test_mpi_runs.<Class> with SLAGDEM (the binary),
SLAGDEM_SOURCE (the source tree) and MPIRUN (mpirun with its options, e.g. "mpiexec --oversubscribe")
in the environment; as root, OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 too.

The start is a dense layer of 4500 sticky particles (the SP-NSW coefficients) thrown at the wall
(tools/liggghts/make_state.py), so that thousands of pair and wall contacts start within the
window. Summation order differs between process counts (forces on a particle, the energy sums),
so the runs agree to round-off, not bit for bit: the tests require 1e-9 relative over the window.
Beyond it, the runs of a chaotic granular flow part exponentially; there a run on K processes is
judged against one-process runs from the same start changed by round-off (every velocity times
1 + 1e-15): it must not part from the one-process run faster than those do (BeyondTheWindow).
"""
import csv
import json
import os
import re
import shlex
import shutil
import signal
import struct
import subprocess
import tempfile
import time
import unittest

SLAGDEM = os.environ.get("SLAGDEM", "build/dem/slagdem")
SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
MPIRUN = shlex.split(os.environ.get("MPIRUN", "mpirun --oversubscribe"))
PY = "/usr/bin/python3"
CASE = os.path.join(SRC, "cases", "body-force", "sp-nsw", "slice.yaml")
N = 4500
TOL = 1e-9


def slagdem(*args, np=1, check=False, timeout=900):
    cmd = ([SLAGDEM] if np == 1 else MPIRUN + ["-np", str(np), SLAGDEM]) + list(args)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return r


def make_state(path, n=N, seed=99, perturb=0.0):
    """A dense layer near the wall, moving towards it and spinning (1-3 m/s, 1e3-1e4 rad/s); with
    `perturb` every velocity and spin multiplied by (1 + perturb)."""
    subprocess.run([PY, os.path.join(SRC, "tools", "liggghts", "make_state.py"), "--n", str(n), "--seed", str(seed),
                    "--rho-min", "0.0193", "--rho-max", "0.01988", "--near-wall-fraction", "0.3",
                    f"--perturb={perturb!r}", "--csv", path, "--data", path + ".data"],
                   check=True, capture_output=True)


def start_args(state, steps, energy_every=20, frame_steps=1000, checkpoint_steps=2500):
    # t* = 2e-4 s and dt = 1e-8 s: one t* is 20000 steps
    return ["--quiet", "--set", f"particles.insertion={{type: file, path: {state}}}", "--set", f"particles.count={N}",
            "--set", f"time.steps={steps}", "--set", f"output.energy_every={energy_every}",
            "--set", f"output.frame_every_tstar={frame_steps / 20000}",
            "--set", f"output.checkpoint_every_tstar={checkpoint_steps / 20000}"]


def energy_rows(run):
    with open(os.path.join(run, "energy.csv"), newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def final_state(run):
    with open(os.path.join(run, "final_state.csv"), newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def vtp_ids(path):
    """The id array of a frame (VTK XML PolyData, appended raw, UInt64 headers), read directly."""
    with open(path, "rb") as f:
        data = f.read()
    head_end = data.index(b"<AppendedData")
    head = data[:head_end].decode()
    n = int(re.search(r'NumberOfPoints="(\d+)"', head).group(1))
    off = int(re.search(r'Name="id"[^>]*offset="(\d+)"', head).group(1))
    base = data.index(b"_", head_end) + 1 + off
    (nbytes,) = struct.unpack_from("<Q", data, base)
    if nbytes != 8 * n:
        raise AssertionError(f"{path}: id array of {nbytes} bytes for {n} points")
    return list(struct.unpack_from(f"<{n}q", data, base + 8))


def largest_relative_difference(a, b, columns=(3, 4, 5)):
    """Largest |a - b| / |a| of the energy columns over the rows both have."""
    worst = 0.0
    for ra, rb in zip(a, b):
        for c in columns:
            x, y = float(ra[c]), float(rb[c])
            worst = max(worst, abs(x - y) / max(abs(x), 1e-300))
    return worst


def relative_state_difference(a, b):
    """Largest difference of positions, velocities and spins of two final states (same ids, id order),
    relative to each column's largest magnitude."""
    worst = 0.0
    for c in range(1, 10):
        scale = max(abs(float(r[c])) for r in a) or 1.0
        worst = max(worst, max(abs(float(x[c]) - float(y[c])) for x, y in zip(a, b)) / scale)
    return worst


class Folder:
    """Checks that a run folder holds one of each collective output, every particle once in each."""

    @staticmethod
    def check(test, run, n=N):
        names = set(os.listdir(run))
        test.assertEqual(names, {"case.resolved.yaml", "energy.csv", "final_state.csv", "particles.pvd", "particles",
                                 "summary.json", "wall_impacts.csv", "checkpoints", "wall.vtp"}, f"{run}: unexpected files")
        ckpts = os.listdir(os.path.join(run, "checkpoints"))
        test.assertTrue(ckpts and all(re.fullmatch(r"step-\d{12}\.ckpt", c) for c in ckpts), f"one checkpoint set: {ckpts}")
        test.assertLessEqual(len(ckpts), 2)
        head, rows = final_state(run)
        test.assertEqual([int(r[0]) for r in rows], list(range(1, n + 1)), "final_state.csv: every id once, in id order")
        frames = sorted(os.listdir(os.path.join(run, "particles")))
        with open(os.path.join(run, "particles.pvd")) as f:
            listed = re.findall(r'file="particles/([^"]+)"', f.read())
        test.assertEqual(sorted(listed), frames, "particles.pvd lists every frame file once")
        for fr in frames:
            test.assertEqual(vtp_ids(os.path.join(run, "particles", fr)), list(range(1, n + 1)),
                             f"{fr}: every particle once, in id order")
        return frames


class SameStart(unittest.TestCase):
    """1, 2, 3 and 4 processes from the same start, 5000 steps of a dense sticky layer hitting the
    wall: energy histories equal within 1e-9 relative at every one of the 251 rows, the same contact
    counts, every particle exactly once in every frame and in the final state."""

    STEPS = 5000

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-mpi-")
        cls.state = os.path.join(cls.tmp, "start.csv")
        make_state(cls.state)
        cls.runs = {}
        for np in (1, 2, 3, 4):
            run = os.path.join(cls.tmp, f"np{np}")
            slagdem("run", CASE, "--out", run, *start_args(cls.state, cls.STEPS), np=np, check=True)
            cls.runs[np] = run

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_energy_histories_agree(self):
        head, ref = energy_rows(self.runs[1])
        self.assertEqual(len(ref), self.STEPS // 20 + 1)
        with open(os.path.join(self.runs[1], "summary.json")) as f:
            s1 = json.load(f)
        # many collisions in the window
        self.assertGreater(s1["pair_impacts"], 2000)
        self.assertGreater(s1["wall_impacts"], 300)
        self.assertGreater(min(int(r[6]) for r in ref[50:]), 50, "pair contacts open at every row")
        for np in (2, 3, 4):
            _, rows = energy_rows(self.runs[np])
            self.assertEqual([r[:3] for r in rows], [r[:3] for r in ref], f"{np} processes: steps and times")
            worst = largest_relative_difference(ref, rows)
            self.assertLess(worst, TOL, f"{np} processes: energies differ by {worst:.2e} relative")
            self.assertEqual([r[6:] for r in rows], [r[6:] for r in ref], f"{np} processes: contact counts")
            with open(os.path.join(self.runs[np], "summary.json")) as f:
                s = json.load(f)
            self.assertEqual(s["processes"], np)
            self.assertEqual(sum(s["particles_per_process"]), N)
            self.assertEqual((s["pair_impacts"], s["wall_impacts"]), (s1["pair_impacts"], s1["wall_impacts"]))
            self.assertLess(abs(s["max_kinetic_energy"] - s1["max_kinetic_energy"]) / s1["max_kinetic_energy"], TOL)
            self.assertGreater(s["migrations_this_segment"], N // 2, "the particles went out from the first process")

    def test_every_particle_once_at_every_output(self):
        frames = {np: Folder.check(self, run) for np, run in self.runs.items()}
        self.assertEqual(len(frames[1]), self.STEPS // 1000 + 1)
        for np in (2, 3, 4):
            self.assertEqual(frames[np], frames[1])

    def test_final_states_and_impacts_agree(self):
        _, ref = final_state(self.runs[1])
        with open(os.path.join(self.runs[1], "wall_impacts.csv")) as f:
            imp1 = sorted(tuple(r[:2]) for r in list(csv.reader(f))[1:])
        for np in (2, 3, 4):
            _, rows = final_state(self.runs[np])
            self.assertLess(relative_state_difference(ref, rows), TOL, f"{np} processes: final states differ")
            with open(os.path.join(self.runs[np], "wall_impacts.csv")) as f:
                imp = sorted(tuple(r[:2]) for r in list(csv.reader(f))[1:])
            self.assertEqual(imp, imp1, f"{np} processes: first wall contacts (id, step) differ")


class NearTheAxis(unittest.TestCase):
    """3000 particles in a disc of 4 mm about the axis, where every sector meets (particles there
    are ghosts on every process), between plane walls in z, with the spring-type rolling model and
    LIGGGHTS's tangential bookkeeping (histories of other sizes, kept after separation): 1, 3 and 4
    processes agree within 1e-9 with the same contact counts over 3000 steps."""

    def test_disc_about_the_axis(self):
        tmp = tempfile.mkdtemp(prefix="slagdem-mpi-axis-")
        try:
            state = os.path.join(tmp, "start.csv")
            subprocess.run([PY, os.path.join(SRC, "tools", "liggghts", "make_state.py"), "--n", "3000", "--seed", "5",
                            "--rho-min", "0", "--rho-max", "0.004", "--wall-bias", "0", "--csv", state,
                            "--data", state + ".data"], check=True, capture_output=True)
            args = ["--quiet", "--set", f"particles.insertion={{type: file, path: {state}}}", "--set", "particles.count=3000",
                    "--set", "time.steps=3000", "--set", "output.energy_every=50", "--set", "domain.z_boundary=walls",
                    "--set", "domain.z_min=-0.00015", "--set", "domain.z_max=0.00115", "--set", "models.rolling=epsd2",
                    "--set", "models.tangential=history_liggghts", "--set", "output.frame_every_tstar=0.05"]
            runs = {}
            for np in (1, 3, 4):
                runs[np] = os.path.join(tmp, f"np{np}")
                slagdem("run", CASE, "--out", runs[np], *args, np=np, check=True)
            _, ref = energy_rows(runs[1])
            with open(os.path.join(runs[1], "summary.json")) as f:
                self.assertGreater(json.load(f)["pair_impacts"], 1000)
            for np in (3, 4):
                _, rows = energy_rows(runs[np])
                self.assertLess(largest_relative_difference(ref, rows), TOL, f"{np} processes")
                self.assertEqual([r[6:] for r in rows], [r[6:] for r in ref], f"{np} processes: contact counts")
                with open(os.path.join(runs[np], "summary.json")) as f:
                    ghosts = json.load(f)["ghosts_per_process"]
                self.assertTrue(all(g > 50 for g in ghosts), f"every process has ghosts near the axis: {ghosts}")
                Folder.check(self, runs[np], n=3000)
        finally:
            shutil.rmtree(tmp)


class BeyondTheWindow(unittest.TestCase):
    """40000 steps of the same start. The flow is chaotic: one-process runs from the start with every
    velocity and spin changed by 1e-15 and 2e-15 relative (round-off) part from the unperturbed one
    exponentially, to 1e-6 or more by the end. A run on K processes differs from the one-process run
    only by round-off in its sums, so it may part too, but not faster: at every row its difference
    must stay within the largest difference the round-off twins have reached by then, and within
    1e-9 over the first 5000 steps (the window of SameStart)."""

    STEPS = 40000

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-mpi-long-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_within_the_round_off_spread(self):
        runs = {}
        for name, np, perturb in (("ref", 1, 0.0), ("twin1", 1, 1e-15), ("twin2", 1, 2e-15), ("np2", 2, 0.0),
                                  ("np3", 3, 0.0)):
            state = os.path.join(self.tmp, f"start-{perturb!r}.csv")
            if not os.path.exists(state):
                make_state(state, perturb=perturb)
            runs[name] = os.path.join(self.tmp, name)
            slagdem("run", CASE, "--out", runs[name],
                    *start_args(state, self.STEPS, energy_every=200, frame_steps=0, checkpoint_steps=0), np=np, check=True)
        _, ref = energy_rows(runs["ref"])
        twins = [energy_rows(runs[t])[1] for t in ("twin1", "twin2")]
        envelope, spread = [], 0.0  # the largest round-off spread up to each row
        for k in range(len(ref)):
            spread = max([spread] + [largest_relative_difference([ref[k]], [t[k]]) for t in twins])
            envelope.append(max(spread, TOL))
        self.assertGreater(spread, 1e-6, "the round-off twins did not part: the flow is not chaotic here")
        for np in ("np2", "np3"):
            _, rows = energy_rows(runs[np])
            self.assertEqual([r[0] for r in rows], [r[0] for r in ref])
            for k in range(len(ref)):
                d = largest_relative_difference([ref[k]], [rows[k]])
                limit = TOL if int(ref[k][0]) <= 5000 else envelope[k]
                self.assertLessEqual(d, limit, f"{np}: step {ref[k][0]}: {d:.2e} beyond {limit:.2e}")


class Restart(unittest.TestCase):
    """A run on 2 processes stopped half way and continued on 2, 3 and 1 gives the run that never
    stopped: bit for bit on 2 (the checkpoint keeps each process's particles in their order, and the
    sectors follow from the positions), within 1e-9 on 3 and 1."""

    STEPS = 3000

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-mpi-restart-")
        cls.state = os.path.join(cls.tmp, "start.csv")
        make_state(cls.state)
        cls.full = os.path.join(cls.tmp, "full")
        slagdem("run", CASE, "--out", cls.full, *cls.args(cls.STEPS), np=2, check=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    @classmethod
    def args(cls, steps):
        # energy every 70, frames every 700, checkpoints every 1000: none divides the stop at 1500
        return start_args(cls.state, steps, energy_every=70, frame_steps=700, checkpoint_steps=1000)

    def continued_on(self, np):
        run = os.path.join(self.tmp, f"on{np}")
        slagdem("run", CASE, "--out", run, *self.args(self.STEPS // 2), np=2, check=True)
        r = slagdem("restart", run, "--steps", str(self.STEPS - self.STEPS // 2), np=np, check=True)
        self.assertIn("restart", r.stderr)
        return run

    def test_on_2_bit_for_bit(self):
        run = self.continued_on(2)
        for f in ("energy.csv", "final_state.csv", "wall_impacts.csv", "particles.pvd"):
            with open(os.path.join(self.full, f), "rb") as a, open(os.path.join(run, f), "rb") as b:
                self.assertTrue(a.read() == b.read(), f"{f} differs after a restart on 2 processes")
        for fr in os.listdir(os.path.join(self.full, "particles")):
            with open(os.path.join(self.full, "particles", fr), "rb") as a, open(os.path.join(run, "particles", fr), "rb") as b:
                self.assertTrue(a.read() == b.read(), f"frame {fr} differs")
        Folder.check(self, run)

    def check_close(self, run):
        _, a = energy_rows(self.full)
        _, b = energy_rows(run)
        self.assertEqual([r[:3] for r in a], [r[:3] for r in b])
        self.assertEqual([int(r[0]) for r in b], list(range(0, self.STEPS, 70)) + [self.STEPS])
        self.assertLess(largest_relative_difference(a, b), TOL)
        self.assertEqual([r[6:] for r in a], [r[6:] for r in b], "contact counts")
        self.assertLess(relative_state_difference(final_state(self.full)[1], final_state(run)[1]), TOL)
        self.assertEqual(Folder.check(self, run), sorted(os.listdir(os.path.join(self.full, "particles"))))
        with open(os.path.join(self.full, "summary.json")) as f:
            sa = json.load(f)
        with open(os.path.join(run, "summary.json")) as f:
            sb = json.load(f)
        for k in ("pair_impacts", "wall_impacts", "steps", "neighbor_builds", "particle_sorts"):
            self.assertEqual(sa[k], sb[k], k)

    def test_on_3(self):
        self.check_close(self.continued_on(3))

    def test_on_1(self):
        self.check_close(self.continued_on(1))

    def test_one_process_checkpoint_continued_on_3(self):
        one = os.path.join(self.tmp, "one")
        slagdem("run", CASE, "--out", one, *self.args(self.STEPS // 2), check=True)
        slagdem("restart", one, "--steps", str(self.STEPS - self.STEPS // 2), np=3, check=True)
        self.check_close(one)


class Errors(unittest.TestCase):
    """Under mpirun: bad input ends every process with exit 2 and one message; a fault met by one
    process in the middle of a step ends the run with exit 3 and names the particle; SIGTERM to one
    process stops all at the same step with a checkpoint, and the restart continues exactly."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-mpi-errors-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_bad_input_one_message(self):
        out = os.path.join(self.tmp, "out")
        r = slagdem("run", CASE, "--out", out, "--set", "particles.radius=-1", np=3)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.count("slagdem: error:"), 1, r.stderr)
        self.assertIn("particles.radius", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_fault_on_one_process(self):
        start = os.path.join(self.tmp, "start.csv")
        with open(start, "w") as f:  # a head-on impact at 10 m/s against an overlap guard of 1 % of R, and a bystander
            f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n1,0.001,0.001,0.0005,5,0,0,0,0,0,1e-4,particle\n"
                    "2,0.00125,0.001,0.0005,-5,0,0,0,0,0,1e-4,particle\n3,-0.01,-0.01,0.0005,0,0,0,0,0,0,1e-4,particle\n")
        out = os.path.join(self.tmp, "out")
        r = slagdem("run", CASE, "--out", out, "--quiet", "--set", "body_force.type=none",
                    "--set", f"particles.insertion={{type: file, path: {start}}}", "--set", "particles.count=3",
                    "--set", "time.steps=3000", "--set", "output={energy_every: 100}",
                    "--set", "guards.max_overlap_fraction=0.01", np=2)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertRegex(r.stderr, r"physical fault \(process \d of 2\): excessive overlap at step \d+ .*particle 1 .*"
                                   r"overlaps particle 2")
        self.assertFalse(os.path.exists(os.path.join(out, "final_state.csv")))

    def test_sigterm_stops_every_process(self):
        state = os.path.join(self.tmp, "start.csv")
        make_state(state)
        ref, run = os.path.join(self.tmp, "ref"), os.path.join(self.tmp, "run")
        args = start_args(state, 40000, energy_every=100, frame_steps=0, checkpoint_steps=0)
        slagdem("run", CASE, "--out", ref, *args, np=2, check=True)
        p = subprocess.Popen(MPIRUN + ["-np", "2", SLAGDEM, "run", CASE, "--out", run] + args,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # wait for the run to step, then signal the last process alone
        deadline = time.time() + 120
        while time.time() < deadline and not os.path.exists(os.path.join(run, "energy.csv")):
            time.sleep(0.05)
        time.sleep(0.5)
        pids = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
        children = [int(x) for x in pids]
        self.assertTrue(children, "no slagdem processes under mpirun")
        os.kill(max(children), signal.SIGTERM)
        _, err = p.communicate(timeout=300)
        self.assertEqual(p.returncode, 130, err)
        m = re.search(r"stopped by signal 15 at step (\d+); checkpoint written. Resume with: slagdem restart \S+\n", err)
        self.assertIsNotNone(m, err)
        self.assertEqual(err.count("stopped by signal"), 1)
        slagdem("restart", run, np=2, check=True)
        for f in ("energy.csv", "final_state.csv", "wall_impacts.csv"):
            with open(os.path.join(ref, f), "rb") as a, open(os.path.join(run, f), "rb") as b:
                self.assertTrue(a.read() == b.read(), f"{f} differs after the stop and restart")


if __name__ == "__main__":
    unittest.main()

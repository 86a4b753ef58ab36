"""Tests of `slagdem sweep`: point names and order, sweep.csv against the runs' own files, resuming
after a stop (bitwise the uninterrupted run; the stopped sweep's sweep.csv says so, as `--table` does), continuing to a later end, refusal of a changed point,
a finished point kept from its committed record (tools/studies/reproduction/state.sh save --record),
and the error discipline of the sweep file (exit 2, file:line:column and key, nothing written).

Run by CTest as /usr/bin/python3 -m unittest -v test_sweep with SLAGDEM and SLAGDEM_SOURCE set.
"""
import csv
import hashlib
import json
import re
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

SLAGDEM = os.environ.get("SLAGDEM", "build/dem/slagdem")
SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BASE = os.path.join(SRC, "cases", "body-force", "nsp-nsw", "slice.yaml")
BASE_SW = os.path.join(SRC, "cases", "body-force", "nsp-sw", "slice.yaml")

# a small and short version of the NSP-NSW slice: 300 particles, 3 t*
SMALL = f"""
base: {BASE}
set: {{time.end_tstar: 3, particles.count: 300, output.checkpoint_every_tstar: 1, output.frame_every_tstar: 1}}
axes:
  - {{key: particles.insertion.seed, values: [1, 2]}}
  - {{key: body_force.tangential_ratio, name: a, values: [2.29, 5.6]}}
reference: {{a: 2.29}}
k_star_at: [1, 2.5]
"""


def run(*args, timeout=600):
    return subprocess.run([SLAGDEM, *args], capture_output=True, text=True, timeout=timeout)


def rows(path):
    with open(path, newline="") as f:
        r = list(csv.reader(f))
    return [dict(zip(r[0], x)) for x in r[1:]]


def energy(d):
    e = rows(os.path.join(d, "energy.csv"))
    return [float(x["t_over_tstar"]) for x in e], [float(x["kinetic_energy"]) for x in e]


def digest(folder):
    h = hashlib.sha256()
    for root, _, files in sorted(os.walk(folder)):
        for f in sorted(files):
            p = os.path.join(root, f)
            h.update(p.encode())
            with open(p, "rb") as fh:
                h.update(fh.read())
    return h.hexdigest()


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-sweep-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write(self, text, name="sweep.yaml"):
        p = os.path.join(self.tmp, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_points_names_and_table(self):
        spec = self.write(SMALL)
        out = os.path.join(self.tmp, "out")
        r = run("sweep", spec, "--out", out, "--no-plots", "-j", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        names = ["seed=1_a=2.29", "seed=1_a=5.6", "seed=2_a=2.29", "seed=2_a=5.6"]
        self.assertEqual(sorted(os.listdir(os.path.join(out, "points"))), names)
        table = rows(os.path.join(out, "sweep.csv"))
        self.assertEqual([t["point"] for t in table], names)  # the first axis varies slowest
        for t in table:
            d = os.path.join(out, "points", t["point"])
            self.assertEqual(t["status"], "finished")
            with open(os.path.join(d, "case.resolved.yaml")) as f:
                resolved = f.read()
            self.assertRegex(resolved, f'\nname: "?{re.escape(t["point"])}"?\n')
            self.assertIn(f"seed: {t['seed']}", resolved)
            self.assertIn(f"tangential_ratio: {t['a']}", resolved)
            # K_ref is the largest K of the point with a = 2.29 and the same seed
            ref = f"seed={t['seed']}_a=2.29"
            self.assertEqual(t["reference"], ref)
            _, k_ref = energy(os.path.join(out, "points", ref))
            self.assertAlmostEqual(float(t["k_ref"]) / max(k_ref), 1.0, places=8)
            ts, ks = energy(d)
            self.assertAlmostEqual(float(t["k_max"]) / max(ks), 1.0, places=8)
            self.assertAlmostEqual(float(t["t_over_tstar_end"]), ts[-1], places=6)
            # K* at t/t* = 2.5 by linear interpolation of energy.csv
            j = next(i for i, x in enumerate(ts) if x >= 2.5)
            w = (2.5 - ts[j - 1]) / (ts[j] - ts[j - 1])
            kk = ks[j - 1] + w * (ks[j] - ks[j - 1])
            self.assertAlmostEqual(float(t["k_star_at_2.5"]) / (kk / max(k_ref)), 1.0, places=6)
            # the analysis metrics of the run's own analysis
            with open(os.path.join(d, "analysis", "analysis.json")) as f:
                aj = json.load(f)
            self.assertIn("layer.thickness_h90", t)
            self.assertTrue(aj)
        # the stronger tangential force gives more energy at the same t/t*
        self.assertGreater(float(table[1]["k_star_at_2.5"]), float(table[0]["k_star_at_2.5"]))
        j = json.load(open(os.path.join(out, "sweep.json")))
        self.assertEqual([a["name"] for a in j["axes"]], ["seed", "a"])
        self.assertTrue(j["axes"][0]["replicate"])
        self.assertEqual(len(j["points"]), 4)
        # a second invocation keeps every finished point untouched
        before = digest(os.path.join(out, "points", names[0]))
        r = run("sweep", spec, "--out", out, "--no-plots", "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.count("finished, kept"), 4, r.stdout)

    def test_zip_and_case_axis(self):
        spec = self.write(f"""
set: {{time.end_tstar: 0.5, particles.count: 100}}
axes:
  - {{key: case, values: [{BASE}, {BASE_SW}]}}
  - {{key: interactions.particle-wall.restitution, name: e_w, values: [0.9, 0.5]}}
  - {{key: particles.insertion.seed, values: [3, 4]}}
zip: [[case, e_w]]
""")
        out = os.path.join(self.tmp, "out")
        r = run("sweep", spec, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "points"))),
                         ["nsp-nsw-slice_e_w=0.9_seed=3", "nsp-nsw-slice_e_w=0.9_seed=4",
                          "nsp-sw-slice_e_w=0.5_seed=3", "nsp-sw-slice_e_w=0.5_seed=4"])

    def test_stop_resume_and_extend_are_the_uninterrupted_run(self):
        text = SMALL.replace("end_tstar: 3", "end_tstar: 40").replace("values: [1, 2]}", "values: [1]}") \
                    .replace("values: [2.29, 5.6]", "values: [2.29]")
        spec = self.write(text)
        out = os.path.join(self.tmp, "out")
        p = subprocess.Popen([SLAGDEM, "sweep", spec, "--out", out, "--no-plots"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        point = os.path.join(out, "points", "seed=1_a=2.29")
        deadline = time.time() + 120
        while time.time() < deadline and not (os.path.isdir(os.path.join(point, "checkpoints")) and
                                               any(f.endswith(".ckpt") for f in os.listdir(os.path.join(point, "checkpoints")))):
            time.sleep(0.05)
        # a second sweep on the same folder while the first runs is refused
        r = run("sweep", spec, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("sweep folder is being written by another slagdem process", r.stderr)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 130, err)
        self.assertIn("run the same command again", err)
        self.assertFalse(os.path.exists(os.path.join(point, "summary.json")), "the point was stopped before its end")
        # the stopped sweep's table says where its points are
        table = rows(os.path.join(out, "sweep.csv"))
        self.assertEqual([(t["point"], t["status"]) for t in table], [("seed=1_a=2.29", "stopped")])
        self.assertEqual([q["status"] for q in json.load(open(os.path.join(out, "sweep.json")))["points"]], ["stopped"])
        # --table writes the same table again and runs nothing
        os.remove(os.path.join(out, "sweep.csv"))
        before = digest(point)
        r = run("sweep", spec, "--out", out, "--no-plots", "--table")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual([(t["point"], t["status"]) for t in rows(os.path.join(out, "sweep.csv"))],
                         [("seed=1_a=2.29", "stopped")])
        self.assertEqual(digest(point), before, "--table changed the point")
        r = run("sweep", spec, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resume", r.stdout)
        # the same point run straight through
        straight = os.path.join(self.tmp, "straight")
        sets = ["time.end_tstar=40", "particles.count=300", "output.checkpoint_every_tstar=1",
                "output.frame_every_tstar=1", "particles.insertion.seed=1", "body_force.tangential_ratio=2.29",
                "name=seed=1_a=2.29"]
        r = run("run", BASE, "--out", straight, "--quiet", *sum((["--set", s] for s in sets), []))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(point, "final_state.csv"), "rb") as a, open(os.path.join(straight, "final_state.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        # a later end continues the finished point: the same as a run to that end
        spec2 = self.write(text.replace("end_tstar: 40", "end_tstar: 42"), "sweep2.yaml")
        r = run("sweep", spec2, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resume", r.stdout)
        straight2 = os.path.join(self.tmp, "straight2")
        sets[0] = "time.end_tstar=42"
        r = run("run", BASE, "--out", straight2, "--quiet", *sum((["--set", s] for s in sets), []))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(point, "final_state.csv"), "rb") as a, open(os.path.join(straight2, "final_state.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        t, _ = energy(point)
        self.assertAlmostEqual(t[-1], 42.0, delta=0.06)

    def test_changed_point_is_refused_and_untouched(self):
        spec = self.write(SMALL)
        out = os.path.join(self.tmp, "out")
        self.assertEqual(run("sweep", spec, "--out", out, "--no-plots").returncode, 0)
        before = digest(out)
        changed = self.write(SMALL.replace("particles.count: 300", "particles.count: 310"), "changed.yaml")
        r = run("sweep", changed, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("holds another case", r.stderr)
        self.assertIn("count: 310", r.stderr)
        self.assertIn("nothing was run", r.stderr)
        self.assertEqual(digest(out), before)

    def test_reuse_copies_finished_points_of_the_same_case(self):
        spec = self.write(SMALL)
        first = os.path.join(self.tmp, "first")
        self.assertEqual(run("sweep", spec, "--out", first, "--no-plots").returncode, 0)
        # another sweep: the seed axis renamed and a third value of a; its name differs, its cases do not
        other = self.write(SMALL.replace("{key: particles.insertion.seed, values: [1, 2]}",
                                         "{key: particles.insertion.seed, name: s, values: [2]}")
                           .replace("values: [2.29, 5.6]", "values: [2.29, 3.5, 5.6]"), "other.yaml")
        out = os.path.join(self.tmp, "other")
        r = run("sweep", other, "--out", out, "--no-plots", "--reuse", first, "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("s=2_a=2.29", r.stdout)
        self.assertEqual(r.stdout.count("a copy of"), 2, r.stdout)
        self.assertFalse(os.path.exists(out), "--dry-run wrote the folder")
        r = run("sweep", other, "--out", out, "--no-plots", "--reuse", first)
        self.assertEqual(r.returncode, 0, r.stderr)
        for mine, theirs in (("s=2_a=2.29", "seed=2_a=2.29"), ("s=2_a=5.6", "seed=2_a=5.6")):
            with open(os.path.join(out, "points", mine, "final_state.csv"), "rb") as a, \
                 open(os.path.join(first, "points", theirs, "final_state.csv"), "rb") as b:
                self.assertEqual(a.read(), b.read())
        self.assertTrue(os.path.isfile(os.path.join(out, "points", "s=2_a=3.5", "summary.json")))

    def test_a_finished_points_record_is_kept_with_its_analysis(self):
        # a finished point saved as its record (state.sh save --record: no checkpoint, no final state, no
        # frames) and restored into a new sweep folder, as on another machine, is kept as finished with
        # the same row of sweep.csv; --reanalyze analyses it again, and without its state it cannot be
        spec = self.write(SMALL.replace("values: [1, 2]}", "values: [1]}").replace("values: [2.29, 5.6]", "values: [2.29]"))
        first = os.path.join(self.tmp, "first")
        self.assertEqual(run("sweep", spec, "--out", first, "--no-plots").returncode, 0)
        state_sh = os.path.join(SRC, "tools", "studies", "reproduction", "state.sh")
        state = os.path.join(self.tmp, "state")
        r = subprocess.run(["bash", state_sh, "save", first, state, "--record"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("finished, its record", r.stdout)
        self.assertEqual(sorted(os.listdir(os.path.join(state, "seed=1_a=2.29"))),
                         ["analysis", "case.resolved.yaml", "energy.csv.gz", "summary.json"])
        # an empty state folder (a study with no points yet) restores nothing, without an error
        os.makedirs(os.path.join(self.tmp, "empty"))
        r = subprocess.run(["bash", state_sh, "restore", os.path.join(self.tmp, "empty"), os.path.join(self.tmp, "none")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(os.path.join(self.tmp, "none", "points")), [])
        out = os.path.join(self.tmp, "second")
        r = subprocess.run(["bash", state_sh, "restore", state, out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        point = os.path.join(out, "points", "seed=1_a=2.29")
        self.assertFalse(os.path.exists(os.path.join(point, "final_state.csv")))
        with open(os.path.join(point, "energy.csv"), "rb") as a, \
             open(os.path.join(first, "points", "seed=1_a=2.29", "energy.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        r = run("sweep", spec, "--out", out, "--no-plots", "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("finished, kept", r.stdout)
        r = run("sweep", spec, "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(rows(os.path.join(out, "sweep.csv")), rows(os.path.join(first, "sweep.csv")))
        r = run("sweep", spec, "--out", out, "--no-plots", "--reanalyze")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertEqual(rows(os.path.join(out, "sweep.csv"))[0]["status"][:17], "failed (analysis:")
        # a record serves another sweep's point of the same case (--reuse), as a finished run does
        other = self.write(SMALL.replace("{key: particles.insertion.seed, values: [1, 2]}",
                                         "{key: particles.insertion.seed, name: s, values: [1]}")
                           .replace("values: [2.29, 5.6]", "values: [2.29]"), "other.yaml")
        third = os.path.join(self.tmp, "third")
        r = run("sweep", other, "--out", third, "--no-plots", "--reuse", first)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("sweep", other, "--out", os.path.join(self.tmp, "fourth"), "--no-plots", "--reuse", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("starts as", r.stdout)
        self.assertEqual(rows(os.path.join(self.tmp, "fourth", "sweep.csv")), rows(os.path.join(third, "sweep.csv")))
        # a point that is another sweep's run adopted by --reuse is not recorded twice
        r = subprocess.run(["bash", state_sh, "save", os.path.join(self.tmp, "fourth"), os.path.join(self.tmp, "state4"),
                            "--record"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("s=1_a=2.29: a copy of the run seed=1_a=2.29 of another sweep, not recorded", r.stdout)
        self.assertEqual(os.listdir(os.path.join(self.tmp, "state4")), [])
        # one continued beyond that run's end is its own run (that run's record has no checkpoint to
        # continue it from on another machine): recorded
        longer = self.write(SMALL.replace("time.end_tstar: 3,", "time.end_tstar: 3.5,")
                            .replace("{key: particles.insertion.seed, values: [1, 2]}",
                                     "{key: particles.insertion.seed, name: s, values: [1]}")
                            .replace("values: [2.29, 5.6]", "values: [2.29]"), "longer.yaml")
        r = run("sweep", longer, "--out", os.path.join(self.tmp, "fifth"), "--no-plots", "--reuse", first)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("starts as", r.stdout)
        r = subprocess.run(["bash", state_sh, "save", os.path.join(self.tmp, "fifth"), os.path.join(self.tmp, "state5"),
                            "--record"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("s=1_a=2.29: finished, its record", r.stdout)
        # a finished point's record is rewritten only when the point changed
        before = digest(state)
        r = subprocess.run(["bash", state_sh, "save", first, state, "--record"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(digest(state), before)

    def test_deferred_points_run_last(self):
        spec = self.write(SMALL)
        out = os.path.join(self.tmp, "out")
        r = run("sweep", spec, "--out", out, "--no-plots", "-j", "1", "--defer", "seed=1_a=2.29", "--defer", "seed=1_a=5.6")
        self.assertEqual(r.returncode, 0, r.stderr)
        started = re.findall(r"^sweep: run (\S+)$", r.stdout, re.M)
        self.assertEqual(started, ["seed=2_a=2.29", "seed=2_a=5.6", "seed=1_a=2.29", "seed=1_a=5.6"])
        bad = os.path.join(self.tmp, "bad")
        r = run("sweep", spec, "--out", bad, "--defer", "seed=3_a=2.29")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--defer seed=3_a=2.29: no point of that name", r.stderr)
        self.assertFalse(os.path.exists(bad))

    def test_bad_sweep_files(self):
        out = os.path.join(self.tmp, "out")
        cases = [
            (SMALL + "colour: red\n", r"sweep.yaml:\d+:\d+: unknown key 'colour'"),
            (SMALL.replace("name: a,", "name: 'a b',"), r"sweep.yaml:\d+:\d+: .*not usable in folder names at key 'axes\[1\]\.name'"),
            (SMALL.replace("values: [1, 2]", "values: []"), r"sweep.yaml:\d+:\d+: expected a non-empty list of values at key 'axes\[0\]\.values'"),
            (SMALL.replace(f"base: {BASE}", "base: nowhere.yaml"), r"sweep.yaml:\d+:\d+: no case file 'nowhere.yaml'.* at key 'base'"),
            (SMALL.replace("reference: {a: 2.29}", "reference: {a: 3}"), r"'3' is not a value of axis 'a' at key 'reference\.a'"),
            (SMALL.replace("values: [2.29, 5.6]", "values: [2.29, -1]"),
             r"sweep.yaml: point 'seed=1_a=-1' .*tangential_ratio.*"),
            (SMALL.replace("values: [2.29, 5.6]", "values: [2.29, 3, 5.6]") + "zip: [[seed, a]]\n", r"zipped axes have different numbers of values at key 'zip\[0\]'"),
            (SMALL.replace("values: [1, 2]", "values: [1, 1]"), r"the label '1' is used twice"),
            ("axes: [{key: x, values: [1]}]\n", r"no case: neither base nor an axis with key 'case'"),
            (SMALL + "until_plateau: {after_tstar: -1}\n", r"expected a number of t\* at key 'until_plateau\.after_tstar'"),
            ("base: [\n", r"sweep.yaml:\d+:\d+: YAML syntax error"),
        ]
        for text, pattern in cases:
            with self.subTest(pattern=pattern):
                spec = self.write(text)
                r = run("sweep", spec, "--out", out)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertRegex(r.stderr, pattern)
                self.assertFalse(os.path.exists(out), "a bad sweep file wrote its folder")


if __name__ == "__main__":
    unittest.main()

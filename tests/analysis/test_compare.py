"""End-to-end test of `slagdem analyze` and `slagdem compare`.

Two short real runs (the NSP-NSW slice for 2000 steps, and a particle-file start state near the
wall with the swirl reaching up to the wall, so that particles hit it, stay on it and touch each
other), then `slagdem compare` on them. Checks that the report and every figure exist and that each
CSV behind a figure holds the numbers the figure shows, recomputed here from the runs' own files
(energy.csv, final_state.csv, wall_impacts.csv), not from the analysis.

Run by CTest as: /usr/bin/python3 -m unittest -v test_compare, with SLAGDEM (the binary),
SLAGDEM_SOURCE (the source tree) and SLAGDEM_TOOLS (its tools folder) in the environment.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

SLAGDEM = os.environ.get("SLAGDEM", "build/dem/slagdem")
SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
R, RC, LZ = 1.0e-4, 0.02, 0.001
FIGURES = {"k_star.png": ["k_star.csv", "k_star_plateaus.csv"], "topview.png": ["topview.csv"],
           "wall_patch.png": ["wall_patch.csv"], "profiles.png": ["profiles.csv"], "impacts.png": ["impacts.csv"]}


def slagdem(*args, check=True):
    r = subprocess.run([SLAGDEM, *args], capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        raise AssertionError(f"slagdem {' '.join(args)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_text(path):
    with open(path) as f:
        return f.read()


def columns(path, text=("label", "material", "region", "wall", "quantity", "reason", "group", "metric", "unit",
                        "type", "description")):
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    rows = read_csv(path)
    out = {}
    for k in header:
        vals = [r[k] for r in rows]
        out[k] = np.array(vals) if k in text else np.array([float(v) if v not in ("", "nan") else np.nan for v in vals])
    return out


def write_start_state(path):
    """150 slow particles just off the wall (a third of them with a second one stacked on top) and
    300 fast ones further in, moving out and around: deterministic."""
    rng = np.random.default_rng(3)
    pts, vel = [], []

    def free(p, f):
        for q in pts:
            d = p - q
            d[2] -= LZ * np.round(d[2] / LZ)
            if d @ d < (f * R) ** 2:
                return False
        return True

    def cyl(rho, th, z):
        return np.array([rho * np.cos(th), rho * np.sin(th), z])

    while len(pts) < 150:
        th, z = rng.uniform(0, 2 * np.pi), rng.uniform(0, LZ)
        a, b = cyl(RC - R - 2e-7, th, z), cyl(RC - 3 * R - 6e-7, th, z)
        if free(a, 2.3) and free(b, 2.3):
            er = np.array([np.cos(th), np.sin(th), 0.0])
            pts.append(a)
            vel.append(0.05 * er)
            if len(pts) % 3 == 0:
                pts.append(b)
                vel.append(0.05 * er)
    while len(pts) < 450:
        rho = np.sqrt(rng.uniform((RC - 8 * R) ** 2, (RC - 3.5 * R) ** 2))
        th = rng.uniform(0, 2 * np.pi)
        p = cyl(rho, th, rng.uniform(0, LZ))
        if free(p, 2.02):
            er = np.array([np.cos(th), np.sin(th), 0.0])
            et = np.array([-er[1], er[0], 0.0])
            pts.append(p)
            vel.append(3.0 * er + 2.0 * et)
    with open(path, "w") as f:
        f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n")
        for i, (p, v) in enumerate(zip(pts, vel)):
            f.write(f"{i + 1},{p[0]!r},{p[1]!r},{p[2]!r},{v[0]!r},{v[1]!r},{v[2]!r},0,0,0,{R!r},particle\n")


def final_state(run):
    return columns(os.path.join(run, "final_state.csv"))


class Compare(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-analysis-")
        cls.gas = os.path.join(cls.tmp, "nsp-nsw-short")
        cls.wall = os.path.join(cls.tmp, "wall-start")
        slagdem("run", os.path.join(SRC, "cases", "body-force", "nsp-nsw", "slice.yaml"), "--out", cls.gas,
                "--set", "time.steps=2000", "--quiet")
        start = os.path.join(cls.tmp, "start.csv")
        write_start_state(start)
        slagdem("run", os.path.join(SRC, "cases", "body-force", "nsp-sw", "slice.yaml"), "--out", cls.wall, "--quiet",
                "--set", f"particles={{radius: 1.0e-4, material: particle, insertion: {{type: file, path: {start}}}}}",
                "--set", "time.steps=20000", "--set", "output.frame_every_tstar=0.25",
                "--set", "body_force.cutoff_radius=0.01999")
        cls.report = os.path.join(cls.tmp, "report")
        cls.result = slagdem("compare", cls.gas, cls.wall, "--out", cls.report)
        cls.labels = ["nsp-nsw-slice", "nsp-sw-slice"]
        cls.runs = dict(zip(cls.labels, [cls.gas, cls.wall]))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def rows_of(self, table, label):
        keep = table["label"] == label
        return {k: v[keep] for k, v in table.items()}

    # ---- the report and its files --------------------------------------------------------------

    def test_report_and_figures_exist(self):
        md = read_text(os.path.join(self.report, "report.md"))
        for label in self.labels:
            self.assertIn(label, md)
        for png, csvs in FIGURES.items():
            path = os.path.join(self.report, png)
            self.assertTrue(os.path.isfile(path), png)
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", png)
            self.assertGreater(os.path.getsize(path), 10000, png)
            self.assertIn(f"]({png})", md)
            pdf = png[:-4] + ".pdf"  # the same figure as a vector file, linked from the report
            with open(os.path.join(self.report, pdf), "rb") as f:
                self.assertEqual(f.read(5), b"%PDF-", pdf)
            self.assertIn(f"]({pdf})", md)
            for c in csvs:
                self.assertTrue(os.path.isfile(os.path.join(self.report, c)), c)
                self.assertIn(f"]({c})", md)
                self.assertGreater(len(read_csv(os.path.join(self.report, c))), 0, c)
        self.assertIn("| metric | unit | nsp-nsw-slice | nsp-sw-slice |", md)
        for run in self.runs.values():  # run folders as seen from the report's folder
            rel = os.path.relpath(os.path.realpath(run), os.path.realpath(self.report))
            self.assertTrue(rel.startswith(".."), rel)
            self.assertIn(f"| `{rel}` |", md)
        for run in self.runs.values():  # compare analysed the runs, which had no analysis yet
            for name in ("analysis.json", "metrics.csv", "profiles.csv", "state.csv", "clusters.csv"):
                self.assertTrue(os.path.isfile(os.path.join(run, "analysis", name)), name)

    def test_metrics_against_the_run_files(self):
        table = read_csv(os.path.join(self.report, "metrics.csv"))
        value = {(r["metric"], label): float(r[label]) for r in table for label in self.labels}
        for label, run in self.runs.items():
            e = columns(os.path.join(run, "energy.csv"))
            s = final_state(run)
            # contacts counted by the analysis = the DEM's own counts at the last step
            self.assertEqual(value[("pair_contacts", label)], e["pair_contacts"][-1], label)
            self.assertEqual(value[("wall_contacts", label)], e["wall_contacts"][-1], label)
            self.assertAlmostEqual(value[("kinetic_energy", label)] / e["kinetic_energy"][-1], 1.0, places=9)
            rho = np.sqrt(s["x"] ** 2 + s["y"] ** 2)
            touching = np.count_nonzero(RC - rho < s["radius"])
            self.assertAlmostEqual(value[("share_touching_wall", label)], touching / rho.size, places=9)
            self.assertEqual(value[("particles", label)], rho.size)
            imp = columns(os.path.join(run, "wall_impacts.csv"))
            self.assertEqual(value[("impacts", label)], imp["speed"].size)
            if imp["speed"].size:
                self.assertAlmostEqual(value[("impact_speed_mean", label)] / imp["speed"].mean(), 1.0, places=8)
        # the wall run has a wall layer
        self.assertGreater(value[("wall_contacts", "nsp-sw-slice")], 20)
        self.assertGreater(value[("wall_coverage", "nsp-sw-slice")], 0.0)

    # ---- every figure's CSV holds the numbers recomputed from the run ---------------------------

    def test_k_star_csv(self):
        k = columns(os.path.join(self.report, "k_star.csv"))
        k_ref = columns(os.path.join(self.gas, "energy.csv"))["kinetic_energy"].max()  # default reference: nsp-nsw
        for label, run in self.runs.items():
            e = columns(os.path.join(run, "energy.csv"))
            mine = self.rows_of(k, label)
            np.testing.assert_allclose(mine["t_over_tstar"], e["t_over_tstar"], rtol=1e-8)
            np.testing.assert_allclose(mine["k_star"], e["kinetic_energy"] / k_ref, rtol=1e-8)
        p = columns(os.path.join(self.report, "k_star_plateaus.csv"))
        for label, run in self.runs.items():
            q = load_json(os.path.join(run, "analysis", "analysis.json"))["equilibrium"]
            row = self.rows_of(p, label)
            self.assertEqual(bool(row["reached"][0]), q["reached"])
            if q["reached"]:
                self.assertAlmostEqual(row["k_star_mean"][0], q["mean"] / k_ref, places=9)

    def test_topview_csv(self):
        t = columns(os.path.join(self.report, "topview.csv"))
        for label, run in self.runs.items():
            s = final_state(run)
            mine = self.rows_of(t, label)
            order = np.argsort(mine["id"])
            self.assertEqual(mine["id"].size, s["id"].size)
            np.testing.assert_array_equal(mine["id"][order], s["id"])
            np.testing.assert_allclose(mine["x"][order], s["x"], rtol=1e-8, atol=1e-15)
            np.testing.assert_allclose(mine["y"][order], s["y"], rtol=1e-8, atol=1e-15)
            speed = np.sqrt(s["vx"] ** 2 + s["vy"] ** 2 + s["vz"] ** 2)
            np.testing.assert_allclose(mine["speed"][order], speed, rtol=1e-7, atol=1e-12)
            np.testing.assert_allclose(mine["radius"][order], s["radius"], rtol=1e-9)

    def test_wall_patch_csv(self):
        w = columns(os.path.join(self.report, "wall_patch.csv"))
        mine = self.rows_of(w, "nsp-sw-slice")
        self.assertGreater(mine["id"].size, 5)
        s = final_state(self.wall)
        theta0 = mine["theta0"][0]
        width, height, wn = 10 * 2 * R, min(LZ, 5 * 2 * R), 5 * 2 * R  # defaults: 10 d by min(L_z, 5 d), s <= W
        rho = np.sqrt(s["x"] ** 2 + s["y"] ** 2)
        u = RC * ((np.arctan2(s["y"], s["x"]) - theta0 + np.pi) % (2 * np.pi) - np.pi)
        z = np.mod(s["z"], LZ)
        sel = (np.abs(u) <= width / 2) & (z <= height) & (RC - rho <= wn)
        self.assertEqual(sorted(s["id"][sel].astype(int)), sorted(mine["id"].astype(int)))
        idx = {int(i): k for k, i in enumerate(s["id"])}
        for k, pid in enumerate(mine["id"].astype(int)):
            j = idx[pid]
            self.assertAlmostEqual(mine["u"][k], u[j], delta=1e-9)
            self.assertAlmostEqual(mine["s"][k], RC - rho[j], delta=1e-9)
            self.assertAlmostEqual(mine["z"][k], z[j], delta=1e-9)

    def test_profiles_csv(self):
        p = columns(os.path.join(self.report, "profiles.csv"))
        for label, run in self.runs.items():
            mine = self.rows_of(p, label)
            own = columns(os.path.join(run, "analysis", "profiles.csv"))
            np.testing.assert_allclose(mine["solid_fraction"], own["solid_fraction"], rtol=1e-8)
            # counts, number density and mean speed from final_state.csv: bins of d/4 from the wall
            s = final_state(run)
            sw = RC - np.sqrt(s["x"] ** 2 + s["y"] ** 2)
            width = 0.25 * 2 * R
            k = np.floor(sw / width).astype(int)
            speed = np.sqrt(s["vx"] ** 2 + s["vy"] ** 2 + s["vz"] ** 2)
            nb = mine["count"].size
            self.assertEqual(nb, 40)
            for b in range(nb):
                inb = (k == b) & (sw >= 0)
                self.assertEqual(mine["count"][b], np.count_nonzero(inb), (label, b))
                vol = np.pi * ((RC - b * width) ** 2 - (RC - (b + 1) * width) ** 2) * LZ
                self.assertAlmostEqual(mine["number_density"][b] * vol, np.count_nonzero(inb), delta=1e-6)
                if inb.any():
                    self.assertAlmostEqual(mine["mean_speed"][b], speed[inb].mean(), delta=1e-7)
            # solid fraction: the spheres' volume inside the profile range (plane caps cut off at the
            # wall and at the outer edge; the wall's curvature changes these small caps by < 1 %)
            vols = np.pi * ((RC - np.arange(nb) * width) ** 2 - (RC - (np.arange(nb) + 1) * width) ** 2) * LZ
            total = float(np.sum(mine["solid_fraction"] * vols))

            def cap(h):
                h = np.clip(h, 0.0, 2 * s["radius"])
                return np.pi * h * h * (3 * s["radius"] - h) / 3

            full = 4 / 3 * np.pi * s["radius"] ** 3
            expect = np.sum(np.where(sw - s["radius"] < nb * width,
                                     full - cap(s["radius"] - sw) - cap(sw + s["radius"] - nb * width), 0.0))
            self.assertAlmostEqual(total, expect, delta=1e-3 * expect + 1e-6 * full[0])
            if label == "nsp-sw-slice":
                self.assertGreater(expect, 50 * full[0])  # the wall run has particles in range

    def test_impacts_csv(self):
        h = columns(os.path.join(self.report, "impacts.csv"))
        for label, run in self.runs.items():
            imp = columns(os.path.join(run, "wall_impacts.csv"))
            mine = self.rows_of(h, label)
            if not imp["speed"].size:
                self.assertEqual(mine["count"].size, 0)
                continue
            for q in ("speed", "angle_deg"):
                rows = {k: v[mine["quantity"] == q] for k, v in mine.items()}
                edges = np.append(rows["bin_lo"], rows["bin_hi"][-1])
                counts, _ = np.histogram(imp[q], bins=edges)
                np.testing.assert_array_equal(rows["count"], counts)
                np.testing.assert_allclose(rows["fraction"], counts / imp[q].size, rtol=1e-8)
                self.assertEqual(int(rows["count"].sum()), imp[q].size)

    # ---- options, frames and bad input --------------------------------------------------------------

    def test_reference_and_labels(self):
        out = os.path.join(self.tmp, "report-ref")
        r = slagdem("compare", self.gas, self.wall, "--out", out, "--labels", "gas", "wall", "--reference", "wall",
                    "--quiet")
        self.assertEqual(r.returncode, 0)
        k = columns(os.path.join(out, "k_star.csv"))
        k_ref = columns(os.path.join(self.wall, "energy.csv"))["kinetic_energy"].max()
        e = columns(os.path.join(self.gas, "energy.csv"))
        np.testing.assert_allclose(self.rows_of(k, "gas")["k_star"], e["kinetic_energy"] / k_ref, rtol=1e-8)
        self.assertIn("Reference run (K_ref): **wall**", read_text(os.path.join(out, "report.md")))

    def test_run_without_tstar(self):
        """A run without a body force (as a coupled run's DEM folder) has no t*: the K* figure puts it on
        the reference run's t* (time / t*_ref, t*_ref = 2e-4 s of the slice cases)."""
        nobf = os.path.join(self.tmp, "no-body-force")
        slagdem("run", os.path.join(SRC, "cases", "body-force", "nsp-nsw", "slice.yaml"), "--out", nobf, "--quiet",
                "--set", "body_force.type=none", "--set", "time.steps=1000",
                "--set", "output={energy_every: 100, frame_every_tstar: 0, checkpoint_every_tstar: 0}")
        e = columns(os.path.join(nobf, "energy.csv"))
        self.assertNotIn("t_over_tstar", e)  # no t*, no column of zeros
        summary = load_json(os.path.join(nobf, "summary.json"))
        self.assertIsNone(summary["t_star"])
        self.assertIsNone(summary["t_over_tstar"])
        said = slagdem("analyze", nobf).stdout
        self.assertNotIn("body-force region", said)
        self.assertNotIn("nan", said)
        out = os.path.join(self.tmp, "report-nobf")
        r = slagdem("compare", self.gas, nobf, "--out", out, "--labels", "gas", "drag", "--quiet")
        self.assertEqual(r.returncode, 0)
        k = columns(os.path.join(out, "k_star.csv"))
        g = columns(os.path.join(self.gas, "energy.csv"))
        tstar = g["time"][-1] / g["t_over_tstar"][-1]
        # the study's t* = sqrt(l*/a*), l* = R_p, a* = (1 + a) w^2 r' (DESIGN: R_p 1e-4 m, a 2.29, w 200/s, r' 0.019 m)
        self.assertAlmostEqual(tstar / math.sqrt(1e-4 / (3.29 * 200.0 ** 2 * 0.019)), 1.0, delta=1e-9)
        np.testing.assert_allclose(self.rows_of(k, "drag")["t_over_tstar"], e["time"] / tstar, rtol=1e-8)
        np.testing.assert_allclose(self.rows_of(k, "gas")["t_over_tstar"], g["t_over_tstar"], rtol=1e-8)

    def test_frames(self):
        frames = sorted(f for f in os.listdir(os.path.join(self.wall, "particles")) if f.endswith(".vtp"))
        steps = [int(f[6:-4]) for f in frames]
        self.assertGreaterEqual(len(steps), 3)
        target = steps[1] + (steps[2] - steps[1]) // 3  # nearer to steps[1]
        out = os.path.join(self.tmp, "analysis-frame")
        slagdem("analyze", self.wall, "--frame", str(target), "--out", out, "--quiet")
        a = load_json(os.path.join(out, "analysis.json"))
        self.assertEqual(a["frame"]["step"], steps[1])
        self.assertTrue(a["frame"]["source"].endswith(frames[1]))
        summary = load_json(os.path.join(self.wall, "summary.json"))
        t_star, dt = summary["t_star"], summary["dt"]
        out2 = os.path.join(self.tmp, "analysis-tstar")
        slagdem("analyze", self.wall, "--tstar", repr(steps[2] * dt / t_star + 0.01), "--out", out2, "--quiet")
        self.assertEqual(load_json(os.path.join(out2, "analysis.json"))["frame"]["step"], steps[2])
        # the last frame is the final state: the same state.csv as the final-state analysis
        out3 = os.path.join(self.tmp, "analysis-last")
        slagdem("analyze", self.wall, "--frame", str(steps[-1]), "--out", out3, "--quiet")
        a3 = columns(os.path.join(out3, "state.csv"))
        fs = columns(os.path.join(self.wall, "analysis", "state.csv"))
        np.testing.assert_array_equal(a3["id"], fs["id"])
        np.testing.assert_allclose(a3["s"], fs["s"], rtol=1e-9, atol=1e-15)
        np.testing.assert_array_equal(a3["pair_contacts"], fs["pair_contacts"])

    def test_a_stored_analysis_of_another_state_is_not_used(self):
        """compare uses a run's stored analysis only when it is of the state asked for, of the run as it
        is now: an analysis of an early frame, or of the run before it was continued, is redone."""
        run = os.path.join(self.tmp, "stale")
        shutil.copytree(self.wall, run)
        frames = sorted(f for f in os.listdir(os.path.join(run, "particles")) if f.endswith(".vtp"))
        early = int(frames[1][6:-4])
        summary = load_json(os.path.join(run, "summary.json"))
        early_tstar = early * summary["dt"] / summary["t_star"]
        analysis = os.path.join(run, "analysis", "analysis.json")

        def compare(*extra):
            out = tempfile.mkdtemp(prefix="report-", dir=self.tmp)
            r = slagdem("compare", run, "--out", os.path.join(out, "r"), "--no-plots", *extra)
            return r.stderr

        slagdem("analyze", run, "--tstar", repr(early_tstar), "--quiet")
        self.assertEqual(load_json(analysis)["frame"]["step"], early)
        err = compare()
        self.assertIn("(its analysis is of the frame (--tstar)", err)
        a = load_json(analysis)
        self.assertEqual(a["basis"]["state"], "final_state")
        self.assertEqual(a["frame"]["step"], summary["steps"])
        self.assertNotIn("analysing", compare())  # now it is of the state asked for
        # compare --tstar: every run at the frame nearest that t/t*
        self.assertIn("analysing", compare("--tstar", repr(early_tstar)))
        self.assertEqual(load_json(analysis)["frame"]["step"], early)
        self.assertNotIn("analysing", compare("--tstar", repr(early_tstar)))
        # the run continued: its final-state analysis of the earlier end is not used
        compare()
        slagdem("restart", run, "--steps", "400", "--quiet")
        err = compare()
        self.assertIn(f"its analysis is of the run at step {summary['steps']}, the run is now at step "
                      f"{summary['steps'] + 400}", err)
        self.assertEqual(load_json(analysis)["frame"]["step"], summary["steps"] + 400)

    def test_runs_of_one_name_are_labelled_by_folder(self):
        twin = os.path.join(self.tmp, "gas-twin")
        shutil.copytree(self.gas, twin)
        out = os.path.join(self.tmp, "twins")
        r = slagdem("compare", self.gas, twin, "--out", out, "--no-plots", "--quiet", check=False)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "metrics.csv")) as f:
            header = f.readline().strip().split(",")
        self.assertIn(os.path.basename(self.gas.rstrip("/")), header)
        self.assertIn("gas-twin", header)

    def test_bad_arguments(self):
        missing = os.path.join(self.tmp, "no-such-run")
        for args in (["analyze", missing], ["compare", missing, "--out", os.path.join(self.tmp, "x")],
                     ["compare", self.gas, self.wall, "--out", os.path.join(self.tmp, "y"), "--labels", "one"],
                     ["compare", self.gas, "--out", os.path.join(self.tmp, "z"), "--reference", "nobody"],
                     ["analyze", self.gas, "--frame", "10", "--tstar", "1"],
                     ["analyze", self.wall, "--tstar", "1e6", "--out", os.path.join(self.tmp, "late")],
                     ["analyze", self.wall, "--frame", "999999999", "--out", os.path.join(self.tmp, "late")],
                     ["analyze", self.tmp]):
            r = slagdem(*args, check=False)
            self.assertEqual(r.returncode, 2, f"{args}: {r.returncode} {r.stderr}")
            self.assertTrue(r.stderr.strip(), args)  # a message
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "late")))  # a time beyond the run: nothing written


if __name__ == "__main__":
    unittest.main()

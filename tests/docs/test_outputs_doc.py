#!/usr/bin/python3
"""docs/outputs.md against what slagdem writes: every file of a run folder, every column of its CSV
files, every point array of its frames and every key of summary.json is listed there, and everything
listed there is written (by a run with t*, one without, a shortened one and one on two processes).

  SLAGDEM=build/dem/slagdem /usr/bin/python3 -m unittest -v test_outputs_doc
"""

import csv
import fnmatch
import json
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import unittest

SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SLAGDEM = os.environ.get("SLAGDEM", os.path.join(SRC, "build", "dem", "slagdem"))
MPI = os.environ.get("SLAGDEM_WITH_MPI", "ON") == "ON"
DOC = os.path.join(SRC, "docs", "outputs.md")
CASE = os.path.join(SRC, "cases", "body-force", "nsp-nsw", "slice.yaml")


def sections(text):
    """{heading: body} of the page's '## ' sections ('' for the text before the first)."""
    out, name = {"": []}, ""
    for line in text.splitlines():
        if line.startswith("## "):
            name = line[3:].strip()
            out[name] = []
        else:
            out[name].append(line)
    return {k: "\n".join(v) for k, v in out.items()}


def table_first_column(body):
    """The first cells of a Markdown table's rows (header and rule left out)."""
    rows = [l for l in body.splitlines() if l.startswith("|")]
    return [r.split("|")[1].strip() for r in rows[2:]]


def header_of(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


def frame_arrays(path):
    with open(path, "rb") as f:
        data = f.read()
    names = set(re.findall(rb'<DataArray[^>]*Name="([A-Za-z_]+)"', data))
    return {n.decode() for n in names} - {"connectivity", "offsets", "Points"}   # (the geometry's own)


def run(*args, env=None, np=1):
    cmd = [SLAGDEM, *args]
    if np > 1:
        cmd = [os.path.join(SRC, "tools", "mpirun"), "-np", str(np), *cmd]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return r


class OutputsReference(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(DOC, encoding="utf-8") as f:
            cls.doc = sections(f.read())
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-outputs-doc-")
        small = ["--quiet", "--set", "particles.count=60", "--set", "time.steps=40"]
        cls.with_tstar = os.path.join(cls.tmp, "with_tstar")
        run("run", CASE, "--out", cls.with_tstar, *small)
        run("analyze", cls.with_tstar, "--quiet")
        cls.without_tstar = os.path.join(cls.tmp, "without_tstar")
        run("run", CASE, "--out", cls.without_tstar, *small, "--set", "body_force.type=none",
            "--set", "output={energy_every: 10, frame_every_tstar: 0, checkpoint_every_tstar: 0}")
        cls.shortened = os.path.join(cls.tmp, "shortened")
        run("run", CASE, "--out", cls.shortened, *small, env=dict(os.environ, SLAGDEM_MAX_STEPS="10"))
        cls.two = None
        if MPI:
            cls.two = os.path.join(cls.tmp, "two")
            run("run", CASE, "--out", cls.two, *small, np=2)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def documented_header(self, section):
        m = re.search(r"^`([a-z_,]+)`", self.doc[section], re.M)
        self.assertIsNotNone(m, f"docs/outputs.md, section {section}: no `column,column,...` line")
        return m.group(1).split(",")

    def test_every_file_of_the_folder(self):
        patterns = [re.sub(r"<[a-z]+>", "*", c.strip("`")).rstrip("/")
                    for cell in table_first_column(self.doc[""]) for c in re.findall(r"`[^`]+`", cell)]
        self.assertIn("energy.csv", patterns)
        for folder in (self.with_tstar, self.two) if self.two else (self.with_tstar,):
            have = []
            for root, dirs, files in os.walk(folder):
                rel = os.path.relpath(root, folder)
                if rel.startswith("analysis"):   # (documented as the folder analysis/, in tools/analysis/README.md)
                    continue
                have += [os.path.normpath(os.path.join(rel, f)) for f in files]
            have.append("analysis")
            for f in have:
                self.assertTrue(any(fnmatch.fnmatch(f, p) for p in patterns),
                                f"{f} is written into {folder} but not listed in docs/outputs.md")
            for p in patterns:
                self.assertTrue(any(fnmatch.fnmatch(f, p) for f in have),
                                f"docs/outputs.md lists {p}, which {folder} does not have")

    def test_energy_columns(self):
        documented = self.documented_header("energy.csv")
        self.assertEqual(header_of(os.path.join(self.with_tstar, "energy.csv")), documented)
        self.assertEqual(table_first_column(self.doc["energy.csv"]), documented)
        # without t* the one column documented as optional is left out
        self.assertEqual(header_of(os.path.join(self.without_tstar, "energy.csv")),
                         [c for c in documented if c != "t_over_tstar"])
        self.assertIn("only in runs with a t*", self.doc["energy.csv"])

    def test_final_state_and_impact_columns(self):
        self.assertEqual(header_of(os.path.join(self.with_tstar, "final_state.csv")),
                         self.documented_header("final_state.csv"))
        self.assertEqual(header_of(os.path.join(self.with_tstar, "wall_impacts.csv")),
                         self.documented_header("wall_impacts.csv"))

    def test_frame_arrays(self):
        body = self.doc["particles/frame-<step>.vtp"]
        point_data = body[body.index("point data"):body.index("Their sums")]
        documented = set(re.findall(r"`([a-z_]+)`", point_data))
        frames = sorted(os.listdir(os.path.join(self.with_tstar, "particles")))
        self.assertTrue(frames)
        for f in frames:
            self.assertEqual(frame_arrays(os.path.join(self.with_tstar, "particles", f)), documented, f)

    def test_summary_keys(self):
        rows = table_first_column(self.doc["summary.json"])
        documented = {k.strip() for r in rows for k in r.split(",")}
        only = {}   # keys written only in some runs: the row says when
        for r in rows:
            line = next(l for l in self.doc["summary.json"].splitlines() if l.startswith(f"| {r} |"))
            if "only" in line.split("|")[2]:
                for k in r.split(","):
                    only[k.strip()] = line
        runs = [self.with_tstar, self.without_tstar, self.shortened] + ([self.two] if self.two else [])
        seen = set()
        for d in runs:
            with open(os.path.join(d, "summary.json")) as f:
                keys = set(json.load(f))
            seen |= keys
            self.assertEqual(keys - documented, set(), f"{d}/summary.json has keys docs/outputs.md does not list")
            self.assertEqual(documented - keys - set(only), set(), f"{d}/summary.json lacks documented keys")
        if not self.two:
            documented -= {k for k, line in only.items() if "several processes" in line}
        self.assertEqual(documented - seen, set(), "documented keys that no run writes")
        with open(os.path.join(self.without_tstar, "summary.json")) as f:
            j = json.load(f)
        self.assertIsNone(j["t_star"])
        self.assertIsNone(j["t_over_tstar"])


if __name__ == "__main__":
    unittest.main()

"""The reproduction report made again from what is committed, as on a fresh clone where no run folder is
there: every study's committed states restored as run.sh does (state.sh restore), then
tools/studies/reproduction/report.py --runs <those> --results <a copy of results/reproduction> must give the committed statements.csv: the same statements, quantities and verdicts, and the same numbers
to 1e-6 (a spread to 1e-7 of its mean). A change of report.py that moves a verdict, or committed results
and states that no longer support the committed report, fail it.

Run by CTest as /usr/bin/python3 -m unittest -v test_reproduction_report with SLAGDEM and SLAGDEM_SOURCE set.
"""
import csv
import math
import os
import shutil
import subprocess
import tempfile
import unittest

SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
REPORT = os.path.join(SRC, "tools", "studies", "reproduction", "report.py")
STATE = os.path.join(SRC, "tools", "studies", "reproduction", "state.sh")
RESULTS = os.path.join(SRC, "results", "reproduction")
SLAGDEM = os.environ.get("SLAGDEM", os.path.join(SRC, "build", "dem", "slagdem"))


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def close(a, b):
    try:
        x, y = float(a), float(b)
    except ValueError:
        return a == b
    if math.isnan(x) or math.isnan(y):
        return math.isnan(x) and math.isnan(y)
    return abs(x - y) <= 1e-6 * max(abs(x), abs(y)) + 1e-12


class ReportFromCommittedResults(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-report-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_statements_are_the_committed_ones(self):
        results = os.path.join(self.tmp, "results")
        shutil.copytree(RESULTS, results, ignore=lambda d, names: ["state"] if d == RESULTS else [])
        runs = os.path.join(self.tmp, "runs")
        os.makedirs(runs)
        states = os.path.join(RESULTS, "state")
        for study in sorted(os.listdir(states)):
            r = subprocess.run([STATE, "restore", os.path.join(states, study), os.path.join(runs, study)],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
        # (the fully developed runs' states are analysed again: `slagdem analyze` of their final states)
        r = subprocess.run(["/usr/bin/python3", REPORT, "--runs", runs, "--results", results, "--slagdem", SLAGDEM],
                           capture_output=True, text=True, cwd=self.tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        committed = rows(os.path.join(RESULTS, "statements.csv"))
        made = rows(os.path.join(results, "statements.csv"))
        self.assertGreater(len(committed), 30)
        key = lambda row: (row["statement"], row["sub_claim"], row["regime_or_pair"], row["quantity"])
        self.assertEqual([key(x) for x in made], [key(x) for x in committed])
        for a, b in zip(made, committed):
            self.assertEqual(a["verdict"], b["verdict"], key(a))
            self.assertEqual(a["n"], b["n"], key(a))
            self.assertTrue(close(a["mean"], b["mean"]), (key(a), a["mean"], b["mean"]))
            # the committed rows keep 10 digits: a spread of values that agree to 1e-5 moves in its 6th digit
            scale = abs(float(b["mean"])) if b["mean"] not in ("", "nan") else 0.0
            same_std = close(a["std"], b["std"]) or (a["std"] and b["std"] and
                                                     abs(float(a["std"]) - float(b["std"])) <= 1e-7 * scale)
            self.assertTrue(same_std, (key(a), a["std"], b["std"]))
        with open(os.path.join(results, "report.md")) as f:
            text = f.read()
        self.assertIn("Verdicts:", text)
        self.assertNotIn("failed for:", text)  # nothing to analyze, and no failure reported for it


if __name__ == "__main__":
    unittest.main()

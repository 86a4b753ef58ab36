"""Tests of tools/studies/reproduction/committed_rows.py, which keeps the committed rows of a reading
study's points finished on another machine (run.sh): `defer` lists those with no folder here, `merge`
keeps them in sweep.csv where this machine's sweep has them unfinished, and nothing else.

Run by CTest as /usr/bin/python3 -m unittest -v test_committed_rows with SLAGDEM_SOURCE set.
"""
import csv
import os
import shutil
import subprocess
import tempfile
import unittest

SRC = os.environ.get("SLAGDEM_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
TOOL = os.path.join(SRC, "tools", "studies", "reproduction", "committed_rows.py")


def write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def read(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def run(*args):
    return subprocess.run(["/usr/bin/python3", TOOL, *args], capture_output=True, text=True)


class CommittedRows(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="slagdem-rows-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_defer_lists_finished_points_without_a_folder(self):
        committed = os.path.join(self.tmp, "committed.csv")
        write(committed, ["point", "status", "k"], [["a", "finished", "1"], ["b", "finished", "2"],
                                                   ["c", "stopped", "3"], ["d", "not run", ""]])
        points = os.path.join(self.tmp, "points")
        os.makedirs(os.path.join(points, "b"))
        r = run("defer", committed, points)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.split(), ["a"])  # b has its folder here; c and d are not finished
        r = run("defer", os.path.join(self.tmp, "none.csv"), points)  # nothing committed: nothing deferred
        self.assertEqual((r.returncode, r.stdout), (0, ""))

    def test_merge_keeps_committed_rows_of_points_not_finished_here(self):
        committed = os.path.join(self.tmp, "committed.csv")
        write(committed, ["point", "status", "k", "old_only"],
              [["a", "finished", "1.5", "x"], ["b", "finished", "2.5", "y"], ["c", "finished", "3.5", "z"]])
        new = os.path.join(self.tmp, "new.csv")
        write(new, ["point", "status", "k", "new_only"],
              [["a", "not run", "", ""], ["b", "finished", "2.5", "q"], ["c", "stopped", "", ""], ["e", "finished", "9", "w"]])
        r = run("merge", new, committed)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("kept the committed rows of 2 point(s)", r.stdout)
        rows = read(committed)
        self.assertEqual(rows[0], ["point", "status", "k", "new_only", "old_only"])
        self.assertEqual(rows[1:], [["a", "finished", "1.5", "", "x"],   # committed: not finished here
                                    ["b", "finished", "2.5", "q", ""],   # finished here: this machine's row
                                    ["c", "finished", "3.5", "", "z"],
                                    ["e", "finished", "9", "w", ""]])
        self.assertFalse(os.path.exists(committed + ".tmp"))

    def test_bad_input(self):
        r = run("merge", os.path.join(self.tmp, "missing.csv"), os.path.join(self.tmp, "c.csv"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("missing.csv: No such file or directory", r.stderr)
        bad = os.path.join(self.tmp, "bad.csv")
        write(bad, ["x", "y"], [["1", "2"]])
        r = run("merge", bad, os.path.join(self.tmp, "c.csv"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("bad.csv:1: not a sweep.csv", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "c.csv")))
        self.assertEqual(run("sort", bad, bad).returncode, 2)


if __name__ == "__main__":
    unittest.main()

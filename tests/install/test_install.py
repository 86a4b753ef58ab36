"""`cmake --install` gives programs a user calls by name, from any folder.

Installs the build into a fresh prefix and, with only PREFIX/bin (and the system's) on PATH and no
OpenFOAM variables set: `slagdem check` and a short run of a shipped case copied out of the
repository, `slagdem compare` of that run with its figures (the installed scripts, not the source
tree's); with the gas solver built, a quick coupled case copied to another folder runs with its
Allrun (slagdemFoam found on PATH) and OpenFOAM's utilities run through `slagdem-foam`.

Run by CTest with CMAKE (cmake), BUILD (the build folder) and SLAGDEM_SOURCE in the environment;
the coupled test is registered only when the gas solver is built.
"""
import os
import shutil
import subprocess
import tempfile
import unittest

CMAKE = os.environ.get("CMAKE", "cmake")
BUILD = os.environ["BUILD"]
SRC = os.environ["SLAGDEM_SOURCE"]


class Install(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="slagdem-install-")
        cls.prefix = os.path.join(cls.tmp, "prefix")
        r = subprocess.run([CMAKE, "--install", BUILD, "--prefix", cls.prefix], capture_output=True, text=True)
        if r.returncode != 0:
            raise AssertionError(f"cmake --install failed:\n{r.stdout}\n{r.stderr}")
        cls.env = {k: v for k, v in os.environ.items()
                   if k not in ("WM_PROJECT_DIR", "FOAM_ETC", "SLAGDEM_FOAM", "SLAGDEM_TOOLS")}
        cls.env["PATH"] = os.path.join(cls.prefix, "bin") + ":/usr/bin:/bin"
        # a working folder outside the repository, with copies of the cases
        cls.work = os.path.join(cls.tmp, "work")
        os.makedirs(cls.work)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def sh(self, cmd, cwd=None, check=True):
        r = subprocess.run(cmd, shell=True, cwd=cwd or self.work, env=self.env, capture_output=True, text=True,
                           stdin=subprocess.DEVNULL, timeout=900)
        if check and r.returncode != 0:
            raise AssertionError(f"{cmd} failed ({r.returncode}):\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
        return r

    def test_slagdem_by_name(self):
        self.assertEqual(shutil.which("slagdem", path=self.env["PATH"]), os.path.join(self.prefix, "bin", "slagdem"))
        shutil.copy(os.path.join(SRC, "cases", "body-force", "nsp-sw", "slice.yaml"), os.path.join(self.work, "case.yaml"))
        self.assertIn("# derived numbers", self.sh("slagdem check case.yaml").stdout)
        self.sh("slagdem run case.yaml --out run --quiet --set time.steps=2000")
        r = self.sh("slagdem compare run --out report --quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        for f in ("k_star.png", "k_star.pdf", "topview.png", "report.md"):
            self.assertTrue(os.path.isfile(os.path.join(self.work, "report", f)), f)
        # the figure scripts are the installed ones
        self.assertTrue(os.path.isfile(os.path.join(self.prefix, "share", "slagdem", "tools", "analysis",
                                                    "compare_plots.py")))

    def test_coupled_case_from_another_folder(self):
        case = os.path.join(self.work, "coupled")
        shutil.copytree(os.path.join(SRC, "cases", "coupled", "nsp-sw", "quick"), case,
                        ignore=shutil.ignore_patterns("dem", "log.*", "processor*", "polyMesh", "[1-9]*"))
        self.sh("./Allrun", cwd=case)
        with open(os.path.join(case, "log.slagdemFoam")) as f:
            self.assertIn("End", f.read())
        self.assertTrue(os.path.isfile(os.path.join(case, "dem", "summary.json")))
        self.assertEqual(self.sh("slagdem-foam foamDictionary constant/couplingProperties -entry dragLaw -value",
                                 cwd=case).stdout.strip(), "DiFelice")
        self.sh("slagdem-foam foamToVTK -latestTime", cwd=case)
        self.assertTrue(os.path.isdir(os.path.join(case, "VTK")))
        self.assertIn("export WM_PROJECT_DIR=", self.sh("slagdem-foam").stdout)


if __name__ == "__main__":
    unittest.main()

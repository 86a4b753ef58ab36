#!/usr/bin/python3
"""What the resolved gas costs: a coupled slice run against the body-force slice run of the same
regime, with the same particles and the same DEM steps.

  /usr/bin/python3 tools/benchmark/coupled_cost.py [--regime nsp-nsw] [--steps 3000000] [--reps 1]
      [--slagdem build/dem/slagdem] [--foam build/solver/slagdemFoam] [--utheta U] [--out DIR]

The two runs go side by side, each alone on one core (taskset), so that both see the same machine
(the same other load, the same shared caches and memory bandwidth); with --reps > 1 the cores are
swapped between repetitions. The coupled case is cases/coupled/<regime>/slice as
tools/openfoam/make_coupled_cases.py writes it (its O-grid of 1216 cells, coupling interval 1000 DEM
steps, Δt_g = 1e-5 s, drag once per interval, `centre` void fraction, two-way, k-omega SST), with
endTime set to --steps DEM steps and one gas write at the end; the body-force run is
cases/body-force/<regime>/slice.yaml with time.steps = --steps and outputs as the coupled DEM's (an
energy row every 1000 steps, frames and checkpoints at the start and the end only).

Reported: the wall time of each process (start to exit; blockMesh, which the coupled case runs once
before, is reported apart), the loop times each program reports (summary.json's wall_seconds for
slagdem; "Coupled run: ... s (gas steps ... s, DEM and coupling ... s)" for slagdemFoam), the
ratio coupled / body force of the medians, and the wall impacts of both. Writes DIR/coupled_cost.md and
DIR/coupled_cost.json (default tools/benchmark/).
"""
import argparse
import datetime
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "openfoam"))
import make_coupled_cases  # noqa: E402

SPLIT = re.compile(r"^Coupling loop: DEM steps ([0-9.eE+-]+) s, drag ([0-9.eE+-]+) s, void fraction ([0-9.eE+-]+) s, "
                   r"exchange and kick ([0-9.eE+-]+) s, gas ([0-9.eE+-]+) s")
LOOP = re.compile(r"^Coupled run: ([0-9.eE+-]+) s \(gas steps ([0-9.eE+-]+) s, DEM and coupling ([0-9.eE+-]+) s\)")


def foam_env():
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("FOAM_ETC", env["WM_PROJECT_DIR"] + "/etc")
    return env


def set_control(d, **entries):
    path = os.path.join(d, "system", "controlDict")
    with open(path) as f:
        text = f.read()
    for k, v in entries.items():
        text, n = re.subn(rf"^{k} .*$", f"{k} {v};", text, count=1, flags=re.M)
        assert n == 1, k
    with open(path, "w") as f:
        f.write(text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--regime", default="nsp-nsw", choices=make_coupled_cases.REGIMES)
    ap.add_argument("--steps", type=int, default=3_000_000, help="DEM steps of both runs (a multiple of 1000)")
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--slagdem", default=os.path.join(ROOT, "build", "dem", "slagdem"))
    ap.add_argument("--foam", default=os.path.join(ROOT, "build", "solver", "slagdemFoam"))
    ap.add_argument("--utheta", type=float, default=None, help="target swirl (default: the committed cases')")
    ap.add_argument("--work", default=os.path.join(HERE, "work", "coupled_cost"))
    ap.add_argument("--out", default=HERE)
    a = ap.parse_args(argv)
    interval = make_coupled_cases.VARIANTS["slice"]["interval"]
    if a.steps <= 0 or a.steps % interval:
        ap.error(f"--steps must be a positive multiple of the coupling interval {interval}")
    a.slagdem, a.foam = os.path.abspath(a.slagdem), os.path.abspath(a.foam)
    for exe in (a.slagdem, a.foam):
        if not os.access(exe, os.X_OK):
            ap.error(f"not an executable: {exe} (build with tools/build.sh)")
    ncpu = os.cpu_count() or 1
    if ncpu < 2:
        ap.error("needs two cores (the runs go side by side)")
    utheta = a.utheta if a.utheta is not None else make_coupled_cases.UTHETA[a.regime]
    end = a.steps * make_coupled_cases.DEM_DT
    rows = []
    for rep in range(a.reps):
        cores = (0, 1) if rep % 2 == 0 else (1, 0)
        base = os.path.join(a.work, f"rep{rep}")
        shutil.rmtree(base, ignore_errors=True)
        os.makedirs(base)
        cc = os.path.join(base, "coupled")
        make_coupled_cases.write(cc, a.regime, "slice", utheta)
        set_control(cc, endTime=f"{end:.12g}", writeInterval=f"{end:.12g}")
        t0 = time.monotonic()
        subprocess.run(["blockMesh"], cwd=cc, env=foam_env(), check=True, stdout=subprocess.DEVNULL)
        t_mesh = time.monotonic() - t0
        bf = os.path.join(base, "body-force")
        bf_cmd = ["taskset", "-c", str(cores[0]), a.slagdem, "run",
                  os.path.join(ROOT, "cases", "body-force", a.regime, "slice.yaml"), "--out", bf, "--quiet",
                  "--set", f"time.steps={a.steps}",
                  "--set", "output={energy_every: 1000, frame_every_tstar: 0, checkpoint_every_tstar: 0}"]
        cc_cmd = ["taskset", "-c", str(cores[1]), a.foam]
        load = os.getloadavg()[0]
        print(f"rep {rep}: body force on core {cores[0]}, coupled on core {cores[1]}, {a.steps} DEM steps ...",
              flush=True)
        start = time.monotonic()
        with open(os.path.join(cc, "log.slagdemFoam"), "w") as log:
            pc = subprocess.Popen(cc_cmd, cwd=cc, env=foam_env(), stdout=log, stderr=subprocess.STDOUT)
            pb = subprocess.Popen(bf_cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            done = {}
            while len(done) < 2:
                for name, p in (("body force", pb), ("coupled", pc)):
                    if name not in done and p.poll() is not None:
                        done[name] = time.monotonic() - start
                time.sleep(0.2)
        if pb.returncode != 0:
            raise SystemExit(f"slagdem failed: {pb.stderr.read()[-2000:]}")
        if pc.returncode != 0:
            raise SystemExit(f"slagdemFoam failed: see {cc}/log.slagdemFoam")
        with open(os.path.join(bf, "summary.json")) as f:
            summary = json.load(f)
        loop, split = None, None
        with open(os.path.join(cc, "log.slagdemFoam")) as f:
            for line in f:
                m = LOOP.match(line)
                if m:
                    loop = [float(x) for x in m.groups()]
                m = SPLIT.match(line)
                if m:
                    split = [float(x) for x in m.groups()]
        if loop is None:
            raise SystemExit(f"no 'Coupled run:' line in {cc}/log.slagdemFoam")
        with open(os.path.join(cc, "dem", "summary.json")) as f:
            cc_summary = json.load(f)
        row = {
            "rep": rep, "cores": {"body_force": cores[0], "coupled": cores[1]}, "load_before": load,
            "body_force_process_s": done["body force"], "body_force_loop_s": summary["wall_seconds"],
            "coupled_process_s": done["coupled"], "coupled_loop_s": loop[0], "coupled_gas_s": loop[1],
            "coupled_dem_s": loop[2], "blockMesh_s": t_mesh,
            # the coupled run's DEM steps alone, and what the coupling adds to them
            "coupled_dem_steps_s": split[0] if split else float("nan"),
            "coupled_overhead_s": loop[0] - split[0] if split else float("nan"),
            "body_force_wall_impacts": summary.get("wall_impacts"), "coupled_wall_impacts": cc_summary.get("wall_impacts"),
        }
        print("  " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()
                               if k not in ("cores",)), flush=True)
        rows.append(row)

    med = {k: statistics.median(r[k] for r in rows) for k in
           ("body_force_process_s", "body_force_loop_s", "coupled_process_s", "coupled_loop_s", "coupled_gas_s",
            "coupled_dem_s", "blockMesh_s", "coupled_dem_steps_s", "coupled_overhead_s")}
    ratio_process = med["coupled_process_s"] / med["body_force_process_s"]
    ratio_loop = med["coupled_loop_s"] / med["body_force_loop_s"]
    result = {"date": datetime.datetime.now().isoformat(timespec="seconds"), "regime": a.regime, "steps": a.steps,
              "utheta": utheta, "reps": a.reps, "slagdem": a.slagdem, "slagdemFoam": a.foam, "runs": rows,
              "medians": med, "ratio_process": ratio_process, "ratio_loop": ratio_loop}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "coupled_cost.json"), "w") as f:
        json.dump(result, f, indent=1)
    md = [f"# Coupled slice run against the body-force slice run ({a.regime.upper()})", "",
          f"{result['date']}; `{' '.join(['tools/benchmark/coupled_cost.py'] + (argv if argv is not None else sys.argv[1:]))}`",
          "",
          f"{a.steps} DEM steps of 6050 particles (Δt = 1e-8 s); coupled: ⟨u_θ⟩ = {utheta:g} m/s, 1216 gas cells, "
          f"coupling interval 1000 DEM steps (Δt_g = 1e-5 s), drag once per interval, `centre` void fraction, two-way, "
          f"k-ω SST. The two runs side by side, one per core; {a.reps} repetition(s), medians.", "",
          "| | body force | coupled | coupled / body force |", "|---|---|---|---|",
          f"| process wall time [s] | {med['body_force_process_s']:.1f} | {med['coupled_process_s']:.1f} | **{ratio_process:.3f}** |",
          f"| loop [s] | {med['body_force_loop_s']:.1f} | {med['coupled_loop_s']:.1f} (gas {med['coupled_gas_s']:.1f}, DEM and coupling {med['coupled_dem_s']:.1f}) | {ratio_loop:.3f} |",
          f"| wall impacts (summary.json) | {rows[0]['body_force_wall_impacts']} | {rows[0]['coupled_wall_impacts']} | |",
          f"| the coupled run's DEM steps alone [s] | | {med['coupled_dem_steps_s']:.1f} | |",
          f"| what the coupling adds to them (gas, drag, void fraction, exchange, logs) [s] | | "
          f"{med['coupled_overhead_s']:.1f} | coupled / its own DEM: {med['coupled_process_s'] / med['coupled_dem_steps_s']:.3f} |",
          "", f"blockMesh (once per coupled case, not in the times above): {med['blockMesh_s']:.2f} s.",
          "The two runs differ in how the particles move (the gas leaves most of them in the slow central core,"
          " the body force throws them at the wall), so their DEM steps cost differently; the last two rows"
          " separate the coupling's own cost.", ""]
    with open(os.path.join(a.out, "coupled_cost.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())

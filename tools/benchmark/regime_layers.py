#!/usr/bin/python3
"""slagdem (two builds) against LIGGGHTS 3.8's core on each regime's wall layer at t/t* = 100.

For each body-force regime, the slice case's state at t/t* = 100 (6,050 particles on and near the
wall) is written twice from the same numbers, as a slagdem particle CSV and as a LIGGGHTS data file
(benchmark.py's writers), and three programs run the same number of steps from it, alternating,
one process each:

  B    LIGGGHTS 3.8, the project's deck (tools/liggghts/in.slagdem-crosscheck) with the regime's
       coefficients and `BF 0`: its DEM core without the body force (as benchmark.py's B);
  OLD  a slagdem build, the regime's slice case (cases/body-force/<regime>/slice.yaml) with its swirl
       force and the wall's rolling model of B (the same work);
  NEW  another slagdem build, the same case.

  /usr/bin/python3 tools/benchmark/regime_layers.py --old OLD_SLAGDEM --new NEW_SLAGDEM [--steps 20000]
      [--reps 3] [--runs DIR] [--regimes nsp-nsw,nsp-sw,sp-nsw,sp-sw] [--out regime_layers.md]

The wall's rolling model is `cdt` on the non-sticky walls (mu_r = 0.3, as shipped) and `epsd2` on
the sticky ones (mu_r = 5e3) in both programs: `cdt` there reverses the spins every step at
dt = 1e-8 s and blows up within a thousand steps in both (slagdem stops with an overlap fault,
LIGGGHTS loses particles), and LIGGGHTS has no `cdt_noreverse`, the shipped model.

The states come from slice runs of the shipped cases that reached t/t* = 100: the first folder
DIR/<regime>-slice* (default runs/body-force, the main job's runs), its final state if it ended at
t/t* = 100, else its frame nearest to t/t* = 100. A regime without such a run is run here first
(`NEW run cases/body-force/<regime>/slice.yaml`, 10-25 min on one core) into the cache folder.
Particle-steps per second come from each program's own loop time (LIGGGHTS: `Loop time of`;
slagdem: `wall_seconds` of summary.json); medians of the repetitions, with their ranges. OLD and
NEW's final states are compared byte for byte. Run it on an otherwise idle machine: the load
average before each run is in the table.
"""
import argparse
import datetime
import filecmp
import glob
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import types

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchmark  # noqa: E402  (the writers, the programs' runners, the machine's description)

ROOT = benchmark.ROOT
REGIMES = ["nsp-nsw", "nsp-sw", "sp-nsw", "sp-sw"]
ROLLING = {"nsp-nsw": "cdt", "nsp-sw": "epsd2", "sp-nsw": "cdt", "sp-sw": "epsd2"}  # the wall's, both programs
CASE = os.path.join(ROOT, "cases", "body-force", "%s", "slice.yaml")


def frame_step(path):
    m = re.search(r"frame-(\d+)\.vtp$", path)
    return int(m.group(1)) if m else None


def state_of_run(folder):
    """(positions, velocities, spins, radius, material, t/t*, label) of a slice run at t/t* = 100."""
    summ = json.load(open(os.path.join(folder, "summary.json")))
    with open(os.path.join(folder, "case.resolved.yaml")) as f:
        case = yaml.safe_load(f)
    dt, ts = summ["dt"], summ["t_star"]
    if abs(summ["t_over_tstar"] - 100.0) < 0.05 and os.path.exists(os.path.join(folder, "final_state.csv")):
        pos, vel, om, r, mat = benchmark.read_state_csv(os.path.join(folder, "final_state.csv"))
        return pos, vel, om, r, mat, summ["t_over_tstar"], "final_state.csv"
    frames = [f for f in glob.glob(os.path.join(folder, "particles", "frame-*.vtp")) if frame_step(f) is not None]
    if not frames:
        return None
    best = min(frames, key=lambda f: abs(frame_step(f) * dt / ts - 100.0))
    tt = frame_step(best) * dt / ts
    if abs(tt - 100.0) > 1.0:
        return None
    a = benchmark.crosscheck.read_vtp(best)
    order = np.argsort(a["id"])
    radii = np.unique(a["radius"])
    if len(radii) != 1:
        sys.exit("regime_layers: %s: particles of several radii" % best)
    mat = case["particles"]["material"]
    return (a["Points"][order], a["velocity"][order], a["omega"][order], float(radii[0]), mat, tt,
            os.path.relpath(best, folder))


def prepare_state(args, regime):
    stem = os.path.join(args.cache, "layer-" + regime)
    if not all(os.path.exists(stem + e) for e in (".csv", ".data", ".json")):
        found = sorted(d for d in glob.glob(os.path.join(args.runs, regime + "-slice*")) if os.path.isdir(d))
        got = None
        for d in found:
            if os.path.exists(os.path.join(d, "summary.json")):
                got = state_of_run(d)
                if got:
                    src = d
                    break
        if got is None:
            src = os.path.join(args.cache, regime + "-slice-t100")
            print("regime_layers: no slice run of %s at t/t* = 100 in %s: running it into %s" % (regime, args.runs, src),
                  flush=True)
            if os.path.exists(src):
                shutil.rmtree(src)
            subprocess.run([args.new, "run", CASE % regime, "--out", src, "--quiet"], check=True)
            got = state_of_run(src)
            if got is None:
                sys.exit("regime_layers: %s did not reach t/t* = 100" % src)
        pos, vel, om, r, mat, tt, what = got
        info = benchmark.write_state(stem, pos, vel, om, r, mat, 0.001, "%s at t/t* = %.2f (%s)"
                                     % (os.path.relpath(src, ROOT), tt, what))
        info["regime"] = regime
        info["case"] = CASE % regime
        with open(stem + ".json", "w") as f:
            json.dump(info, f, indent=1)
    st = json.load(open(stem + ".json"))
    st["stem"] = stem
    st["rolling"] = ROLLING[regime]
    return st


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--old", required=True, help="the slagdem build to compare against")
    ap.add_argument("--new", required=True, help="the slagdem build measured")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "body-force"))
    ap.add_argument("--regimes", default=",".join(REGIMES))
    ap.add_argument("--liggghts", default="/usr/bin/liggghts")
    ap.add_argument("--cache", default=os.path.join(HERE, "cache"))
    ap.add_argument("--workdir", default=os.path.join(HERE, "work", "regime_layers"))
    ap.add_argument("--out", default=os.path.join(HERE, "regime_layers.md"))
    a = ap.parse_args()
    regimes = [r.strip() for r in a.regimes.split(",") if r.strip()]
    for r in regimes:
        if r not in REGIMES:
            ap.error("--regimes: unknown regime '%s' (allowed: %s)" % (r, ", ".join(REGIMES)))
    for k in ("old", "new", "liggghts"):
        if not os.access(getattr(a, k), os.X_OK):
            ap.error("--%s: %s is not an executable" % (k, getattr(a, k)))
    os.makedirs(a.cache, exist_ok=True)
    os.makedirs(a.workdir, exist_ok=True)
    started = datetime.datetime.now().astimezone()
    copies = {}
    for k in ("old", "new"):
        copies[k] = os.path.join(a.workdir, "slagdem-" + k)
        shutil.copy2(getattr(a, k), copies[k])
    states = {r: prepare_state(a, r) for r in regimes}
    # benchmark.py's runners read these from their args
    bargs = types.SimpleNamespace(liggghts=a.liggghts, run_steps=a.steps, mpirun="mpirun")
    rows = []
    for r in regimes:
        st = states[r]
        res = {"B": [], "old": [], "new": []}
        info = {}
        for rep in range(a.reps):
            for key in ("B", "old", "new"):
                wd = os.path.join(a.workdir, r, "%s%d" % (key, rep + 1))
                if os.path.exists(wd):
                    shutil.rmtree(wd)
                load = benchmark.loadavg()[0]
                if key == "B":
                    out = benchmark.run_liggghts(bargs, st, False, wd)
                    info["B_atoms"] = out["atoms_end"]
                else:
                    bargs.slagdem_copy = copies[key]
                    out = benchmark.run_slagdem(bargs, st, wd)
                    info[key] = out
                rate = st["particles"] * a.steps / out["loop"]
                res[key].append((rate, load))
                print("%-8s %-3s rep %d: loop %.3f s, %.3g particle-steps/s (load %.2f before)"
                      % (r, key, rep + 1, out["loop"], rate, load), flush=True)
        same = filecmp.cmp(os.path.join(a.workdir, r, "old1", "out", "final_state.csv"),
                           os.path.join(a.workdir, r, "new1", "out", "final_state.csv"), shallow=False)
        rows.append((r, st, res, info, same))

    def med(v):
        return statistics.median(x[0] for x in v)

    def rng(v):
        return "%.3g–%.3g" % (min(x[0] for x in v), max(x[0] for x in v))

    lines = ["# slagdem against LIGGGHTS 3.8's core on each regime's wall layer at t/t* = 100", "",
             "`/usr/bin/python3 tools/benchmark/regime_layers.py --old %s --new %s --steps %d --reps %d`"
             % (a.old, a.new, a.steps, a.reps), "",
             "%s; %s; %d steps from each state, one process, B OLD NEW alternating, %d runs each; particle-steps per "
             "second of each program's loop (medians, ranges); load = the largest 1-minute load average seen before "
             "a run. B = LIGGGHTS 3.8 (%s) with the regime's coefficients and no body force; OLD = `%s`, NEW = `%s`, "
             "with the swirl force; the wall's rolling model (both programs) in the state column."
             % (started.strftime("%Y-%m-%d %H:%M %Z"), benchmark.machine()["cpu"], a.steps, a.reps, a.liggghts,
                a.old, a.new), "",
             "| regime | state | touching pairs / wall contacts (NEW, at the end) | B LIGGGHTS core | OLD | NEW | "
             "NEW / OLD | NEW / B | OLD / B | load | B's particles at the end | OLD and NEW final states |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r, st, res, info, same in rows:
        b, o, n = med(res["B"]), med(res["old"]), med(res["new"])
        load = max(x[1] for k in res for x in res[k])
        lines.append("| %s | %s; wall rolling `%s` | %s / %s | %.3g (%s) | %.3g (%s) | %.3g (%s) | %.2f | %.2f | %.2f | %.2f | %s of %d | %s |"
                     % (r.upper(), st["state"], st["rolling"], info["new"].get("pair_contacts"), info["new"].get("wall_contacts"),
                        b, rng(res["B"]), o, rng(res["old"]), n, rng(res["new"]), n / o, n / b, o / b, load,
                        info["B_atoms"], st["particles"], "identical" if same else "differ"))
    text = "\n".join(lines) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

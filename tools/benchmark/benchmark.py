#!/usr/bin/python3
"""Side-by-side performance benchmark: slagdem against LIGGGHTS 3.8 on the same work.

One command, one machine, one run at a time:

  /usr/bin/python3 tools/benchmark/benchmark.py [--steps 2000] [--reps 3]

1. Prepares two starting states, each as a slagdem particle CSV and a LIGGGHTS data file written from
   the same numbers (tools/liggghts/make_state.py's writers, %.17g), cached in tools/benchmark/cache/:
   - insertion: the NSP-NSW full case's inserted state (60,500 particles at rest, R_ins = 5 mm,
     z in [0, 0.01) periodic), taken from slagdem itself (`run full.yaml --set time.steps=0`);
   - wall-layer: the NSP-NSW full case run by slagdem to t/t* = 100, its final_state.csv
     (runs/body-force/nsp-nsw-full/, made here if missing: `slagdem run full.yaml`, about 1 h on
     one core, resumable with `slagdem restart`; reused afterwards);
   - slice: the NSP-NSW slice's final state at t/t* = 100 (for the small memory runs).
2. Runs, per state and process count (--procs, default 1,2 when mpirun is installed; K > 1 through
   `mpirun --bind-to core -np K` for both programs), A B C A B C ... (--reps times each), the same
   steps, dt = 1e-8, skin 5e-5:
   A LIGGGHTS with the swirl body force (atom-style variables, tools/liggghts/in.slagdem-crosscheck),
   B LIGGGHTS with `fix addforce 0 0 0` (its DEM core alone),
   C slagdem with its swirl body force (full.yaml with insertion from the state's CSV).
   Wall time of each process, LIGGGHTS's "Loop time of" and time breakdown, slagdem's loop
   wall_seconds (summary.json), peak RSS (/usr/bin/time -f %M, else VmHWM polled from /proc).
3. Writes tools/benchmark/results.md (and results.json) and prints the tables.
"""
import argparse
import datetime
import hashlib
import json
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import time
import types

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "liggghts"))
import make_state   # noqa: E402  (writers of the CSV and the data file)
import crosscheck   # noqa: E402  (the study's coefficients, the deck path)

FULL_CASE = os.path.join(ROOT, "cases", "body-force", "nsp-nsw", "full.yaml")
SLICE_CASE = os.path.join(ROOT, "cases", "body-force", "nsp-nsw", "slice.yaml")
SLICE_RUN = os.path.join(ROOT, "runs", "body-force", "nsp-nsw-slice")
FULL_RUN = os.path.join(ROOT, "runs", "body-force", "nsp-nsw-full")
TIME_BIN = "/usr/bin/time"
HEADER = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material"


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=3000, help="steps per run, all programs (default 3000)")
    p.add_argument("--reps", type=int, default=3, help="runs of each program per state (default 3)")
    p.add_argument("--states", default="insertion,wall-layer", help="comma list of insertion, wall-layer")
    p.add_argument("--slagdem", default=os.path.join(ROOT, "build", "dem", "slagdem"),
                   help="slagdem binary; copied into the work folder first, only the copy is run")
    p.add_argument("--liggghts", default="/usr/bin/liggghts")
    p.add_argument("--cache", default=os.path.join(HERE, "cache"), help="cached states (reused)")
    p.add_argument("--workdir", default=os.path.join(HERE, "work"), help="run folders, logs")
    p.add_argument("--results", default=os.path.join(HERE, "results.md"))
    p.add_argument("--small-steps", type=int, default=200,
                   help="steps of the small (6,050-particle slice) memory runs; 0 = skip them")
    p.add_argument("--procs", default=None,
                   help="process counts, comma separated: each program runs on each (K > 1 through --mpirun); "
                        "default 1,2 when mpirun is installed, else 1")
    p.add_argument("--mpirun", default="mpirun --bind-to core",
                   help="launcher with its options for K > 1 processes (default: %(default)s)")
    p.add_argument("--report-only", action="store_true",
                   help="run nothing: rewrite results.md from the results.json beside it")
    return p.parse_args(argv)


# ------------------------------------------------------------------------------------------- utils

def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for b in iter(lambda: f.read(1 << 20), b""):
            h.update(b)
    return h.hexdigest()


def loadavg():
    with open("/proc/loadavg") as f:
        return [float(x) for x in f.read().split()[:3]]


def cpu_busy(seconds=1.0):
    """Share of all cores busy over `seconds` (from /proc/stat), measured just before a run."""
    def snap():
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
        idle = v[3] + v[4]
        return sum(v), idle
    t0, i0 = snap()
    time.sleep(seconds)
    t1, i1 = snap()
    return 1.0 - (i1 - i0) / max(1, t1 - t0)


def machine():
    model = "?"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    mem = "?"
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemTotal"):
                mem = "%.1f GiB" % (int(line.split()[1]) / 1048576)
    return {"nproc": os.cpu_count(), "cpu": model, "mem": mem, "kernel": os.uname().release,
            "host": os.uname().nodename}


def run_measured(cmd, cwd, log):
    """Run cmd; return (exit code, process wall seconds, peak RSS in kB)."""
    use_time = os.access(TIME_BIN, os.X_OK)
    tfile = os.path.join(cwd, "time.txt")
    full = ([TIME_BIN, "-f", "%M", "-o", tfile] + cmd) if use_time else cmd
    with open(log, "w") as out:
        t0 = time.monotonic()
        proc = subprocess.Popen(full, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
        hwm = 0
        if not use_time:     # poll VmHWM of the process itself
            while proc.poll() is None:
                try:
                    with open("/proc/%d/status" % proc.pid) as f:
                        for line in f:
                            if line.startswith("VmHWM"):
                                hwm = max(hwm, int(line.split()[1]))
                except OSError:
                    pass
                time.sleep(0.05)
        rc = proc.wait()
        wall = time.monotonic() - t0
    if use_time:
        try:
            hwm = int(open(tfile).read().strip().splitlines()[-1])
        except (OSError, ValueError, IndexError):
            hwm = 0
    return rc, wall, hwm


# ------------------------------------------------------------------------------------------ states

def read_state_csv(path):
    with open(path) as f:
        head = f.readline().strip()
        if head != HEADER:
            sys.exit("benchmark: %s: unexpected header %r" % (path, head))
        rows = [line.strip().split(",") for line in f if line.strip()]
    ids = np.array([int(r[0]) for r in rows])
    num = np.array([[float(v) for v in r[1:11]] for r in rows])
    order = np.argsort(ids)
    num = num[order]
    mats = sorted(set(r[11] for r in rows))
    radii = np.unique(num[:, 9])
    if len(radii) != 1 or len(mats) != 1:
        sys.exit("benchmark: %s: expected one radius and one material (got %s, %s)" % (path, radii, mats))
    return num[:, 0:3], num[:, 3:6], num[:, 6:9], float(radii[0]), mats[0]


def write_state(stem, pos, vel, omega, radius, material, height, label):
    """CSV + data file from the same numbers, through make_state's writers."""
    a = types.SimpleNamespace(n=len(pos), radius=radius, material=material, density=crosscheck.DENSITY,
                              cylinder_radius=crosscheck.CYL_RADIUS, height=height, seed=0)
    make_state.write_csv(stem + ".csv", a, pos, vel, omega)
    make_state.write_data(stem + ".data", a, pos, vel, omega)
    info = {"state": label, "particles": len(pos), "height": height, "radius": radius,
            "csv_sha256": sha256(stem + ".csv"), "data_sha256": sha256(stem + ".data")}
    with open(stem + ".json", "w") as f:
        json.dump(info, f, indent=1)
    return info


def slice_final_state(slagdem, cache):
    src = os.path.join(SLICE_RUN, "final_state.csv")
    if os.path.exists(src):
        return src, "runs/body-force/nsp-nsw-slice/final_state.csv (t/t* = 100)"
    out = os.path.join(cache, "nsp-nsw-slice-run")
    print("benchmark: %s missing: running the NSP-NSW slice to t/t* = 100 (about 7 min)" % src, flush=True)
    if os.path.exists(out):
        shutil.rmtree(out)
    subprocess.run([slagdem, "run", SLICE_CASE, "--out", out, "--quiet"], check=True)
    return os.path.join(out, "final_state.csv"), "slice run here to t/t* = 100 (%s)" % out


def full_final_state(slagdem):
    """The full case's state at t/t* = 100 (a dense wall layer), run here once if missing."""
    src = os.path.join(FULL_RUN, "final_state.csv")
    if not os.path.exists(src):
        if os.path.isdir(FULL_RUN):
            print("benchmark: resuming the NSP-NSW full run in %s" % FULL_RUN, flush=True)
            subprocess.run([slagdem, "restart", FULL_RUN], check=True)
        else:
            print("benchmark: running the NSP-NSW full case to t/t* = 100 into %s (about 1 h)" % FULL_RUN, flush=True)
            subprocess.run([slagdem, "run", FULL_CASE, "--out", FULL_RUN], check=True)
    summary = json.load(open(os.path.join(FULL_RUN, "summary.json")))
    return src, "runs/body-force/nsp-nsw-full/final_state.csv: the full case run by slagdem to t/t* = %.4g" % summary["t_over_tstar"]


def prepare_states(slagdem, cache, want):
    os.makedirs(cache, exist_ok=True)
    states = {}
    H = 0.01
    if "insertion" in want:
        stem = os.path.join(cache, "insertion")
        if not all(os.path.exists(stem + e) for e in (".csv", ".data", ".json")):
            tmp = os.path.join(cache, "insertion-run")
            if os.path.exists(tmp):
                shutil.rmtree(tmp)
            subprocess.run([slagdem, "run", FULL_CASE, "--out", tmp, "--set", "time.steps=0", "--quiet"], check=True)
            pos, vel, om, r, mat = read_state_csv(os.path.join(tmp, "final_state.csv"))
            write_state(stem, pos, vel, om, r, mat, H,
                        "insertion state of cases/body-force/nsp-nsw/full.yaml (slagdem run --set time.steps=0)")
        states["insertion"] = json.load(open(stem + ".json"))
        states["insertion"]["stem"] = stem
    if "wall-layer" in want:
        stem = os.path.join(cache, "wall-layer")
        if not all(os.path.exists(stem + e) for e in (".csv", ".data", ".json")):
            src, what = full_final_state(slagdem)
            pos, vel, om, r, mat = read_state_csv(src)
            write_state(stem, pos, vel, om, r, mat, H, what)
        states["wall-layer"] = json.load(open(stem + ".json"))
        states["wall-layer"]["stem"] = stem
    if "slice" in want:
        sstem = os.path.join(cache, "slice")
        if not all(os.path.exists(sstem + e) for e in (".csv", ".data", ".json")):
            src, what = slice_final_state(slagdem, cache)
            pos, vel, om, r, mat = read_state_csv(src)
            write_state(sstem, pos, vel, om, r, mat, 0.001, "NSP-NSW slice final state, 6,050 particles: " + what)
        states["slice"] = json.load(open(sstem + ".json"))
        states["slice"]["stem"] = sstem
    return states


# ---------------------------------------------------------------------------------------- programs

def liggghts_vars(state, steps, bf):
    # (a state of one regime, regime_layers.py, carries its regime; the full case's states are NSP-NSW)
    regime = state.get("regime", "nsp-nsw")
    pp, pw = crosscheck.REGIMES[regime]["pp"], crosscheck.REGIMES[regime]["pw"]
    return {
        "DATA": state["stem"] + ".data", "NS": str(steps), "DT": "1e-08", "THERMO": str(steps),
        "YM": repr(crosscheck.YOUNG), "NU": repr(crosscheck.POISSON),
        "EPP": repr(pp[0]), "EPW": repr(pw[0]), "MUPP": repr(pp[1]), "MUPW": repr(pw[1]),
        "MURPP": repr(pp[2]), "MURPW": repr(pw[2]),
        "COHPP": repr(crosscheck.COHESION), "COHPW": repr(crosscheck.COHESION),
        "ROLLW": state.get("rolling", "cdt"), "ROLLPP": "off", "RCYL": repr(crosscheck.CYL_RADIUS),
        "BF": "1" if bf else "0",
        "OM2": repr(crosscheck.OMEGA ** 2), "A": repr(crosscheck.TANGENTIAL_RATIO),
        "RCUT": repr(crosscheck.CUTOFF), "SKIN": repr(crosscheck.SKIN), "REBUILD": "0", "COUNT": "0",
        "DUMPDIR": ".",
    }


def parse_liggghts(path):
    """Loop time, thermo rows (step atoms ke rke) and the time breakdown (% of loop) of the log."""
    text = open(path).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    res = {"loop": float(m.group(1)) if m else None, "procs": int(m.group(2)) if m else None}
    rows = []
    inside = False
    for line in text.splitlines():
        w = line.split()
        if w[:4] == ["Step", "Atoms", "ke", "rke"]:
            inside = True
            continue
        if line.startswith("Loop time"):
            inside = False
        if inside and len(w) == 4:
            try:
                rows.append((int(w[0]), int(w[1]), float(w[2]), float(w[3])))
            except ValueError:
                pass
    res["thermo"] = rows
    br = {}
    for name in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
        pat = "Outpt|Output" if name == "Output" else name    # LIGGGHTS 3.8 prints "Outpt"
        m1 = re.search(r"^(?:%s)\s+time \(%%\) = ([0-9.eE+-]+) \(([0-9.eE+-]+)\)" % pat, text, re.M)
        m2 = re.search(r"^%s\s*\|([^\n]*)$" % name, text, re.M)
        if m1:
            br[name] = (float(m1.group(1)), float(m1.group(2)))
        elif m2:
            cols = [c.strip() for c in m2.group(1).split("|")]
            try:
                br[name] = (float(cols[2]), float(cols[-1]))   # avg seconds, %total
            except (ValueError, IndexError):
                pass
    res["breakdown"] = br
    return res


def launcher(args, np):
    return [] if np == 1 else shlex.split(args.mpirun) + ["-np", str(np)]


def run_liggghts(args, state, bf, wd, np=1):
    os.makedirs(wd, exist_ok=True)
    deck = os.path.join(wd, "in.slagdem-crosscheck")
    shutil.copy(crosscheck.DECK, deck)
    cmd = launcher(args, np) + [args.liggghts, "-in", deck, "-log", "log.liggghts", "-screen", "none", "-nocite"]
    for k, v in liggghts_vars(state, args.run_steps, bf).items():
        cmd += ["-var", k, v]
    with open(os.path.join(wd, "command.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    rc, wall, hwm = run_measured(cmd, wd, os.path.join(wd, "stdout.txt"))
    if rc != 0:
        sys.exit("benchmark: LIGGGHTS failed (exit %d) in %s" % (rc, wd))
    lg = parse_liggghts(os.path.join(wd, "log.liggghts"))
    last = lg["thermo"][-1] if lg["thermo"] else None
    return {"wall": wall, "loop": lg["loop"], "rss_kb": hwm, "breakdown": lg["breakdown"],
            "atoms_end": last[1] if last else None, "ke_t": last[2] if last else None,
            "ke_r": last[3] if last else None, "steps_end": last[0] if last else None}


def write_slagdem_case(path, state, steps):
    base = state.get("case", FULL_CASE)
    with open(base) as f:
        case = yaml.safe_load(f)
    if "regime" in state:  # the wall's rolling model of the LIGGGHTS deck, the same work
        case["models"]["rolling"] = state.get("rolling", "cdt")
    case["name"] = "benchmark-" + os.path.basename(state["stem"])
    case["domain"]["z_max"] = case["domain"]["z_min"] + state["height"]
    case["particles"] = {"radius": state["radius"], "material": "particle",
                         "insertion": {"type": "file", "path": os.path.abspath(state["stem"] + ".csv")}}
    case["time"] = {"dt": 1.0e-8, "steps": steps}
    case["output"] = {"energy_every": steps, "frame_every_tstar": 0, "checkpoint_every_tstar": 0}
    case["neighbor"]["skin"] = crosscheck.SKIN
    with open(path, "w") as f:
        f.write("# written by tools/benchmark/benchmark.py from %s\n" % os.path.relpath(base, ROOT))
        yaml.safe_dump(case, f, sort_keys=False, default_flow_style=None)


def run_slagdem(args, state, wd, np=1):
    os.makedirs(wd, exist_ok=True)
    case = os.path.join(wd, "case.yaml")
    write_slagdem_case(case, state, args.run_steps)
    out = os.path.join(wd, "out")
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = launcher(args, np) + [args.slagdem_copy, "run", case, "--out", out, "--quiet"]
    with open(os.path.join(wd, "command.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    rc, wall, hwm = run_measured(cmd, wd, os.path.join(wd, "stdout.txt"))
    if rc != 0:
        sys.exit("benchmark: slagdem failed (exit %d) in %s" % (rc, wd))
    s = json.load(open(os.path.join(out, "summary.json")))
    return {"wall": wall, "loop": s["wall_seconds"], "rss_kb": hwm, "atoms_end": s["particles"],
            "ke_t": s["final_kinetic_energy_translational"], "ke_r": s["final_kinetic_energy_rotational"],
            "steps_end": s["steps"], "pair_contacts": s.get("pair_contacts"),
            "wall_contacts": s.get("wall_contacts"), "neighbor_builds": s.get("neighbor_builds")}


PROGRAMS = [("A", "LIGGGHTS + body force (atom-style variables)"),
            ("B", "LIGGGHTS core (fix addforce 0 0 0)"),
            ("C", "slagdem + body force")]


def run_one(args, key, state, wd, np=1):
    if key == "A":
        return run_liggghts(args, state, True, wd, np)
    if key == "B":
        return run_liggghts(args, state, False, wd, np)
    return run_slagdem(args, state, wd, np)


# ----------------------------------------------------------------------------------------- report

def stats(v):
    return statistics.median(v), min(v), max(v)


def fmt_e(x):
    return "%.3g" % x


def report_only(args):
    with open(os.path.splitext(args.results)[0] + ".json") as f:
        d = json.load(f)
    runs, small = d["runs"], d["small_runs"]
    want = list(dict.fromkeys(r["state"] for r in runs))
    args.steps = d["steps"]
    args.reps = max(r["rep"] for r in runs)
    args.small_steps = small[0]["steps"] if small else 0
    args.liggghts = d.get("liggghts", args.liggghts)
    args.slagdem = d.get("slagdem", args.slagdem)
    args.proc_list = d.get("procs", [1])
    args.mpirun = d.get("mpirun", args.mpirun)
    for r in runs:
        r.setdefault("np", 1)
    started = datetime.datetime.fromisoformat(d["date"])
    report = build_report(args, want, d["states"], runs, small, d["machine"], d["slagdem_sha256"],
                          d["liggghts_sha256"], d["liggghts_version"], d["command"], started, d["total_seconds"])
    with open(args.results, "w") as f:
        f.write(report)
    print(report)
    return 0


def main(argv=None):
    args = parse_args(argv)
    if args.report_only:
        return report_only(args)
    if args.procs is None:
        args.procs = "1,2" if shutil.which(shlex.split(args.mpirun)[0]) else "1"
    args.proc_list = [int(k) for k in args.procs.split(",") if k.strip()]
    if os.geteuid() == 0:  # (CI and containers run as root; mpirun refuses root without these)
        os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    t_start = time.monotonic()
    started = datetime.datetime.now().astimezone()
    command = " ".join(["/usr/bin/python3", os.path.relpath(os.path.abspath(__file__), ROOT)] + sys.argv[1:])
    os.makedirs(args.workdir, exist_ok=True)
    args.slagdem_copy = os.path.join(args.workdir, "slagdem")
    shutil.copy2(args.slagdem, args.slagdem_copy)
    sd_sha = sha256(args.slagdem_copy)
    lg_sha = sha256(os.path.realpath(args.liggghts))
    lg_ver = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", "liggghts"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True).stdout.strip() or "?"
    mach = machine()
    print("benchmark: slagdem copy %s (sha256 %s), LIGGGHTS %s (%s), %d cores, %s"
          % (args.slagdem_copy, sd_sha[:16], args.liggghts, lg_ver, mach["nproc"], mach["cpu"]), flush=True)

    want = [s.strip() for s in args.states.split(",") if s.strip()]
    states = prepare_states(args.slagdem_copy, args.cache, want + (["slice"] if args.small_steps else []))
    for name in want:
        print("state %-10s %6d particles: %s" % (name, states[name]["particles"], states[name]["state"]), flush=True)

    runs = []   # dicts: state, np, prog, rep, metrics
    args.run_steps = args.steps
    for name in want:
        st = states[name]
        for np in args.proc_list:
            for rep in range(args.reps):
                for key, label in PROGRAMS:
                    la = loadavg()
                    busy = cpu_busy()
                    wd = os.path.join(args.workdir, name, "%s%d" % (key, rep + 1) + ("" if np == 1 else "-np%d" % np))
                    r = run_one(args, key, st, wd, np)
                    r.update({"state": name, "np": np, "prog": key, "rep": rep + 1, "load_before": la,
                              "busy_before": busy, "n": st["particles"], "steps": args.steps})
                    runs.append(r)
                    print("  %-10s np %d %s%d  load %.2f busy %3.0f%%  wall %7.2f s  loop %7.2f s  %.3g particle-steps/s  "
                          "peak RSS %7.1f MB  atoms at end %s" % (name, np, key, rep + 1, la[0], 100 * busy, r["wall"],
                                                                  r["loop"], st["particles"] * args.steps / r["loop"],
                                                                  r["rss_kb"] / 1024, r["atoms_end"]), flush=True)

    small = []
    if args.small_steps:
        args.run_steps = args.small_steps
        st = states["slice"]
        for key, label in PROGRAMS:
            wd = os.path.join(args.workdir, "small", key)
            la = loadavg()
            r = run_one(args, key, st, wd)
            r.update({"state": "slice", "prog": key, "n": st["particles"], "steps": args.small_steps,
                      "load_before": la})
            small.append(r)
            print("  small      %s   %d particles, %d steps: peak RSS %.1f MB" % (key, st["particles"],
                  args.small_steps, r["rss_kb"] / 1024), flush=True)

    total = time.monotonic() - t_start
    report = build_report(args, want, states, runs, small, mach, sd_sha, lg_sha, lg_ver, command, started, total)
    with open(args.results, "w") as f:
        f.write(report)
    with open(os.path.splitext(args.results)[0] + ".json", "w") as f:
        json.dump({"command": command, "date": started.isoformat(), "machine": mach, "slagdem_sha256": sd_sha,
                   "slagdem": args.slagdem, "liggghts": args.liggghts,
                   "liggghts_sha256": lg_sha, "liggghts_version": lg_ver, "steps": args.steps,
                   "procs": args.proc_list, "mpirun": args.mpirun,
                   "states": {k: {kk: vv for kk, vv in v.items()} for k, v in states.items()},
                   "runs": runs, "small_runs": small, "total_seconds": total}, f, indent=1)
    print()
    print(report)
    return 0


def build_report(args, want, states, runs, small, mach, sd_sha, lg_sha, lg_ver, command, started, total):
    L = []
    L.append("# slagdem vs LIGGGHTS 3.8: performance on the same work\n")
    L.append("Written by `tools/benchmark/benchmark.py` (see README.md in this folder).\n")
    L.append("- command: `%s` (from the repository root)" % command)
    L.append("- date: %s; total runtime of the command %.0f s (%.1f min)" % (started.strftime("%Y-%m-%d %H:%M %Z"),
                                                                        total, total / 60))
    L.append("- machine: %s cores (`nproc`), CPU `%s`, %s RAM, kernel %s; one run at a time, on %s process(es)%s"
             % (mach["nproc"], mach["cpu"], mach["mem"], mach["kernel"], " and ".join(str(k) for k in args.proc_list),
                "" if args.proc_list == [1] else " (K > 1: `%s -np K` for both programs)" % args.mpirun))
    L.append("- slagdem: a copy of `%s` (run from the work folder), sha256 `%s`"
             % (os.path.relpath(os.path.abspath(args.slagdem), ROOT), sd_sha))
    L.append("- LIGGGHTS: `%s`, Debian package %s, sha256 `%s`" % (args.liggghts, lg_ver, lg_sha))
    L.append("- %d steps per run, Δt = 1e-8 s, skin 5e-5 m (LIGGGHTS `neighbor 5e-5 bin`, `neigh_modify delay 0`, "
             "the project's deck unchanged), %d runs of each program per state, alternating A B C A B C ..."
             % (args.steps, args.reps))
    L.append("")
    L.append("Programs: **A** = LIGGGHTS with the swirl body force written as its users must write it (atom-style "
             "variables + `fix addforce v_fx v_fy 0`, `tools/liggghts/in.slagdem-crosscheck`, `BF 1`); "
             "**B** = LIGGGHTS with `fix addforce 0 0 0` (`BF 0`: its DEM core alone, no body force); "
             "**C** = slagdem with its swirl body force (`cases/body-force/nsp-nsw/full.yaml` with insertion from "
             "the state's CSV, `time.steps`, `energy_every = steps`, `frame_every_tstar 0` and "
             "`checkpoint_every_tstar 0` (first and last frame and one checkpoint at the end only), `--quiet`).\n")
    L.append("States (same numbers in the CSV and the data file, `%.17g`):\n")
    for name in want:
        st = states[name]
        L.append("- **%s** (%d particles): %s" % (name, st["particles"], st["state"]))
    L.append("")

    # throughput table
    groups = [(name, np) for name in want for np in args.proc_list]

    def of(name, np, key):
        return [r for r in runs if r["state"] == name and r.get("np", 1) == np and r["prog"] == key]

    L.append("## Throughput (particle-steps per second, from each program's own loop time)\n")
    L.append("| state | processes | program | median | min | max | loop s (median) | process wall s (median) | "
             "particle-steps/s from process wall (median) |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    med = {}
    for name, np in groups:
        for key, label in PROGRAMS:
            rs = of(name, np, key)
            if not rs:
                continue
            pss = [r["n"] * r["steps"] / r["loop"] for r in rs]
            pw = [r["n"] * r["steps"] / r["wall"] for r in rs]
            m, lo, hi = stats(pss)
            med[(name, np, key)] = m
            L.append("| %s | %d | %s %s | %s | %s | %s | %.2f | %.2f | %s |" % (
                name, np, key, label, fmt_e(m), fmt_e(lo), fmt_e(hi), statistics.median(r["loop"] for r in rs),
                statistics.median(r["wall"] for r in rs), fmt_e(statistics.median(pw))))
    L.append("")
    L.append("Loop times: LIGGGHTS's `Loop time of` (excludes its set-up: read_data, first neighbour build); "
             "slagdem's `wall_seconds` (its step loop, including the step-0 and last-step outputs: two VTP "
             "frames, the final checkpoint). The process wall time covers everything, start-up and input "
             "reading included.\n")
    L.append("## Ratios (medians of particle-steps/s)\n")
    L.append("| state | processes | slagdem / LIGGGHTS core (C/B) | slagdem / LIGGGHTS with body force (C/A) | "
             "LIGGGHTS core / with body force (B/A) | speed-up of C on K processes over 1 |")
    L.append("|---|---|---|---|---|---|")
    for name, np in groups:
        if all((name, np, k) in med for k in "ABC"):
            one = med.get((name, 1, "C"))
            L.append("| %s | %d | %.2f | %.2f | %.2f | %s |" % (name, np, med[(name, np, "C")] / med[(name, np, "B")],
                                                              med[(name, np, "C")] / med[(name, np, "A")],
                                                              med[(name, np, "B")] / med[(name, np, "A")],
                                                              "%.2f" % (med[(name, np, "C")] / one) if one else "-"))
    L.append("")

    # LIGGGHTS breakdown
    L.append("## LIGGGHTS's own time breakdown (% of its loop time, median over the runs)\n")
    L.append("| state | processes | program | Pair | Neigh | Comm | Output | Modify | Other |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for name, np in groups:
        for key in "AB":
            rs = of(name, np, key)
            if not rs:
                continue
            cells = []
            for part in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
                v = [r["breakdown"][part][1] for r in rs if part in r["breakdown"]]
                cells.append("%.1f" % statistics.median(v) if v else "-")
            L.append("| %s | %d | %s | %s |" % (name, np, key, " | ".join(cells)))
    L.append("\nLIGGGHTS 3.8's table has no `Modify` line (\"-\"): the fixes -- `nve/sphere`, the cylinder wall "
             "(`wall/gran`) and `addforce` (with the atom-style variables evaluated every step in A) -- are in "
             "`Other`.\n")

    # memory
    L.append("## Peak memory (peak RSS of the process, `/usr/bin/time -f %M`; one-process runs)\n")
    L.append("Bytes per particle = peak RSS / particles; this **includes each program's fixed overhead** "
             "(binary, libraries, start-up buffers). The marginal cost is the difference between the "
             "60,500-particle wall-layer runs and a small run of the 6,050-particle slice state (%d steps) "
             "divided by the 54,450 extra particles.\n" % args.small_steps)
    L.append("| state | program | peak RSS MB (median) | bytes / particle (incl. overhead) |")
    L.append("|---|---|---|---|")
    for name in want:
        for key, label in PROGRAMS:
            rs = of(name, 1, key)
            if rs:
                kb = statistics.median(r["rss_kb"] for r in rs)
                L.append("| %s | %s | %.1f | %.0f |" % (name, key, kb / 1024, kb * 1024 / rs[0]["n"]))
    if small and "wall-layer" in want:
        L.append("\n| program | small run peak RSS MB (6,050 particles) | wall-layer peak RSS MB (60,500) | "
                 "marginal bytes / particle |")
        L.append("|---|---|---|---|")
        for r in small:
            rs = of("wall-layer", 1, r["prog"])
            if rs:
                kb = statistics.median(x["rss_kb"] for x in rs)
                L.append("| %s | %.1f | %.1f | %.0f |" % (r["prog"], r["rss_kb"] / 1024, kb / 1024,
                                                          (kb - r["rss_kb"]) * 1024 / (rs[0]["n"] - r["n"])))
    L.append("")

    # same-work check and load
    L.append("## Same work? (kinetic energy after the last step, first run of each program)\n")
    L.append("| state | processes | program | atoms at end | KE_t J | KE_r J | slagdem contacts pp / wall |")
    L.append("|---|---|---|---|---|---|---|")
    for name, np in groups:
        for key, label in PROGRAMS:
            rs = of(name, np, key)
            if rs:
                r = rs[0]
                c = "%s / %s" % (r.get("pair_contacts"), r.get("wall_contacts")) if key == "C" else ""
                L.append("| %s | %d | %s | %s | %.6e | %.6e | %s |" % (name, np, key, r["atoms_end"], r["ke_t"],
                                                                      r["ke_r"], c))
    L.append("\nA and C should agree closely (same physics; slagdem runs the case's `history` tangential model, "
             "LIGGGHTS its own bookkeeping, which differs only for re-contacts before a list rebuild). "
             "B has no body force, so its energy differs by design.\n")
    L.append("## Machine load before each run\n")
    L.append("1-min load average (includes the previous run's own load) and the share of all cores busy "
             "during the 1 s just before the run (other processes).\n")
    L.append("| run | state | processes | load avg 1 min | cores busy just before |")
    L.append("|---|---|---|---|---|")
    for r in runs:
        L.append("| %s%d | %s | %d | %.2f | %.0f%% |" % (r["prog"], r["rep"], r["state"], r.get("np", 1),
                                                         r["load_before"][0], 100 * r["busy_before"]))
    busy = max(r["busy_before"] for r in runs) if runs else 0
    L.append("\nLargest share busy just before a run: %.0f%% of %s cores (one core = %.0f%%)."
             % (100 * busy, mach["nproc"], 100.0 / (mach["nproc"] or 1)))
    L.append("")
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    sys.exit(main())

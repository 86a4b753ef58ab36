#!/usr/bin/python3
"""slagdem on K processes against one: speed-up and load balance on the 60,500-particle states.

  /usr/bin/python3 tools/benchmark/mpi_benchmark.py [--steps 10000] [--reps 7] [--ranks 1,2]

Uses the states of benchmark.py (tools/benchmark/cache/: the full NSP-NSW case's insertion state
and its state at t/t* = 100, built by benchmark.py when missing) and the same slagdem case
(cases/body-force/nsp-nsw/full.yaml with the state as particle file, output only at the start and
the end). For each state it runs slagdem on each process count in turn (1, 2, 1, 2, ...), `--reps`
times: one process as `slagdem run`, K processes as `mpirun -np K slagdem run`. It reports

  - particle-steps per second from the loop time (summary.json's wall_seconds, the time loop with
    the outputs of the first and last step) and from the process wall time (start-up, the reading
    of the particle file and the distribution to the processes included),
  - the speed-up against one process (ratio of the median loop times),
  - the load balance per process: particles and ghosts at the end, max/mean of the particles, the
    seconds each process computed (loop time minus the time it spent exchanging and waiting) and
    max/mean of those, the share of the loop spent communicating,
  - the final kinetic energies (the runs must agree to round-off),
  - what the machine allows: for each K > 1, K one-process runs side by side (one per core, no
    communication); K x their throughput over one alone is the ceiling of any decomposition here
    (cores that share caches, memory bandwidth or a busy host slow each other down).

Writes tools/benchmark/mpi_results.md and mpi_results.json. Don't run anything else meanwhile: the
load average and how busy the cores were just before each run are recorded.
"""
import argparse
import datetime
import json
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import benchmark  # noqa: E402  (states, the slagdem case, machine and load helpers)


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=10000)
    p.add_argument("--reps", type=int, default=7)
    p.add_argument("--ranks", default="1,2", help="process counts, comma separated (1 = plain slagdem, no mpirun)")
    p.add_argument("--states", default="insertion,wall-layer")
    p.add_argument("--slagdem", default=os.path.join(ROOT, "build", "dem", "slagdem"))
    p.add_argument("--mpirun", default="mpirun --bind-to core",
                   help="launcher with its options (as root add --allow-run-as-root; default: %(default)s)")
    p.add_argument("--cache", default=os.path.join(HERE, "cache"))
    p.add_argument("--workdir", default=os.path.join(HERE, "work", "mpi"))
    p.add_argument("--results", default=os.path.join(HERE, "mpi_results.md"))
    p.add_argument("--no-independent", action="store_true",
                   help="skip the side-by-side one-process runs that measure what the machine allows")
    p.add_argument("--report-only", action="store_true", help="run nothing: rewrite the report from the .json beside it")
    return p.parse_args(argv)


def run_folder(args, state, wd):
    """wd with the benchmark case of `state` written into it and no output folder yet: (case, out)."""
    os.makedirs(wd, exist_ok=True)
    case = os.path.join(wd, "case.yaml")
    benchmark.write_slagdem_case(case, state, args.steps)
    out = os.path.join(wd, "out")
    if os.path.exists(out):
        shutil.rmtree(out)
    return case, out


def run_slagdem(args, state, np, wd):
    case, out = run_folder(args, state, wd)
    cmd = ([] if np == 1 else shlex.split(args.mpirun) + ["-np", str(np)]) + [args.slagdem_copy, "run", case, "--out",
                                                                               out, "--quiet"]
    with open(os.path.join(wd, "command.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    t0 = time.monotonic()
    with open(os.path.join(wd, "stderr.txt"), "w") as err:
        rc = subprocess.run(cmd, cwd=wd, stdout=subprocess.DEVNULL, stderr=err).returncode
    wall = time.monotonic() - t0
    if rc != 0:
        sys.exit("mpi_benchmark: slagdem failed (exit %d) in %s" % (rc, wd))
    s = json.load(open(os.path.join(out, "summary.json")))
    r = {"np": np, "loop": s["wall_seconds"], "wall": wall, "ke_t": s["final_kinetic_energy_translational"],
         "ke_r": s["final_kinetic_energy_rotational"], "pair_contacts": s["pair_contacts"],
         "wall_contacts": s["wall_contacts"], "builds": s["neighbor_builds"]}
    for k in ("particles_per_process", "ghosts_per_process", "compute_seconds_per_process",
              "communication_seconds_per_process", "imbalance_particles", "imbalance_compute_seconds", "migrations_this_segment"):
        if k in s:
            r[k] = s[k]
    return r


def run_independent(args, state, k, wd):
    """k one-process runs of the same work at once, each bound to its own core (taskset): how much
    the cores slow each other down (shared caches, memory bandwidth, the host) with no
    communication at all. k times their throughput over one run alone is the speed-up that a
    perfect decomposition could reach on this machine."""
    procs, outs = [], []
    for c in range(k):
        d = os.path.join(wd, "copy%d" % c)
        case, out = run_folder(args, state, d)
        cmd = ["taskset", "-c", str(c % os.cpu_count()), args.slagdem_copy, "run", case, "--out", out, "--quiet"]
        procs.append(subprocess.Popen(cmd, cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        outs.append(out)
    for pr in procs:
        if pr.wait() != 0:
            sys.exit("mpi_benchmark: an independent slagdem run failed (exit %d) in %s" % (pr.returncode, wd))
    loops = [json.load(open(os.path.join(o, "summary.json")))["wall_seconds"] for o in outs]
    return {"k": k, "loops": loops}


def med(v):
    return statistics.median(v)


def report(args, states, runs, mach, started, total, command, independent=()):
    ranks = sorted({r["np"] for r in runs})
    L = ["# slagdem on several processes: speed-up and load balance\n",
         "Written by `tools/benchmark/mpi_benchmark.py` (see its docstring and README.md in this folder).\n",
         "- command: `%s` (from the repository root)" % command,
         "- date: %s; total runtime %.0f s" % (started.strftime("%Y-%m-%d %H:%M %Z"), total),
         "- machine: %s cores (`nproc`), CPU `%s`, %s RAM, kernel %s" % (mach["nproc"], mach["cpu"], mach["mem"],
                                                                       mach["kernel"]),
         "- %d steps per run, %d runs per process count and state, alternating; K > 1: `%s -np K`"
         % (args.steps, args.reps, args.mpirun), ""]
    L.append("Speed-up of the loop three ways: the ratio of the median loop times, the median (and range) of the "
             "ratios of the runs next to each other (rep r of one process against rep r of K: the two ran seconds "
             "apart, under the same load, so this is the least sensitive to the host's drift), and best against best.\n")
    L.append("| state | processes | particle-steps/s (loop, median) | min | max | loop s (median) | speed-up (loop, "
             "medians) | speed-up (loop, paired runs: median, range) | speed-up (loop, best of each) | process wall s "
             "(median) | speed-up (process wall, medians) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in states:
        base = [r for r in runs if r["state"] == name and r["np"] == 1]
        for np in ranks:
            rs = [r for r in runs if r["state"] == name and r["np"] == np]
            n = states[name]["particles"]
            rates = [n * args.steps / r["loop"] for r in rs]
            sp = med([r["loop"] for r in base]) / med([r["loop"] for r in rs]) if base else float("nan")
            best = min(r["loop"] for r in base) / min(r["loop"] for r in rs) if base else float("nan")
            spw = med([r["wall"] for r in base]) / med([r["wall"] for r in rs]) if base else float("nan")
            one = {r["rep"]: r["loop"] for r in base}
            paired = [one[r["rep"]] / r["loop"] for r in rs if r["rep"] in one]
            pair_text = "%.2f (%.2f–%.2f)" % (med(paired), min(paired), max(paired)) if paired else "–"
            L.append("| %s | %d | %.3g | %.3g | %.3g | %.2f | %.2f | %s | %.2f | %.2f | %.2f |" % (
                name, np, med(rates), min(rates), max(rates), med([r["loop"] for r in rs]), sp, pair_text, best,
                med([r["wall"] for r in rs]), spw))
    L.append("")
    if independent:
        L.append("What the machine allows: K one-process runs of the same work at the same time, each bound to its "
                 "own core, no communication (`taskset`); ceiling = K x (median loop of one run alone) / (median loop "
                 "of the runs side by side), the speed-up of a perfect decomposition here. Efficiency = measured "
                 "speed-up / ceiling.\n")
        L.append("| state | K | loop s of each, side by side (median) | ceiling | measured speed-up on K processes "
                 "| efficiency |")
        L.append("|---|---|---|---|---|---|")
        for name in states:
            base = [r["loop"] for r in runs if r["state"] == name and r["np"] == 1]
            for k in sorted({x["k"] for x in independent}):
                side = [t for x in independent if x["state"] == name and x["k"] == k for t in x["loops"]]
                rs = [r["loop"] for r in runs if r["state"] == name and r["np"] == k]
                if not side or not base or not rs:
                    continue
                ceiling = k * med(base) / med(side)
                sp = med(base) / med(rs)
                L.append("| %s | %d | %.2f | %.2f | %.2f | %.0f %% |" % (name, k, med(side), ceiling, sp,
                                                                        100 * sp / ceiling))
        L.append("")
    L.append("Load balance (the run with the median loop time of each; compute = loop time minus the time spent "
             "exchanging and waiting):\n")
    L.append("| state | processes | particles per process | ghosts per process | max/mean particles | compute s per "
             "process | max/mean compute | communication share of the loop |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name in states:
        for np in ranks:
            if np == 1:
                continue
            rs = sorted([r for r in runs if r["state"] == name and r["np"] == np], key=lambda r: r["loop"])
            r = rs[len(rs) // 2]
            comm = r["communication_seconds_per_process"]
            L.append("| %s | %d | %s | %s | %.4f | %s | %.3f | %.0f–%.0f %% |" % (
                name, np, ", ".join(str(int(x)) for x in r["particles_per_process"]),
                ", ".join(str(int(x)) for x in r["ghosts_per_process"]), r["imbalance_particles"],
                ", ".join("%.2f" % x for x in r["compute_seconds_per_process"]), r["imbalance_compute_seconds"],
                100 * min(comm) / r["loop"], 100 * max(comm) / r["loop"]))
    L.append("")
    L.append("Same work: final kinetic energies (translational, rotational) and contacts of the first run of each:\n")
    L.append("| state | processes | KE_t [J] | KE_r [J] | pair contacts | wall contacts | neighbour builds |")
    L.append("|---|---|---|---|---|---|---|")
    for name in states:
        for np in ranks:
            r = [r for r in runs if r["state"] == name and r["np"] == np][0]
            L.append("| %s | %d | %.15g | %.15g | %d | %d | %d |" % (name, np, r["ke_t"], r["ke_r"], r["pair_contacts"],
                                                                    r["wall_contacts"], r["builds"]))
    L.append("")
    L.append("Load before each run (1-minute load average, share of both cores busy in the second before):\n")
    L.append("| state | processes | rep | load | busy |")
    L.append("|---|---|---|---|---|")
    for r in runs:
        L.append("| %s | %d | %d | %.2f | %.0f %% |" % (r["state"], r["np"], r["rep"], r["load_before"][0],
                                                      100 * r["busy_before"]))
    return "\n".join(L) + "\n"


def main(argv=None):
    args = parse_args(argv)
    if args.report_only:
        with open(os.path.splitext(args.results)[0] + ".json") as f:
            d = json.load(f)
        args.steps = d["steps"]
        args.reps = max(r["rep"] for r in d["runs"])
        args.mpirun = d.get("mpirun", args.mpirun)
        text = report(args, d["states"], d["runs"], d["machine"], datetime.datetime.fromisoformat(d["date"]),
                      d["total_seconds"], d["command"], d.get("independent", []))
        with open(args.results, "w") as f:
            f.write(text)
        print(text)
        return 0
    started = datetime.datetime.now().astimezone()
    t0 = time.monotonic()
    command = " ".join(["/usr/bin/python3", os.path.relpath(os.path.abspath(__file__), ROOT)] + sys.argv[1:])
    os.makedirs(args.workdir, exist_ok=True)
    args.slagdem_copy = os.path.join(args.workdir, "slagdem")
    shutil.copy2(args.slagdem, args.slagdem_copy)
    if os.geteuid() == 0 and "--allow-run-as-root" not in args.mpirun:
        os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    want = [s.strip() for s in args.states.split(",") if s.strip()]
    ranks = [int(k) for k in args.ranks.split(",")]
    states = benchmark.prepare_states(args.slagdem_copy, args.cache, want)
    states = {k: states[k] for k in want}
    mach = benchmark.machine()
    runs, independent = [], []
    for name in want:
        for rep in range(args.reps):
            for k in ranks:
                if k > 1 and not args.no_independent:
                    x = run_independent(args, states[name], k, os.path.join(args.workdir, name, "side-by-side%d-%d" % (k, rep + 1)))
                    x.update({"state": name, "rep": rep + 1})
                    independent.append(x)
                    print("  %-10s %d independent one-process runs side by side, rep %d: loops %s s"
                          % (name, k, rep + 1, ", ".join("%.2f" % t for t in x["loops"])), flush=True)
            for np in ranks:
                la, busy = benchmark.loadavg(), benchmark.cpu_busy()
                r = run_slagdem(args, states[name], np, os.path.join(args.workdir, name, "np%d-%d" % (np, rep + 1)))
                r.update({"state": name, "rep": rep + 1, "load_before": la, "busy_before": busy})
                runs.append(r)
                print("  %-10s np %d rep %d  load %.2f busy %3.0f%%  loop %6.2f s  wall %6.2f s  %.3g particle-steps/s"
                      % (name, np, rep + 1, la[0], 100 * busy, r["loop"], r["wall"],
                         states[name]["particles"] * args.steps / r["loop"]), flush=True)
    total = time.monotonic() - t0
    text = report(args, states, runs, mach, started, total, command, independent)
    with open(args.results, "w") as f:
        f.write(text)
    with open(os.path.splitext(args.results)[0] + ".json", "w") as f:
        json.dump({"command": command, "date": started.isoformat(), "machine": mach, "steps": args.steps,
                   "mpirun": args.mpirun, "states": states, "runs": runs, "independent": independent,
                   "total_seconds": total}, f, indent=1)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

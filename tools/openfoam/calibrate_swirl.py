#!/usr/bin/python3
"""The coupled cases' target swirl against the body force, on whole runs.

For each target mean azimuthal gas velocity <u_theta> and each regime, the coupled slice case
(tools/openfoam/make_coupled_cases.py --utheta U) runs to its end (0.09 s as committed, or
--end-time), and the first wall impacts of its particles over the whole run are set against those
of the regime's body-force slice run: the mean speed and its ratio to the body force's, the spread
(standard deviation, quantiles) and the angles.

  tools/openfoam/calibrate_swirl.py run --utheta 6 7 8 | --shipped [--regimes nsp-nsw ...] [--end-time T] [-j N]
  tools/openfoam/calibrate_swirl.py report [--body-force DIR] [--markdown FILE] [--csv FILE]

run     Points are OUT/u<U>/<regime>/ (default OUT: runs/calibration), N at a time (default 1; each
        point is one process); --shipped: each regime at the swirl its committed case has. With
        --until-plateau a point goes on after --end-time in chunks of --chunk-tstar t* (default 100)
        until `slagdem analyze`'s equilibrium detector finds a plateau that began at least
        --after-tstar t* (default 100) before the end, or to --max-tstar (default 3000): the fully
        developed coupled runs (t* is the coupled case's time.t_star, the body-force case's). Run it
        again to continue: a finished point is kept, a stopped one continues from its latest gas
        write time and the DEM checkpoint of that time, and a point that is not here but whose state
        was saved (STATE, default
        results/drag-vs-body-force/calibration/state/, e.g. on another machine) is restored first.
        After a point stops (Ctrl-C, TERM) or finishes, its state is saved to STATE/u<U>/<regime>/:
        the DEM run's case.resolved.yaml, summary.json, energy.csv.gz, wall_impacts.csv.gz (and,
        run to its end, final_state.csv.gz), the solver's coupling.csv.gz, its latest time folder
        and the DEM checkpoint of that time, each file gzipped (a finished point can so be
        continued to a later --end-time elsewhere too, or checked for its plateau).
report  From the points here or, where not here, their saved states: per regime and <u_theta>,
        the impacts of the whole run (number, first time, speed mean / std / quantiles, angle mean /
        std / quantiles), the mean speed over the body force's (within 10 %: yes / no), and the
        <u_theta> at which the mean speed would equal the body force's (linear between the two
        bracketing points; none if no two bracket it). The body force: DIR/<regime>-slice (default
        runs/body-force, the main job's runs), its wall_impacts.csv over its whole run, or up to
        --body-force-until T s (a run that went further than the shipped case's t/t* = 100 = 0.02 s).

The solver is $SLAGDEM_FOAM, else build/solver/slagdemFoam. Errors in the arguments exit with 2.
"""
import argparse
import concurrent.futures
import csv
import gzip
import json
import math
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import impact_distributions  # noqa: E402  (quantile, read)
import make_coupled_cases  # noqa: E402

REGIMES = make_coupled_cases.REGIMES
STATE = os.path.join(ROOT, "results", "drag-vs-body-force", "calibration", "state")
KEPT = ["case.resolved.yaml", "summary.json", "energy.csv", "wall_impacts.csv"]  # of dem/
# and of a point run to its end (not lean): its final state, which `slagdem analyze` (the plateau
# check of --until-plateau, the comparisons) reads where the run folder is restored from the state
KEPT_FINISHED = ["final_state.csv"]
TOLERANCE = 0.10

stopping = False


def fail(msg):
    print(f"calibrate_swirl: {msg}", file=sys.stderr)
    sys.exit(2)


def label(u):
    return f"u{u:g}"


def times(case):
    """The case's time folders (numbers), ascending."""
    out = []
    for name in os.listdir(case):
        try:
            t = float(name)
        except ValueError:
            continue
        if os.path.isdir(os.path.join(case, name)):
            out.append((t, name))
    return sorted(out)


def set_end_time(case, end, start):
    """endTime = end; the write interval the committed one, or the rest of the run where that is
    shorter (OpenFOAM counts write times from the start time): the end is then a write time. (A run
    already at its end keeps the committed interval.)"""
    v = make_coupled_cases.VARIANTS["slice"]
    wi = v["write_every"] * v["interval"] * make_coupled_cases.DEM_DT
    if end - start > 1e-12:
        wi = min(wi, end - start)
    path = os.path.join(case, "system", "controlDict")
    with open(path) as f:
        text = f.read()
    text = re.sub(r"^endTime\s+[^;]*;", f"endTime         {end:.12g};", text, count=1, flags=re.M)
    text = re.sub(r"^writeInterval\s+[^;]*;", f"writeInterval   {wi:.12g};", text, count=1, flags=re.M)
    with open(path, "w") as f:
        f.write(text)


def end_time(case):
    with open(os.path.join(case, "system", "controlDict")) as f:
        m = re.search(r"^endTime\s+([^;]*);", f.read(), flags=re.M)
    return float(m.group(1))


def same_time(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def shortened(case):
    """Whether SLAGDEM_MAX_STEPS is set and ended the point's DEM run early (README: Trying a command
    in seconds): such a point counts as finished only while the variable is set."""
    path = os.path.join(case, "dem", "summary.json")
    if not os.environ.get("SLAGDEM_MAX_STEPS") or not os.path.isfile(path):
        return False
    with open(path) as f:
        return "shortened_by_max_steps" in json.load(f)


def whole_run(case):
    """Finished, and not by SLAGDEM_MAX_STEPS (summary.json says shortened_by_max_steps)."""
    path = os.path.join(case, "dem", "summary.json")
    if not finished(case) or not os.path.isfile(path):
        return False
    with open(path) as f:
        return "shortened_by_max_steps" not in json.load(f)


def finished(case):
    t = times(case)
    return (os.path.isfile(os.path.join(case, "dem", "summary.json")) and bool(t)
            and (same_time(t[-1][0], end_time(case)) or shortened(case)))


def checkpoint_at(case, time_name):
    """The DEM checkpoint written at gas time time_name (the newest one at or before it)."""
    d = os.path.join(case, "dem", "checkpoints")
    if not os.path.isdir(d):
        return None
    dt = make_coupled_cases.DEM_DT
    step = round(float(time_name) / dt)
    best = None
    for name in sorted(os.listdir(d)):
        m = re.match(r"step-(\d+)\.ckpt$", name)
        if m and int(m.group(1)) <= step:
            best = name
    return best


def gz(src, dst):
    with open(src, "rb") as f, gzip.GzipFile(dst, "wb", mtime=0) as g:
        shutil.copyfileobj(f, g)


def gunzip(src, dst):
    with gzip.open(src, "rb") as f, open(dst, "wb") as g:
        shutil.copyfileobj(f, g)


def save_state(case, state, lean=False):
    """Saves what the report needs and what continues the point: its latest time folder and the DEM
    checkpoint of that time (lean: no checkpoint and no coupling.csv for a point run to its end, which
    is then kept but cannot be continued past it)."""
    tmp = state + ".new"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(os.path.join(tmp, "dem"))
    dem = os.path.join(case, "dem")
    done = whole_run(case)
    finished_lean = lean and done  # (kept as it is: no checkpoint, no coupling.csv)
    for name in KEPT + ([] if lean else KEPT_FINISHED if done else []):
        src = os.path.join(dem, name)
        if os.path.isfile(src):
            if name.endswith(".csv"):
                gz(src, os.path.join(tmp, "dem", name + ".gz"))
            else:
                shutil.copy2(src, os.path.join(tmp, "dem", name))
    if os.path.isfile(os.path.join(case, "coupling.csv")) and not finished_lean:
        gz(os.path.join(case, "coupling.csv"), os.path.join(tmp, "coupling.csv.gz"))
    with open(os.path.join(tmp, "status.json"), "w") as f:  # (what the report reads of a point not here)
        json.dump({"whole_run": done, "end_time": end_time(case), "latest_time": times(case)[-1][0]}, f)
        f.write("\n")
    t = [n for tt, n in times(case) if tt > 0]
    ck = checkpoint_at(case, t[-1]) if t else None
    # the latest time folder, and the checkpoint of that time (also for a finished point: it can be
    # continued to a later end), but for a lean one run to its end (restored without a checkpoint, its
    # time folder is kept all the same: it is what says the point is at its end)
    keep_time = bool(t) and (ck is not None or finished_lean)
    if keep_time:
        src = os.path.join(case, t[-1])
        for root, _dirs, files in os.walk(src):
            dst = os.path.join(tmp, t[-1], os.path.relpath(root, src))
            os.makedirs(dst, exist_ok=True)
            for name in files:
                gz(os.path.join(root, name), os.path.join(dst, name + ".gz"))
    if keep_time and ck is not None and not finished_lean:
        os.makedirs(os.path.join(tmp, "dem", "checkpoints"))
        gz(os.path.join(dem, "checkpoints", ck), os.path.join(tmp, "dem", "checkpoints", ck + ".gz"))
    shutil.rmtree(state, ignore_errors=True)
    os.makedirs(os.path.dirname(state), exist_ok=True)
    os.replace(tmp, state)


def continuable(state, end):
    """A saved state serves a run to END: it has a DEM checkpoint to go on from, or it is at END (a
    point saved lean, without its checkpoint, is kept only as it is)."""
    if os.path.isdir(os.path.join(state, "dem", "checkpoints")):
        return True
    try:
        with open(os.path.join(state, "status.json")) as f:
            st = json.load(f)
    except (OSError, ValueError):
        return False
    return bool(st.get("whole_run")) and same_time(float(st.get("latest_time", -1)), end)


def restore_state(state, case):
    """Copies a saved point into a freshly generated case folder."""
    for root, _dirs, files in os.walk(state):
        rel = os.path.relpath(root, state)
        os.makedirs(os.path.join(case, rel), exist_ok=True)
        for name in files:
            src = os.path.join(root, name)
            if name.endswith(".gz"):
                gunzip(src, os.path.join(case, rel, name[:-3]))
            else:
                shutil.copy2(src, os.path.join(case, rel, name))


def solver():
    s = os.environ.get("SLAGDEM_FOAM") or os.path.join(ROOT, "build", "solver", "slagdemFoam")
    if not (os.path.isfile(s) and os.access(s, os.X_OK)):
        fail(f"no slagdemFoam at {s} (build it with tools/build.sh, or set SLAGDEM_FOAM)")
    return os.path.abspath(s)  # (the solver runs in the case folder)


def run_point(u, regime, args):
    case_root = os.path.join(args.out, label(u))
    case = os.path.join(case_root, regime, "slice")

    def make():
        rc = subprocess.run([sys.executable, os.path.join(HERE, "make_coupled_cases.py"), "--out", case_root,
                             "--regimes", regime, "--variants", "slice", "--utheta", f"{u:g}"],
                            stdout=subprocess.DEVNULL).returncode
        return None if rc == 0 else "make_coupled_cases.py failed"
    return run_case(f"{label(u)} {regime}", case, os.path.join(args.state, label(u), regime), make, args)


def run_case(tag, case, state, make, args, prog="calibrate_swirl"):
    """Runs one point (its case folder CASE, written by make() -> None or an error) to args.end_time, or
    with args.until_plateau on to its plateau; restores it from STATE when its folder is not here, saves
    its state there after it stops or finishes. Returns None or an error."""
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("FOAM_ETC", env["WM_PROJECT_DIR"] + "/etc")
    if not os.path.isdir(case):
        err = make()
        if err:
            return f"{tag}: {err}"
        if os.path.isdir(state) and continuable(state, args.end_time):
            restore_state(state, case)
            print(f"{prog}: {tag}: restored from {state}", flush=True)
        elif os.path.isdir(state):
            print(f"{prog}: {tag}: its saved state ({state}) ended at its own end and kept no checkpoint: "
                  f"run again from the start to t = {args.end_time:g} s", flush=True)
    end = args.end_time
    if args.until_plateau:  # (a point extended earlier goes on from where it got)
        end = max(end, times(case)[-1][0])
    while True:
        latest = times(case)[-1][0]
        if not (same_time(latest, end) and same_time(end_time(case), end)):  # (kept as it ran)
            set_end_time(case, end, latest)
        kept = finished(case)
        if kept:
            save_state(case, state, getattr(args, "lean", False))
        else:
            with open(os.path.join(case, "log.blockMesh"), "w") as log:
                if subprocess.run(["blockMesh"], cwd=case, stdout=log, stderr=subprocess.STDOUT, env=env).returncode != 0:
                    return f"{tag}: blockMesh failed (see {case}/log.blockMesh)"
            start = times(case)[-1][1]
            print(f"{prog}: {tag}: from t = {start} s to {end:g} s "
                  f"(log: {case}/log.slagdemFoam)", flush=True)
            with open(os.path.join(case, "log.slagdemFoam"), "a") as log:
                p = subprocess.Popen([args.solver], cwd=case, stdout=log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True)
                procs.append(p)
                rc = p.wait()
            save_state(case, state, getattr(args, "lean", False))
            if stopping:
                return f"{tag}: stopped at t = {times(case)[-1][1]} s; its state is saved in {state}"
            if rc != 0 or not finished(case):
                return f"{tag}: slagdemFoam failed (exit {rc}; see {case}/log.slagdemFoam)"
        if shortened(case):
            print(f"{prog}: {tag}: ended at t = {times(case)[-1][1]} s by SLAGDEM_MAX_STEPS "
                  f"(counted as finished while it is set)", flush=True)
            return None
        if not args.until_plateau:
            print(f"{prog}: {tag}: finished at t = {end:g} s"
                  + (", kept" if kept else f"; state saved in {state}"), flush=True)
            return None
        verdict, next_end = plateau_verdict(case, args)
        print(f"{prog}: {tag}: at t = {end:g} s: {verdict}", flush=True)
        if next_end is None:
            return None
        end = next_end


def plateau_verdict(case, args):
    """(what the equilibrium detector says of the DEM run, the next end time in s or None when done):
    done when a plateau began at least --after-tstar t* before the end, or the end reached --max-tstar."""
    dem = os.path.join(case, "dem")
    p = subprocess.run([args.slagdem, "analyze", dem, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    if p.returncode != 0:
        raise SystemExit(f"calibrate_swirl: slagdem analyze {dem} failed:\n{p.stdout[-2000:]}")
    with open(os.path.join(dem, "analysis", "analysis.json")) as f:
        a = json.load(f)
    t_star = a["run"]["t_star"]
    if not t_star:
        raise SystemExit(f"calibrate_swirl: {dem} has no t* (its case has no time.t_star): no plateau can be found")
    t_end = times(case)[-1][0] / t_star
    eq = a["equilibrium"]
    if eq.get("reached") and t_end >= eq["t_eq_over_tstar"] + args.after_tstar - 1e-9:
        return (f"a plateau from t/t* = {eq['t_eq_over_tstar']:.4g} (K/K_max = {eq['mean_over_max']:.4g}), "
                f"and {t_end - eq['t_eq_over_tstar']:.4g} t* after its start: done", None)
    if t_end >= args.max_tstar - 1e-9:
        return f"no plateau followed by {args.after_tstar:g} t* by t/t* = {t_end:.4g} (--max-tstar): done", None
    gas_dt = make_coupled_cases.VARIANTS["slice"]["interval"] * make_coupled_cases.DEM_DT
    want = min(t_end + args.chunk_tstar, args.max_tstar) * t_star
    if eq.get("reached"):  # at least to the plateau's start + after
        want = max(want, (eq["t_eq_over_tstar"] + args.after_tstar) * t_star)
    nxt = math.ceil(want / gas_dt - 1e-9) * gas_dt
    state = (f"a plateau from t/t* = {eq['t_eq_over_tstar']:.4g}" if eq.get("reached")
             else f"no plateau ({eq.get('reason', '')})")
    return f"t/t* = {t_end:.4g}, {state}: on to t = {nxt:.6g} s", nxt


procs = []


def stop_on_signals():
    """On Ctrl-C or TERM: no new point starts and the running solvers are sent TERM (they write their
    state and stop; run_case then saves it)."""
    def stop(signum, _frame):
        global stopping
        stopping = True
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)

    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)


def cmd_run(args):
    args.solver = solver()
    if args.until_plateau:
        args.slagdem = os.path.abspath(os.environ.get("SLAGDEM") or os.path.join(ROOT, "build", "dem", "slagdem"))
        if not os.access(args.slagdem, os.X_OK):
            fail(f"no slagdem at {args.slagdem} (build it with tools/build.sh, or set SLAGDEM)")
        for name in ("after_tstar", "chunk_tstar", "max_tstar"):
            if not getattr(args, name) > 0:
                fail(f"--{name.replace('_', '-')} must be > 0, got {getattr(args, name):g}")
    if args.end_time <= 0:
        fail(f"--end-time must be > 0 s, got {args.end_time:g}")
    for u in args.utheta or []:
        if not u > 0:
            fail(f"--utheta values must be > 0 m/s, got {u:g}")

    stop_on_signals()
    if args.shipped:
        points = [(make_coupled_cases.UTHETA[r], r) for r in args.regimes]
    else:
        points = [(u, r) for u in args.utheta for r in args.regimes]
    errors = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        futures = [ex.submit(lambda ur: None if stopping else run_point(ur[0], ur[1], args), pt) for pt in points]
        for f in futures:
            e = f.result()
            if e:
                errors.append(e)
    for e in errors:
        print(f"calibrate_swirl: {e}", file=sys.stderr)
    return 1 if errors else 0


def read_csv_any(*paths):
    """The rows (dicts) of the first of PATHS that exists as itself or gzipped (PATH.gz); None if none."""
    for p in paths:
        for path in (p, p + ".gz"):
            if os.path.isfile(path):
                opener = gzip.open if path.endswith(".gz") else open
                with opener(path, "rt") as f:
                    return list(csv.DictReader(f))
    return None


def impacts_of(case, state):
    """(times, speeds, angles) of the point's first wall impacts, from its run or its saved state."""
    for top in (case, state):
        rows = read_csv_any(os.path.join(top, "dem", "wall_impacts.csv"))
        if rows is None:
            continue
        if top == case:
            done = os.path.isfile(os.path.join(case, "system", "controlDict")) and whole_run(case)
        else:
            try:
                with open(os.path.join(state, "status.json")) as f:
                    done = bool(json.load(f).get("whole_run"))
            except OSError:
                done = False
        return ([float(r["time"]) for r in rows], [float(r["speed"]) for r in rows],
                [float(r["angle_deg"]) for r in rows], done)
    return None


def summary(t, speed, angle):
    q = impact_distributions.quantile
    return {
        "impacts": len(speed),
        "first_impact_s": min(t) if t else float("nan"),
        "speed_mean": statistics.fmean(speed) if speed else float("nan"),
        "speed_std": statistics.pstdev(speed) if len(speed) > 1 else float("nan"),
        "speed_q": [q(speed, x) for x in (0.1, 0.25, 0.5, 0.75, 0.9)],
        "angle_mean": statistics.fmean(angle) if angle else float("nan"),
        "angle_std": statistics.pstdev(angle) if len(angle) > 1 else float("nan"),
        "angle_q": [q(angle, x) for x in (0.1, 0.25, 0.5, 0.75, 0.9)],
    }


def matching_utheta(points, target):
    """<u_theta> at which the mean speed equals target, linear between the bracketing points."""
    pts = sorted((u, s["speed_mean"]) for u, s in points)
    for (u0, v0), (u1, v1) in zip(pts, pts[1:]):
        if (v0 - target) * (v1 - target) <= 0 and v1 != v0:
            return u0 + (target - v0) * (u1 - u0) / (v1 - v0)
    return None


def cmd_report(args):
    rows = []
    lines = ["# Swirl calibration on whole runs", "",
             "Mean speed of the particles' first wall impacts over the whole coupled run against the body-force "
             "slice run of the same regime (its whole run), per target mean azimuthal gas velocity ⟨u_θ⟩. "
             f"Within {TOLERANCE:.0%}: |mean / body force − 1| ≤ {TOLERANCE:g}. Regenerate: "
             "`/usr/bin/python3 tools/openfoam/calibrate_swirl.py report`.", ""]
    fmt = lambda v: f"{v:.3g}"  # noqa: E731
    for regime in args.regimes:
        bf_dir = os.path.join(args.body_force, f"{regime}-slice")
        if not os.path.isfile(os.path.join(bf_dir, "wall_impacts.csv")):
            lines += [f"## {regime.upper()}", "", f"No body-force run at {bf_dir} (run tools/main_job.sh).", ""]
            continue
        bt, bs, ba = impact_distributions.read(bf_dir, args.body_force_until)
        bf = summary(bt, bs, ba)
        pts = []
        table = []
        for u in sorted(args.utheta):
            got = impacts_of(os.path.join(args.out, label(u), regime, "slice"), os.path.join(args.state, label(u), regime))
            if got is None:
                table.append(f"| {u:g} | not run | | | | | | |")
                continue
            t, s, a, done = got
            sm = summary(t, s, a)
            ratio = sm["speed_mean"] / bf["speed_mean"]
            within = abs(ratio - 1.0) <= TOLERANCE
            if done:
                pts.append((u, sm))
            table.append(
                f"| {u:g} | {'whole run' if done else 'not a whole run yet'} | "
                f"{sm['impacts']} | {fmt(sm['first_impact_s'] * 1e3)} | {fmt(sm['speed_mean'])} / {fmt(sm['speed_std'])} | "
                f"{' / '.join(fmt(x) for x in sm['speed_q'])} | {fmt(ratio)} ({'yes' if within and done else 'no'}) | "
                f"{fmt(sm['angle_mean'])} / {fmt(sm['angle_std'])}; {' / '.join(fmt(x) for x in sm['angle_q'])} |")
            rows.append({"regime": regime, "utheta": u, "finished": int(done), "impacts": sm["impacts"],
                         "first_impact_s": sm["first_impact_s"], "speed_mean": sm["speed_mean"],
                         "speed_std": sm["speed_std"], "body_force_speed_mean": bf["speed_mean"], "ratio": ratio,
                         "within": int(within and done), "angle_mean": sm["angle_mean"], "angle_std": sm["angle_std"]})
        match = matching_utheta(pts, bf["speed_mean"])
        lines += [f"## {regime.upper()}", "",
                  f"Body force ({os.path.relpath(bf_dir, ROOT) if bf_dir.startswith(ROOT + os.sep) else bf_dir}, "
                  f"first impacts up to t = {fmt(max(bt)) if bt else '–'} s): "
                  f"{bf['impacts']} impacts, speed mean / std "
                  f"{fmt(bf['speed_mean'])} / {fmt(bf['speed_std'])} m/s (quantiles 10/25/50/75/90 %: "
                  f"{' / '.join(fmt(x) for x in bf['speed_q'])}), angle mean / std {fmt(bf['angle_mean'])} / "
                  f"{fmt(bf['angle_std'])}°.", "",
                  "| ⟨u_θ⟩ [m/s] | run | impacts | first [ms] | speed mean / std [m/s] | speed quantiles 10/25/50/75/90 % "
                  "| mean / body force (within) | angle mean / std; quantiles [deg] |",
                  "|---:|---|---:|---:|---|---|---|---|"] + table + [
                  "", "⟨u_θ⟩ that matches the body force's mean speed (linear between the bracketing whole runs): "
                  + (f"**{match:.3g} m/s**" if match is not None else "none (no two whole runs bracket it)"), ""]
    write_report("\n".join(lines) + "\n", rows, args.markdown, args.csv)
    return 0


def write_report(text, rows, markdown, csv_path):
    """A report's Markdown to MARKDOWN (or standard output) and its rows (dicts) to CSV_PATH, if given."""
    if markdown:
        os.makedirs(os.path.dirname(os.path.abspath(markdown)), exist_ok=True)
        with open(markdown, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    if csv_path:
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["regime"])
            w.writeheader()
            w.writerows(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    for name in ("run", "report"):
        s = sub.add_parser(name)
        s.add_argument("--utheta", type=float, nargs="+", default=None, help="target <u_theta> values [m/s]")
        s.add_argument("--regimes", nargs="+", default=REGIMES, choices=REGIMES)
        s.add_argument("--out", default=os.path.join(ROOT, "runs", "calibration"))
        s.add_argument("--state", default=STATE)
        if name == "run":
            s.add_argument("--end-time", type=float, default=make_coupled_cases.VARIANTS["slice"]["intervals"]
                           * make_coupled_cases.VARIANTS["slice"]["interval"] * make_coupled_cases.DEM_DT)
            s.add_argument("-j", "--jobs", type=int, default=1)
            s.add_argument("--shipped", action="store_true",
                           help="instead of --utheta: each regime at its shipped swirl (make_coupled_cases.UTHETA)")
            s.add_argument("--until-plateau", action="store_true",
                           help="after --end-time, go on in chunks until the equilibrium detector finds a plateau "
                                "followed by --after-tstar t*, or --max-tstar")
            s.add_argument("--after-tstar", type=float, default=100.0)
            s.add_argument("--chunk-tstar", type=float, default=100.0)
            s.add_argument("--max-tstar", type=float, default=3000.0)
        else:
            s.add_argument("--body-force", default=os.path.join(ROOT, "runs", "body-force"))
            s.add_argument("--body-force-until", type=float, default=None,
                           help="the body force's impacts up to this time [s] only (e.g. 0.02, the shipped case's "
                                "end, for runs that went further)")
            s.add_argument("--markdown", default=None)
            s.add_argument("--csv", default=None)
    args = ap.parse_args(argv)
    if args.command == "run" and args.shipped and args.utheta is not None:
        fail("give --utheta U [U ...] or --shipped, not both")
    if args.utheta is None and args.command == "run" and not args.shipped:
        fail("give --utheta U [U ...] (or --shipped)")
    if args.utheta is None and args.command == "report":  # the points found here or saved
        found = set()
        for d in (args.out, args.state):
            if os.path.isdir(d):
                for name in os.listdir(d):
                    m = re.match(r"u([0-9.eE+-]+)$", name)
                    if m:
                        found.add(float(m.group(1)))
        if not found:
            fail("give --utheta U [U ...] (no points found)")
        args.utheta = sorted(found)
    if args.command == "run":
        if args.jobs < 1:
            fail(f"-j must be >= 1, got {args.jobs}")
        return cmd_run(args)
    return cmd_report(args)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Time-step / rolling-model study of the SP-SW regime (sticky particles on a sticky wall).

The reference study ran SP-SW at dt = 1e-10 s "to preserve the correct energy transfers" and the
other regimes at 1e-8 s. This script measures whether that matters, in one command:

  /usr/bin/python3 tools/studies/dt_rolling_study.py [--work /tmp/dt_rolling_study]

1. Approach: runs cases/body-force/sp-sw/slice.yaml unchanged (dt = 1e-8 s, rolling cdt) to
   t/t* = 39.5, just before the first wall impacts, and cuts its final_state.csv to the leading
   front: the particles whose centre is at a radial distance > --cut-radius (default 0.019 m =
   r', the body-force cut-off) from the axis. The others are far from the wall and from the front.
2. Impacts: continues the cut state with the same case (particles from the cut file, via --set)
   for --window t* (default 3; rounded up to whole energy intervals and set as time.steps, so
   every run ends at the same simulated time) at dt = 1e-10, 1e-9, 1e-8 s with models.rolling = cdt, epsd2,
   cdt_noreverse (sequentially, one core), energy rows every --sample-tstep seconds of simulated
   time (energy_every = k * 1e-8/dt, so every run has rows at the same simulated times).
   Then, to test whether 1e-10 s is itself converged, cdt and cdt_noreverse (--finer-models) at
   dt = 1e-11 s over the first --finer-window t* (default 1: all first impacts of the front).
3. Writes tools/studies/dt_rolling_results.md (tables and a conclusion computed from the
   measured numbers) and tools/studies/dt_rolling.png (translational and rotational KE, log y).

Runs go to --work (never into the repository). --reuse keeps run folders that already hold a
summary.json and were made by the same command (for re-analysis); without it every run is made afresh (--force).
Only /usr/bin/python3 (numpy, matplotlib) and build/dem/slagdem ($SLAGDEM if set) are used; the binary is copied
into --work at the start and every run uses that copy (a rebuild meanwhile cannot mix builds).
"""
import argparse
import csv
import datetime
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SLAGDEM = os.environ.get("SLAGDEM", os.path.join(REPO, "build", "dem", "slagdem"))  # the binary ($SLAGDEM)
CASE = os.path.join(REPO, "cases", "body-force", "sp-sw", "slice.yaml")

DTS = (1e-10, 1e-9, 1e-8)          # s; the first is the reference of each model
MODELS = ("cdt", "epsd2", "cdt_noreverse")
REF_DT = 1e-10
STUDY_REF = ("cdt", 1e-10)         # the reference study's SP-SW setup (LIGGGHTS cdt at 1e-10 s)
APPROACH_TSTAR = 39.5
NO_OUTPUT = ["output.frame_every_tstar=0", "output.checkpoint_every_tstar=0"]
ENERGIES = (("tr", "kinetic_energy_translational", "translational"),
            ("rot", "kinetic_energy_rotational", "rotational"),
            ("tot", "kinetic_energy", "total"))


def log(msg):
    print(f"[{datetime.datetime.now():%H:%M:%S}] {msg}", flush=True)


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def snapshot_binary(work, reuse):
    """Copy build/dem/slagdem into the work folder and run every simulation with that copy, so
    that a rebuild by someone else during the study cannot mix two builds. Waits (up to 10 min)
    while the binary is missing or not runnable (a rebuild in progress). With --reuse an existing
    snapshot is kept, so reused and new runs share one build. Returns (path, info dict)."""
    snap = os.path.join(work, "slagdem.snapshot")
    info_path = snap + ".json"
    if reuse and os.path.exists(snap) and os.path.exists(info_path):
        with open(info_path) as f:
            return snap, json.load(f)
    for attempt in range(11):
        try:
            m0 = os.path.getmtime(SLAGDEM)
            if time.time() - m0 > 20:          # not being written right now
                shutil.copy2(SLAGDEM, snap + ".tmp")
                if os.path.getmtime(SLAGDEM) == m0:
                    ver = subprocess.run([snap + ".tmp", "--version"], capture_output=True, text=True,
                                         timeout=60)
                    if ver.returncode == 0:
                        os.replace(snap + ".tmp", snap)
                        break
        except (OSError, subprocess.SubprocessError):
            pass
        if attempt == 10:
            raise SystemExit(f"error: {SLAGDEM} is not available")
        log(f"{SLAGDEM} missing, being written or not runnable; waiting 60 s ({attempt + 1}/10)")
        time.sleep(60)
    info = {"source": SLAGDEM, "source_mtime": datetime.datetime.fromtimestamp(m0).isoformat(timespec="seconds"),
            "sha256": sha256(snap), "version": ver.stdout.strip()}
    try:   # read-only: HEAD and whether dem/ has local edits (no index refresh, no locks)
        info["head"] = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                                      text=True, timeout=30).stdout.strip()
        st = subprocess.run(["git", "--no-optional-locks", "-C", REPO, "status", "--porcelain", "--", "dem"],
                            capture_output=True, text=True, timeout=60).stdout
        info["dem_local_changes"] = len([ln for ln in st.splitlines() if ln.strip()])
    except (OSError, subprocess.SubprocessError):
        pass
    with open(info_path, "w") as f:
        json.dump(info, f, indent=1)
    return snap, info


def run_slagdem(binary, out, sets, reuse, logs):
    """Run `binary run CASE --out out --set ...`; returns summary.json as a dict with the CPU
    seconds of the child (user + system, cpu_seconds) added. With reuse, a folder made by the
    same command (same binary snapshot, same settings) is kept."""
    summ_path = os.path.join(out, "summary.json")
    meta_path = os.path.join(out, "study_meta.json")
    cmd = [binary, "run", CASE, "--out", out, "--force", "--quiet"]
    for kv in sets:
        cmd += ["--set", kv]
    if reuse and os.path.exists(summ_path) and os.path.exists(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)
        if meta.get("command") == cmd:
            with open(summ_path) as f:
                s = json.load(f)
            s.update(meta)
            log(f"reuse {out}")
            return s
    log_path = os.path.join(logs, os.path.basename(out) + ".log")
    t0 = time.time()
    with open(log_path, "w") as lf:
        proc = subprocess.Popen(cmd, stdout=lf, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(proc.pid, 0)
    rc = os.waitstatus_to_exitcode(status)
    elapsed = time.time() - t0
    with open(log_path) as lf:
        text = lf.read().strip()
    if rc != 0:
        sys.stderr.write(text + "\n")
        raise SystemExit(f"error: slagdem failed (exit {rc}): {' '.join(cmd)}")
    with open(summ_path) as f:
        s = json.load(f)
    meta = {"cpu_seconds": ru.ru_utime + ru.ru_stime, "elapsed_seconds": elapsed, "command": cmd,
            "output": text}
    with open(meta_path, "w") as f:
        json.dump(meta, f, indent=1)
    s.update(meta)
    log(f"done {os.path.basename(out)}: {s['steps']} steps, wall {s['wall_seconds']:.1f} s, "
        f"cpu {meta['cpu_seconds']:.1f} s, {s['particle_steps_per_second']:.3g} particle-steps/s, "
        f"wall impacts {s.get('wall_impacts')}")
    if text:
        log(f"  slagdem said: {text[:500]}")
    return s


def read_energy(run_dir):
    with open(os.path.join(run_dir, "energy.csv"), newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    head = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    cols = {h: data[:, j] for j, h in enumerate(head)}
    for name, col in cols.items():
        if not np.all(np.isfinite(col)):
            raise SystemExit(f"error: {run_dir}/energy.csv: non-finite values in {name}")
    return cols


def cut_state(src, dst, cut_radius):
    """Keep the rows of final_state.csv whose centre is at rho > cut_radius (text copied
    verbatim, full precision). Returns the number kept and a few facts about the cut."""
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    ix, iy, ivx, ivy, irad = (head.index(k) for k in ("x", "y", "vx", "vy", "radius"))
    keep, rho_all = [], []
    for r in body:
        rho = math.hypot(float(r[ix]), float(r[iy]))
        rho_all.append(rho)
        if rho > cut_radius:
            keep.append(r)
    with open(dst, "w", newline="") as f:
        csv.writer(f).writerows([head] + keep)
    rho_k = np.array([math.hypot(float(r[ix]), float(r[iy])) for r in keep])
    vr = np.array([(float(r[ix]) * float(r[ivx]) + float(r[iy]) * float(r[ivy])) /
                   math.hypot(float(r[ix]), float(r[iy])) for r in keep])
    rad = np.array([float(r[irad]) for r in keep])
    return {"total": len(body), "kept": len(keep), "rho_max_all": max(rho_all),
            "rho_min_kept": float(rho_k.min()), "rho_max_kept": float(rho_k.max()),
            "vr_mean": float(vr.mean()), "vr_min": float(vr.min()), "vr_max": float(vr.max()),
            "gap_min": float((0.02 - rho_k - rad).min()), "gap_max": float((0.02 - rho_k - rad).max())}


def label_dt(dt):
    return f"1e{int(round(math.log10(dt)))}"


def fmt_e(x):
    return f"{x:.4g}" if x != 0 else "0"


def fmt_pct(x):
    if x is None or not np.isfinite(x):
        return "–"
    return f"{100 * x:.3g} %"


def compare(e, ref, k0, floor_frac):
    """Two measures of how far energy history e is from ref (same sample times):
    rel: max over samples of |e - ref| / ref, on the samples where ref > floor_frac * max(ref)
         (rotational energy is exactly 0 before the first impacts; the floor avoids 0/0);
    k0:  max over all samples of |e - ref| / k0, k0 = the total kinetic energy at the cut
         (the energy available for transfer), i.e. the error in the energy budget.
    Each as (value, sample index of the maximum); (nan, None) if ref is all zero."""
    out = {}
    if ref.max() > 0:
        m = ref > floor_frac * ref.max()
        r = np.where(m, np.abs(e - ref) / np.where(m, ref, 1.0), 0.0)
        i = int(np.argmax(r))
        out["rel"] = (float(r[i]), i)
    else:
        out["rel"] = (float("nan"), None)
    b = np.abs(e - ref) / k0
    i = int(np.argmax(b))
    out["k0"] = (float(b[i]), i)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="/tmp/dt_rolling_study", help="run folder root (outside the repo)")
    ap.add_argument("--cut-radius", type=float, default=0.019,
                    help="keep particles with centre at rho > this [m] (default 0.019 = r')")
    ap.add_argument("--window", type=float, default=3.0, help="simulated time of the impact runs [t*]")
    ap.add_argument("--sample-tstep", type=float, default=1e-6,
                    help="simulated time between energy rows [s] (a multiple of 1e-8)")
    ap.add_argument("--floor", type=float, default=1e-3,
                    help="relative differences are taken where the reference > floor * its max")
    ap.add_argument("--tol", type=float, default=0.05,
                    help="criterion 1: every max relative difference <= tol (stated in the .md)")
    ap.add_argument("--tol-k0", type=float, default=0.01,
                    help="criterion 2: every max |dE| / K0 <= tol-k0 (stated in the .md)")
    ap.add_argument("--finer-models", default="cdt,cdt_noreverse",
                    help="rolling models also run at dt = 1e-11 s over the first --finer-window t*, to test "
                         "whether 1e-10 s is converged (comma-separated; '' skips it)")
    ap.add_argument("--finer-window", type=float, default=1.0, help="simulated time of the 1e-11 s runs [t*]")
    ap.add_argument("--reuse", action="store_true", help="keep run folders that have a summary.json")
    ap.add_argument("--results", default=os.path.join(HERE, "dt_rolling_results.md"))
    ap.add_argument("--plot", default=os.path.join(HERE, "dt_rolling.png"))
    args = ap.parse_args(argv)

    t_start = time.time()
    os.makedirs(args.work, exist_ok=True)
    logs = os.path.join(args.work, "logs")
    os.makedirs(logs, exist_ok=True)
    binary, binfo = snapshot_binary(args.work, args.reuse)
    version = binfo["version"]
    log(f"{version}: snapshot of {SLAGDEM} (built {binfo['source_mtime']}, sha256 {binfo['sha256'][:12]}) "
        f"in {binary}; work folder {args.work}")

    # 1. approach run: the slice case unchanged, to t/t* = 39.5
    app_dir = os.path.join(args.work, "approach")
    app = run_slagdem(binary, app_dir, [f"time.end_tstar={APPROACH_TSTAR}", "output.energy_every=10000"] + NO_OUTPUT,
                      args.reuse, logs)
    tstar = app["t_star"]
    cut_path = os.path.join(args.work, "front.csv")
    cut = cut_state(os.path.join(app_dir, "final_state.csv"), cut_path, args.cut_radius)
    n = cut["kept"]
    log(f"cut: {n} of {cut['total']} particles at rho > {args.cut_radius} m "
        f"(wall gaps {cut['gap_min'] * 1e3:.3f}-{cut['gap_max'] * 1e3:.3f} mm, v_r {cut['vr_mean']:.2f} m/s)")

    # 2. impact runs
    k = int(round(args.sample_tstep / 1e-8))
    if abs(k * 1e-8 - args.sample_tstep) > 1e-15 or k < 1:
        raise SystemExit("error: --sample-tstep must be a multiple of 1e-8 s")
    # the window as a whole number of energy intervals, so every run ends at the same simulated time
    n8 = k * int(math.ceil(args.window * tstar / 1e-8 / k))
    base = [f"particles.count={n}", "particles.insertion.type=file",
            f"particles.insertion.path={cut_path}"] + NO_OUTPUT
    runs = {}
    order = [(m, dt) for dt in sorted(DTS, reverse=True) for m in MODELS]  # cheap ones first
    for m, dt in order:
        every = k * int(round(1e-8 / dt))
        d = os.path.join(args.work, f"{m}_dt{label_dt(dt)}")
        s = run_slagdem(binary, d, base + [f"time.dt={dt:g}", f"time.steps={n8 * int(round(1e-8 / dt))}",
                                   f"models.rolling={m}", f"output.energy_every={every}"],
                        args.reuse, logs)
        if s["particles"] != n or s["models"]["rolling"] != m or abs(s["dt"] - dt) > 1e-6 * dt:
            raise SystemExit(f"error: {d}: the run does not have {n} particles / rolling {m} / dt {dt}")
        runs[(m, dt)] = {"dir": d, "summary": s, "energy": read_energy(d)}
    finer = {}
    FINE_DT = 1e-11
    nf8 = k * int(math.ceil(args.finer_window * tstar / 1e-8 / k))
    if nf8 > n8:
        raise SystemExit("error: --finer-window must not exceed --window")
    for m in [x for x in args.finer_models.split(",") if x.strip()]:
        m = m.strip()
        if m not in MODELS:
            raise SystemExit(f"error: --finer-models: {m} is not one of {', '.join(MODELS)}")
        d = os.path.join(args.work, f"{m}_dt1e-11")
        s = run_slagdem(binary, d, base + [f"time.dt={FINE_DT:g}", f"time.steps={nf8 * 1000}",
                                           f"models.rolling={m}", f"output.energy_every={k * 1000}"],
                        args.reuse, logs)
        finer[m] = {"dir": d, "summary": s, "energy": read_energy(d)}
    total_seconds = time.time() - t_start
    every_run = [app] + [r["summary"] for r in runs.values()] + [r["summary"] for r in finer.values()]
    runs_seconds = sum(x.get("elapsed_seconds", x["wall_seconds"]) for x in every_run)
    runs_cpu = sum(x.get("cpu_seconds", x["wall_seconds"]) for x in every_run)

    # same simulated times in every run
    t_ref = runs[(MODELS[0], REF_DT)]["energy"]["time"]
    for key, r in runs.items():
        t = r["energy"]["time"]
        if len(t) != len(t_ref) or np.max(np.abs(t - t_ref)) > 1e-12:
            raise SystemExit(f"error: {r['dir']}: energy rows are not at the reference run's times")
    tt = t_ref / tstar  # t/t* of the impact runs (0 at the cut)
    nf = nf8 // k + 1   # energy rows of the finer-check window
    for m, r in finer.items():
        t = r["energy"]["time"]
        if len(t) != nf or np.max(np.abs(t - t_ref[:nf])) > 1e-12:
            raise SystemExit(f"error: {r['dir']}: energy rows are not at the reference run's times")

    # 3a. numbers
    k0 = runs[STUDY_REF]["energy"]["kinetic_energy"][0]   # total KE at the cut, the same in every run
    probe_offsets = [0.0, 0.5, 1.0, 2.0, 3.0, args.window]
    probe_idx = sorted({int(np.argmin(np.abs(tt - p))) for p in probe_offsets if p <= args.window + 1e-9})

    def cmp_runs(a, b):
        ea, eb = runs[a]["energy"], runs[b]["energy"]
        return {e: compare(ea[col], eb[col], k0, args.floor) for e, col, _ in ENERGIES}

    conv = {(m, dt): cmp_runs((m, dt), (m, REF_DT)) for m in MODELS for dt in DTS}      # vs own 1e-10
    vs_study = {(m, dt): cmp_runs((m, dt), STUDY_REF) for m in MODELS for dt in DTS}    # vs cdt 1e-10
    pairs = [("cdt", "cdt_noreverse"), ("epsd2", "cdt_noreverse"), ("epsd2", "cdt")]
    model_diff = {(a, b, dt): cmp_runs((a, dt), (b, dt)) for dt in DTS for a, b in pairs}

    fine_cmp = {}   # (m, dt) -> measures vs the 1e-11 s run of m, over the first nf rows
    for m, r in finer.items():
        for dt in DTS:
            fine_cmp[(m, dt)] = {e: compare(runs[(m, dt)]["energy"][col][:nf], r["energy"][col], k0, args.floor)
                                 for e, col, _ in ENERGIES}

    vs_fine_cdt = {}   # every run (first nf rows) against cdt at 1e-11 s, the converged study setup
    if "cdt" in finer:
        ref_e = finer["cdt"]["energy"]
        for m in MODELS:
            for dt in DTS:
                vs_fine_cdt[(m, dt)] = {e: compare(runs[(m, dt)]["energy"][col][:nf], ref_e[col], k0, args.floor)
                                        for e, col, _ in ENERGIES}
        for m in finer:
            if m != "cdt":
                vs_fine_cdt[(m, 1e-11)] = {e: compare(finer[m]["energy"][col], ref_e[col], k0, args.floor)
                                           for e, col, _ in ENERGIES}

    def cost(m, dt):
        if dt == 1e-11:
            s = finer[m]["summary"]
            return s.get("cpu_seconds", s["wall_seconds"])
        s = runs[(m, dt)]["summary"]
        return s.get("cpu_seconds", s["wall_seconds"])

    def worst(d, measure):
        vals = [d[e][measure][0] for e, _, _ in ENERGIES]
        return max(v if np.isfinite(v) else float("inf") for v in vals)

    def passes(d):
        """(criterion 1: all rel <= tol, 2: all budget <= tol_k0, 1b: rel of translational and total <= tol)"""
        trtot = max(d[e]["rel"][0] if np.isfinite(d[e]["rel"][0]) else float("inf") for e in ("tr", "tot"))
        return worst(d, "rel") <= args.tol, worst(d, "k0") <= args.tol_k0, trtot <= args.tol

    # 3b. plot
    colours = {"cdt": "tab:red", "epsd2": "tab:blue", "cdt_noreverse": "tab:green"}
    styles = {1e-10: "-", 1e-9: "--", 1e-8: ":"}
    widths = {1e-10: 2.4, 1e-9: 1.6, 1e-8: 1.4}
    fig, axes = plt.subplots(1, 2, figsize=(13, 6.2), sharex=True)
    for ax, (e, col, name) in zip(axes, ENERGIES[:2]):
        for (m, dt), r in sorted(runs.items(), key=lambda kv: (kv[0][0], -kv[0][1])):
            y = r["energy"][col]
            ok = y > 0
            ax.plot(APPROACH_TSTAR + tt[ok], y[ok], styles[dt], color=colours[m], lw=widths[dt],
                    label=f"{m}, Δt = {dt:g} s")
        for m, r in finer.items():
            y = r["energy"][col]
            ok = y > 0
            ax.plot(APPROACH_TSTAR + tt[:nf][ok], y[ok], "-.", color="black" if m == "cdt" else "tab:olive",
                    lw=1.3, label=f"{m}, Δt = 1e-11 s (to t/t* = {APPROACH_TSTAR + tt[nf - 1]:.2f})")
        ax.set_yscale("log")
        ax.set_xlabel("t / t*")
        ax.set_ylabel(f"{name} kinetic energy [J]")
        ax.set_title(f"{name} KE, SP–SW front ({n} particles)")
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle("SP–SW slice, leading front continued from t/t* = 39.5 (Δt = 1e-8 s approach): "
                 "time step and rolling model", fontsize=11)
    fig.tight_layout(rect=(0, 0.13, 1, 1))
    fig.savefig(args.plot, dpi=120)
    plt.close(fig)

    # 3c. markdown
    L = []
    w = L.append

    def tcol(i):
        return f"{APPROACH_TSTAR + tt[i]:.2f}"

    def rd(d, measure):
        v, i = d[measure]
        return fmt_pct(v) + (f" ({tcol(i)})" if i is not None else "")

    def three(d, measure):
        return " | ".join(rd(d[e], measure) for e, _, _ in ENERGIES)

    w("# SP–SW: time step and rolling model")
    w("")
    w(f"Made by `/usr/bin/python3 tools/studies/dt_rolling_study.py` (see README.md here) on "
      f"{datetime.datetime.now():%Y-%m-%d %H:%M}, `{version}`, runs in `{args.work}`. Runtime: "
      f"{runs_seconds / 60:.1f} min of simulation ({runs_cpu / 60:.1f} min CPU), all runs one after the other on "
      f"one core" + (f"; this invocation reused those runs (`--reuse`) and took {total_seconds / 60:.1f} min"
                           if abs(total_seconds - runs_seconds) > 60 else "")
      + ". Every number below is measured; "
      f"nothing is fitted.")
    w("")
    dem_note = ("" if binfo.get("dem_local_changes", 0) == 0 else
                f", with {binfo['dem_local_changes']} locally modified or new file(s) under dem/ at the time")
    w(f"All runs used one copy of `{os.path.relpath(binfo['source'], REPO)}` taken at the start (built {binfo['source_mtime']}, "
      f"sha256 `{binfo['sha256'][:16]}…`; repository HEAD {binfo.get('head', '?')}{dem_note}).")
    w("")
    w("## Setup")
    w("")
    a = app
    w(f"- **Approach**: `cases/body-force/sp-sw/slice.yaml` as it is (6,050 particles, Δt = 1e-8 s, rolling `cdt`) "
      f"to t/t* = {a['t_over_tstar']:.3f}: {a['steps']} steps, {a.get('cpu_seconds', float('nan')):.0f} s CPU "
      f"({a['wall_seconds']:.0f} s wall, {a['particle_steps_per_second']:.3g} particle-steps/s); wall impacts so far "
      f"{a['wall_impacts']}, pair impacts {a['pair_impacts']}. t* = {tstar:.6g} s.")
    w(f"- **Cut**: the {n} of {cut['total']} particles whose centre is at ρ > {args.cut_radius:g} m (r′, the "
      f"body-force cut-off): ρ = {cut['rho_min_kept'] * 1e3:.3f}–{cut['rho_max_kept'] * 1e3:.3f} mm, gap to the wall "
      f"{cut['gap_min'] * 1e3:.3f}–{cut['gap_max'] * 1e3:.3f} mm, radial speed {cut['vr_min']:.2f}–{cut['vr_max']:.2f} m/s, "
      f"no spin. The other {cut['total'] - n} particles (ρ ≤ {args.cut_radius * 1e3:g} mm) are left out; they would "
      f"reach the wall later and hit this front there, which this study does not model.")
    w(f"- **Impact runs**: the same case file with `--set particles.insertion.type=file particles.insertion.path="
      f"front.csv particles.count={n} time.dt=Δt time.steps=…` — {n8 * 1e-8:.6g} s = {n8 * 1e-8 / tstar:.4g} t* "
      f"of simulated time in every run — and `models.rolling` = cdt, epsd2, cdt_noreverse, each at Δt = 1e-10, "
      f"1e-9, 1e-8 s. SP–SW coefficients from the case: ε = 0.1 and μ = 5e3 on both pairs, μ_r = 5e3 particle–wall, "
      f"particle–particle rolling off, sjkr cohesion c = 1e5 N/m². Energy rows every {args.sample_tstep:g} s of "
      f"simulated time in every run (energy_every = {k} × 1e-8/Δt). Times are t/t* of the whole history "
      f"(39.5 + impact-run time / t*). K₀ = {k0:.5g} J is the total kinetic energy at the cut (all translational).")
    w(f"- **Differences** of a run from a reference run, two measures, each the maximum over all energy rows of "
      f"the window (the t/t* of the maximum in brackets): *rel* = |E − E_ref| / E_ref, on the rows where "
      f"E_ref > {args.floor:g} × max E_ref (rotational KE is exactly 0 before the first impact); *budget* = "
      f"|E − E_ref| / K₀, the error as a share of the energy available for transfer.")
    w(f"- **Cost**: CPU seconds (user + system) of the slagdem process, measured by this script — the machine was "
      f"shared, so slagdem's wall_seconds and particle-steps/s (also given) can be inflated by other work; the cost "
      f"ratio is CPU seconds over those of the Δt = 1e-8 s run of the same model.")
    w("")

    for e, col, name in ENERGIES:
        w(f"## {name.capitalize()} kinetic energy [J] at t/t*")
        w("")
        w("| rolling | Δt [s] | " + " | ".join(tcol(i) for i in probe_idx) + " |")
        w("|---|---|" + "---|" * len(probe_idx))
        for m in MODELS:
            for dt in DTS:
                y = runs[(m, dt)]["energy"][col]
                w(f"| {m} | {dt:g} | " + " | ".join(fmt_e(y[i]) for i in probe_idx) + " |")
        w("")

    w("## Time-step convergence (each model against its own Δt = 1e-10 s run) and cost")
    w("")
    w("| rolling | Δt [s] | rel tr | rel rot | rel total | budget tr | budget rot | budget total | wall impacts "
      "| pair impacts | CPU s | wall s | particle-steps/s | cost ratio to 1e-8 s | K_end / K_end(1e-10) |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for m in MODELS:
        for dt in DTS:
            s = runs[(m, dt)]["summary"]
            c = conv[(m, dt)]
            diffs = ("(ref) | | | | | " if dt == REF_DT else f"{three(c, 'rel')} | {three(c, 'k0')} ")
            w(f"| {m} | {dt:g} | {diffs}| {s['wall_impacts']} | {s['pair_impacts']} | {cost(m, dt):.1f} "
              f"| {s['wall_seconds']:.1f} | {s['particle_steps_per_second']:.3g} | {cost(m, dt) / cost(m, 1e-8):.1f} "
              f"| {runs[(m, dt)]['energy']['kinetic_energy'][-1] / runs[(m, REF_DT)]['energy']['kinetic_energy'][-1]:.3g} |")
    w("")
    w("## Every run against the reference study's setup (cdt at Δt = 1e-10 s)")
    w("")
    w("| rolling | Δt [s] | rel tr | rel rot | rel total | budget tr | budget rot | budget total | CPU s "
      "| K_end / K_end(cdt, 1e-10) |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for m in MODELS:
        for dt in DTS:
            c = vs_study[(m, dt)]
            diffs = ("(ref) | | | | | " if (m, dt) == STUDY_REF else f"{three(c, 'rel')} | {three(c, 'k0')} ")
            w(f"| {m} | {dt:g} | {diffs}| {cost(m, dt):.1f} "
              f"| {runs[(m, dt)]['energy']['kinetic_energy'][-1] / runs[STUDY_REF]['energy']['kinetic_energy'][-1]:.3g} |")
    w("")
    w("## Between rolling models at the same Δt (A against B)")
    w("")
    w("| Δt [s] | A vs B | rel tr | rel rot | rel total | budget tr | budget rot | budget total "
      "| K_A / K_B at the end |")
    w("|---|---|---|---|---|---|---|---|---|")
    for dt in DTS:
        for a_, b_ in pairs:
            c = model_diff[(a_, b_, dt)]
            end = runs[(a_, dt)]["energy"]["kinetic_energy"][-1] / runs[(b_, dt)]["energy"]["kinetic_energy"][-1]
            w(f"| {dt:g} | {a_} vs {b_} | {three(c, 'rel')} | {three(c, 'k0')} | {end:.4g} |")
    w("")
    if finer:
        tf = f"{APPROACH_TSTAR:.1f}–{tcol(nf - 1)}"
        w(f"## Is Δt = 1e-10 s converged? Δt = 1e-11 s over t/t* = {tf}")
        w("")
        w(f"{', '.join('`' + m + '`' for m in finer)} also run at Δt = 1e-11 s over the first "
          f"{nf8 * 1e-8 / tstar:.3g} t* of the window (wall impacts in it: "
          + ", ".join(f"{r['summary']['wall_impacts']} ({m})" for m, r in finer.items())
          + f", for {n} particles); every Δt of the model against this run over t/t* = {tf}.")
        w("")
        pi = sorted({int(np.argmin(np.abs(tt[:nf] - p))) for p in (0.5, 0.75, tt[nf - 1])})
        w("| rolling | Δt [s] | " + " | ".join(f"K_total at {tcol(i)}" for i in pi)
          + " | rel tr | rel rot | rel total | budget tr | budget rot | budget total | CPU s |")
        w("|---|---|" + "---|" * len(pi) + "---|---|---|---|---|---|---|")
        for m, r in finer.items():
            y = r["energy"]["kinetic_energy"]
            w(f"| {m} | 1e-11 | " + " | ".join(fmt_e(y[i]) for i in pi) + " | (ref) | | | | | "
              f"| {cost(m, 1e-11):.1f} |")
            for dt in DTS:
                y = runs[(m, dt)]["energy"]["kinetic_energy"]
                c = fine_cmp[(m, dt)]
                w(f"| {m} | {dt:g} | " + " | ".join(fmt_e(y[i]) for i in pi)
                  + f" | {three(c, 'rel')} | {three(c, 'k0')} | {cost(m, dt) * nf8 / n8:.1f}* |")
        w("")
        w("\\* CPU seconds of the full-window run scaled to this shorter window.")
        w("")
        if vs_fine_cdt:
            w(f"Every run against `cdt` at Δt = 1e-11 s (the study's model, at the finest Δt) over t/t* = {tf}:")
            w("")
            w("| rolling | Δt [s] | rel tr | rel rot | rel total | budget tr | budget rot | budget total "
              f"| K_total({tcol(nf - 1)}) / cdt 1e-11 | CPU s (full window) |")
            w("|---|---|---|---|---|---|---|---|---|---|")
            kref = finer["cdt"]["energy"]["kinetic_energy"][nf - 1]
            for (m, dt), c in sorted(vs_fine_cdt.items(), key=lambda kv: (MODELS.index(kv[0][0]), kv[0][1])):
                y = (finer[m] if dt == 1e-11 else runs[(m, dt)])["energy"]["kinetic_energy"][nf - 1]
                w(f"| {m} | {dt:g} | {three(c, 'rel')} | {three(c, 'k0')} | {y / kref:.3g} "
                  f"| {cost(m, dt):.1f}{' (1 t*)' if dt == 1e-11 else ''} |")
            w("")
    w("![translational and rotational kinetic energy against t/t*](dt_rolling.png)")
    w("")

    # conclusion: generated from the numbers above with the two stated criteria
    yn = {True: "yes", False: "no"}
    kend = {key: r["energy"]["kinetic_energy"][-1] for key, r in runs.items()}
    w("## Conclusion")
    w("")
    w(f"Criteria (options of this script; the study gives none): (1) strict — every *rel* difference "
      f"(translational, rotational and total) ≤ {100 * args.tol:g} % at every energy row; (2) energy budget — every "
      f"*budget* difference ≤ {100 * args.tol_k0:g} % of K₀; (1b) as (1) for translational and total KE only (the "
      f"rotational KE stays below a few tenths of a per cent of K₀ and its relative differences are large in every "
      f"comparison). The front loses "
      f"{100 * (1 - kend[STUDY_REF] / k0):.1f} % of K₀ in its wall impacts (cdt, 1e-10 s); what the time step changes "
      f"is mostly the small remainder, the kinetic energy the particles keep after impact (K_end).")
    w("")
    # 1. the time-step effect per model
    parts = []
    for m in MODELS:
        parts.append(f"`{m}`: K_end at 1e-8 / 1e-9 s is {kend[(m, 1e-8)] / kend[(m, REF_DT)]:.3g}× / "
                     f"{kend[(m, 1e-9)] / kend[(m, REF_DT)]:.3g}× that at 1e-10 s; largest budget difference from "
                     f"1e-10 s {fmt_pct(worst(conv[(m, 1e-8)], 'k0'))} (1e-8 s), {fmt_pct(worst(conv[(m, 1e-9)], 'k0'))} "
                     f"(1e-9 s); criterion 1 met at 1e-9/1e-8 s: {yn[passes(conv[(m, 1e-9)])[0]]}/"
                     f"{yn[passes(conv[(m, 1e-8)])[0]]}, criterion 2: {yn[passes(conv[(m, 1e-9)])[1]]}/"
                     f"{yn[passes(conv[(m, 1e-8)])[1]]}.")
    w("**Time step, each model against its own 1e-10 s run (3 t*).** " + " ".join(parts))
    w("")
    # 2. is 1e-10 converged?
    if finer:
        parts = []
        for m in finer:
            c = fine_cmp[(m, 1e-10)]
            k10 = runs[(m, 1e-10)]["energy"]["kinetic_energy"][nf - 1]
            k11 = finer[m]["energy"]["kinetic_energy"][nf - 1]
            parts.append(f"`{m}` at 1e-10 s differs from 1e-11 s by at most {rd(c['tot'], 'rel')} in total KE "
                         f"(translational {rd(c['tr'], 'rel')}, rotational {rd(c['rot'], 'rel')}; budget "
                         f"{fmt_pct(worst(c, 'k0'))} of K₀); K at t/t* = {tcol(nf - 1)} is {k10 / k11:.3g}× the 1e-11 s "
                         f"value; criterion 1: {yn[passes(c)[0]]}, 1b: {yn[passes(c)[2]]}, "
                         f"criterion 2: {yn[passes(c)[1]]}.")
        if "cdt" in finer and "cdt_noreverse" in finer:
            c = vs_fine_cdt[("cdt_noreverse", 1e-11)]
            parts.append(f"At 1e-11 s `cdt` and `cdt_noreverse` agree within {rd(c['tot'], 'rel')} in total KE and "
                         f"{rd(c['tr'], 'rel')} in translational KE (rotational {rd(c['rot'], 'rel')}).")
        w(f"**Is 1e-10 s converged? (1e-11 s over t/t* = {APPROACH_TSTAR:.1f}–{tcol(nf - 1)}.)** " + " ".join(parts))
        w("")
    # 3. the cheapest run that reproduces the reference(s)
    refs = [("the study's setup, `cdt` at 1e-10 s, over the 3 t* window", vs_study, STUDY_REF)]
    if vs_fine_cdt:
        refs.append((f"`cdt` at 1e-11 s over t/t* = {APPROACH_TSTAR:.1f}–{tcol(nf - 1)}", vs_fine_cdt, ("cdt", 1e-11)))
    for title, table, refkey in refs:
        parts = []
        for crit, cname in ((0, "criterion 1"), (2, "criterion 1b"), (1, "criterion 2")):
            ok = sorted((cost(m, dt), m, dt) for (m, dt), c in table.items() if (m, dt) != refkey and passes(c)[crit])
            if ok:
                parts.append(f"by {cname} " + ", ".join(f"`{m}` at {dt:g} s ({c:.1f} CPU s{' for 1 t*' if dt == 1e-11 else ''})"
                                                        for c, m, dt in ok)
                             + f" — cheapest `{ok[0][1]}` at {ok[0][2]:g} s")
            else:
                parts.append(f"by {cname} no run")
        w(f"**Runs that reproduce {title}** (cheapest first): " + "; ".join(parts) + ".")
        w("")
    # in short: the headline numbers, phrased from the measured values and the criteria
    if vs_fine_cdt and "cdt_noreverse" in finer:
        kf = finer["cdt"]["energy"]["kinetic_energy"][nf - 1]

        def kx(m, dt):
            return (finer[m] if dt == 1e-11 else runs[(m, dt)])["energy"]["kinetic_energy"][nf - 1] / kf

        agree11 = passes(vs_fine_cdt[("cdt_noreverse", 1e-11)])[2]
        txt = (f"**In short.** The time step matters for `cdt`: at 1e-8 s the front keeps {kx('cdt', 1e-8):.3g}× the "
               f"kinetic energy after its impacts (t/t* = {tcol(nf - 1)}) that `cdt` keeps at 1e-11 s, at 1e-9 s "
               f"{kx('cdt', 1e-9):.3g}×, and even at the study's 1e-10 s {kx('cdt', 1e-10):.3g}×. ")
        if agree11:
            txt += (f"At 1e-11 s `cdt` and `cdt_noreverse` give the same translational and total KE within "
                    f"{100 * args.tol:g} %, so `cdt`'s excess at larger Δt is a time-step effect, and "
                    f"`cdt_noreverse` approaches the same limit with a much smaller error "
                    f"({kx('cdt_noreverse', 1e-8):.3g}× at 1e-8 s, {kx('cdt_noreverse', 1e-9):.3g}× at 1e-9 s, "
                    f"{kx('cdt_noreverse', 1e-10):.3g}× at 1e-10 s). ")
        else:
            txt += "At 1e-11 s `cdt` and `cdt_noreverse` still differ by more than the criterion. "
        ok2 = sorted((cost(m, dt), m, dt) for (m, dt), c in vs_fine_cdt.items() if passes(c)[1])
        ok1b = sorted((cost(m, dt), m, dt) for (m, dt), c in vs_fine_cdt.items() if passes(c)[2])
        if ok2:
            c0, m0, dt0 = ok2[0]
            txt += (f"For the energy budget (criterion 2) the cheapest run that reproduces the converged transfers is "
                    f"`{m0}` at Δt = {dt0:g} s ({fmt_pct(worst(vs_fine_cdt[(m0, dt0)], 'k0'))} of K₀ at most, "
                    f"{cost(*STUDY_REF) / c0:.0f}× cheaper than the study's `cdt` at 1e-10 s, which itself is off by "
                    f"{fmt_pct(worst(vs_fine_cdt[STUDY_REF], 'k0'))}). ")
        else:
            txt += "No run reproduces the converged energy budget within criterion 2. "
        if ok1b:
            c0, m0, dt0 = ok1b[0]
            txt += (f"To get the kinetic energy left after impact within {100 * args.tol:g} % (criterion 1b) the "
                    f"cheapest run is `{m0}` at Δt = {dt0:g} s ({c0:.1f} CPU s"
                    + (f" for {nf8 * 1e-8 / tstar:.3g} t*" if dt0 == 1e-11 else " for the 3 t* window") + ").")
        else:
            txt += f"No run reproduces the post-impact kinetic energy within {100 * args.tol:g} % (criterion 1b)."
        w(txt)
        w("")
    w(f"Costs: a 1e-10 s run is {cost('cdt', 1e-10) / cost('cdt', 1e-8):.0f}× (cdt), "
      f"{cost('cdt_noreverse', 1e-10) / cost('cdt_noreverse', 1e-8):.0f}× (cdt_noreverse) the CPU time of the 1e-8 s run; "
      f"a 1e-9 s run {cost('cdt', 1e-9) / cost('cdt', 1e-8):.0f}×.")
    w("")
    with open(args.results, "w") as f:
        f.write("\n".join(L))
    log(f"wrote {args.results} and {args.plot}; total {total_seconds / 60:.1f} min")


if __name__ == "__main__":
    main()

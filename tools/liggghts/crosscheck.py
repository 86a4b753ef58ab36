#!/usr/bin/python3
"""Cross-check slagdem against LIGGGHTS 3.8 on one body-force regime.

Both programs start from the same state (make_state.py: particles near the cylinder wall, moving
toward it, spinning), use the study's coefficients for the chosen regime (the study's Section 3) and
run the same steps; the translational and rotational kinetic energies printed every --thermo
steps are compared step by step.

  /usr/bin/python3 crosscheck.py --regime nsp-nsw --slagdem build/dem/slagdem \
      --steps 10000 --thermo 10 --workdir /tmp/xc-nsp-nsw [--tol 1e-6]

Exit status: 0 if both energies agree within --tol (relative) at every compared step,
1 if not (or if a run failed), 77 if LIGGGHTS is not installed (CTest: skipped).
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DECK = os.path.join(HERE, "in.slagdem-crosscheck")
MAKE_STATE = os.path.join(HERE, "make_state.py")

# the study's Section 3: (restitution, friction, rolling friction) per pair; pp rolling friction off
REGIMES = {
    "nsp-nsw": {"pp": (0.9, 0.3, 0.0), "pw": (0.9, 0.3, 0.3)},
    "nsp-sw":  {"pp": (0.9, 0.3, 0.0), "pw": (0.1, 5.0e3, 5.0e3)},
    "sp-nsw":  {"pp": (0.1, 5.0e3, 0.0), "pw": (0.9, 0.3, 0.3)},
    "sp-sw":   {"pp": (0.1, 5.0e3, 0.0), "pw": (0.1, 5.0e3, 5.0e3)},
}

# Default windows (dt = 1e-8, the default state), chosen so that the round-off floor stays far below
# 1e-6.  Floor = LIGGGHTS against itself started from velocities and spins scaled by 1+1e-15
# (--self-check 1e-15), largest relative KE difference over the window:
#   nsp-nsw 10000 steps: 5e-14     sp-nsw 10000: 6e-11     sp-sw 1300: 2e-11
#   nsp-sw  2990: 3e-11, but 2e-6 by step 3530: the sticky wall's cdt torque (mu_r = 5e3) overshoots
#           every step, and each time a spin passes near zero its direction -- and the torque's --
#           is set by round-off.  (slagdem against LIGGGHTS meets such an event at step ~2420.)
#   sp-sw   LIGGGHTS itself blows up at about step 1400 (wall cdt with mu_r = 5e3 at dt = 1e-8; the
#           study used dt = 1e-10 for SP-SW), so its window ends before.
DEFAULT_STEPS = {"nsp-nsw": 10000, "sp-nsw": 10000, "nsp-sw": 2000, "sp-sw": 1200}

RADIUS = 1.0e-4
DENSITY = 1100.0
YOUNG = 3.0e9
POISSON = 0.37
COHESION = 1.0e5
CYL_RADIUS = 0.02
HEIGHT = 0.001
OMEGA = 200.0            # body force: omega^2 = 40000
TANGENTIAL_RATIO = 2.29
CUTOFF = 0.019
SKIN = 5.0e-5


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--regime", required=True, choices=sorted(REGIMES))
    p.add_argument("--slagdem", help="path to the slagdem binary (omit with --liggghts-only)")
    p.add_argument("--steps", type=int, default=None,
                   help="steps to run (default per regime: %s)" % ", ".join("%s %d" % kv for kv in sorted(DEFAULT_STEPS.items())))
    p.add_argument("--thermo", type=int, default=10, help="compare every THERMO steps (default 10)")
    p.add_argument("--workdir", required=True, help="folder for state, decks, logs and outputs")
    p.add_argument("--tol", type=float, default=1e-6, help="relative tolerance (default 1e-6)")
    p.add_argument("--dt", type=float, default=1.0e-8, help="time step [s] (default 1e-8)")
    p.add_argument("--n", type=int, default=2000, help="particles in the test state (default 2000)")
    p.add_argument("--seed", type=int, default=12345, help="seed of the test state (default 12345)")
    p.add_argument("--rho-min", type=float, default=0.0185, help="inner radius of the annulus of centres")
    p.add_argument("--rho-max", type=float, default=0.01989, help="outer radius of the annulus of centres")
    p.add_argument("--near-wall-fraction", type=float, default=0.5,
                   help="fraction of particles put in the outer near-wall band first (default 0.5)")
    p.add_argument("--near-wall-width", type=float, default=6.0e-5, help="width of that band [m] (default 6e-5)")
    p.add_argument("--rolling", choices=("cdt", "epsd2"), default="cdt",
                   help="rolling-friction model of the wall contact (default cdt)")
    p.add_argument("--tangential", choices=("history_liggghts", "history"), default="history_liggghts",
                   help="slagdem's tangential model: history_liggghts keeps a separated pair's shear until the "
                        "next list rebuild as LIGGGHTS 3.8 does (default); history starts every contact from zero")
    p.add_argument("--rebuild-every-step", action="store_true",
                   help="LIGGGHTS rebuilds its neighbour list every step (diagnosis: then a pair that separates "
                        "and touches again starts from zero shear, as in slagdem)")
    p.add_argument("--no-body-force", action="store_true", help="switch the swirl body force off in both codes")
    p.add_argument("--liggghts", default=shutil.which("liggghts") or "/usr/bin/liggghts", help="LIGGGHTS binary")
    p.add_argument("--no-count", action="store_true", help="do not dump LIGGGHTS contacts for collision counts")
    p.add_argument("--liggghts-only", action="store_true", help="only run LIGGGHTS (timing, collision counts)")
    p.add_argument("--self-check", type=float, default=None, metavar="EPS",
                   help="instead of slagdem, compare LIGGGHTS with LIGGGHTS started from the state with every "
                        "velocity and spin scaled by (1+EPS): how fast round-off-sized differences grow in this regime")
    p.add_argument("--show", type=int, default=0, help="also print the first SHOW compared rows")
    return p.parse_args(argv)


# ----------------------------------------------------------------------------------------- inputs

def yaml_num(v):
    return repr(float(v))


def write_case(path, args, coeff, csv_name):
    pp, pw = coeff["pp"], coeff["pw"]
    bf = ("{type: none}" if args.no_body_force else
          "{type: swirl, omega: %s, tangential_ratio: %s, cutoff_radius: %s}"
          % (yaml_num(OMEGA), yaml_num(TANGENTIAL_RATIO), yaml_num(CUTOFF)))
    text = """# written by tools/liggghts/crosscheck.py: the LIGGGHTS cross-check, regime {regime}
name: liggghts-crosscheck-{regime}
domain: {{cylinder_radius: {rc}, z_min: 0.0, z_max: {h}, z_boundary: periodic}}
materials:
  particle: {{density: {rho}, youngs_modulus: {y}, poisson_ratio: {nu}}}
  wall:     {{density: {rho}, youngs_modulus: {y}, poisson_ratio: {nu}}}
interactions:
  - {{pair: particle-particle, restitution: {epp}, friction: {mupp}, rolling_friction: {murpp}, cohesion_energy_density: {coh}}}
  - {{pair: particle-wall,     restitution: {epw}, friction: {mupw}, rolling_friction: {murpw}, cohesion_energy_density: {coh}}}
models: {{normal: hertz, tangential: {tangential}, rolling: {rolling}, cohesion: sjkr}}
particles:
  radius: {r}
  material: particle
  insertion: {{type: file, path: {csv}}}
body_force: {bf}
time: {{dt: {dt}, steps: {steps}}}
output: {{energy_every: {thermo}, frame_every_tstar: 0, checkpoint_every_tstar: 0}}
neighbor: {{skin: {skin}}}
""".format(regime=args.regime, rc=yaml_num(CYL_RADIUS), h=yaml_num(HEIGHT), rho=yaml_num(DENSITY),
           y=yaml_num(YOUNG), nu=yaml_num(POISSON), epp=yaml_num(pp[0]), mupp=yaml_num(pp[1]),
           murpp=yaml_num(pp[2]), epw=yaml_num(pw[0]), mupw=yaml_num(pw[1]), murpw=yaml_num(pw[2]),
           coh=yaml_num(COHESION), tangential=args.tangential, rolling=args.rolling, r=yaml_num(RADIUS), csv=csv_name, bf=bf,
           dt=yaml_num(args.dt), steps=args.steps, thermo=args.thermo, skin=yaml_num(SKIN))
    with open(path, "w") as f:
        f.write(text)


def make_state(args, wd, perturb=0.0):
    cmd = [sys.executable, MAKE_STATE, "--perturb", repr(perturb), "--n", str(args.n), "--seed", str(args.seed),
           "--radius", repr(RADIUS), "--density", repr(DENSITY), "--cylinder-radius", repr(CYL_RADIUS),
           "--height", repr(HEIGHT), "--rho-min", repr(args.rho_min), "--rho-max", repr(args.rho_max),
           "--near-wall-fraction", repr(args.near_wall_fraction), "--near-wall-width", repr(args.near_wall_width),
           "--csv", os.path.join(wd, "state.csv"), "--data", os.path.join(wd, "state.data")]
    subprocess.run(cmd, check=True)


# ----------------------------------------------------------------------------------------- LIGGGHTS

def run_liggghts(args, wd, coeff, count=True):
    pp, pw = coeff["pp"], coeff["pw"]
    var = {
        "DATA": "state.data", "NS": str(args.steps), "DT": repr(args.dt), "THERMO": str(args.thermo),
        "YM": repr(YOUNG), "NU": repr(POISSON),
        "EPP": repr(pp[0]), "EPW": repr(pw[0]), "MUPP": repr(pp[1]), "MUPW": repr(pw[1]),
        "MURPP": repr(pp[2]), "MURPW": repr(pw[2]), "COHPP": repr(COHESION), "COHPW": repr(COHESION),
        "ROLLW": args.rolling, "ROLLPP": "off", "RCYL": repr(CYL_RADIUS),
        "BF": "0" if args.no_body_force else "1", "OM2": repr(OMEGA * OMEGA), "A": repr(TANGENTIAL_RATIO),
        "RCUT": repr(CUTOFF), "SKIN": repr(SKIN), "REBUILD": "1" if args.rebuild_every_step else "0", "COUNT": "1" if (count and not args.no_count) else "0", "DUMPDIR": ".",
    }
    shutil.copy(DECK, os.path.join(wd, "in.slagdem-crosscheck"))
    cmd = [args.liggghts, "-in", "in.slagdem-crosscheck", "-log", "log.liggghts", "-screen", "none", "-nocite"]
    for k, v in var.items():
        cmd += ["-var", k, v]
    with open(os.path.join(wd, "liggghts.cmd"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    t0 = time.monotonic()
    r = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.monotonic() - t0
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-4000:])
        tail = open(os.path.join(wd, "log.liggghts")).read()[-3000:] if os.path.exists(os.path.join(wd, "log.liggghts")) else ""
        sys.exit("crosscheck: LIGGGHTS failed (exit %d); log tail:\n%s" % (r.returncode, tail))
    return parse_liggghts_log(os.path.join(wd, "log.liggghts")), dt


def parse_liggghts_log(path):
    """Thermo rows of the (single) run: {step: (atoms, ke, rke)}."""
    rows = {}
    inside = False
    with open(path) as f:
        for line in f:
            w = line.split()
            if not inside:
                if w[:4] == ["Step", "Atoms", "ke", "rke"]:
                    inside = True
                continue
            if line.startswith("Loop time"):
                break
            if len(w) != 4:
                continue
            try:
                rows[int(w[0])] = (int(w[1]), float(w[2]), float(w[3]))
            except ValueError:
                continue
    if not rows:
        sys.exit("crosscheck: no thermo rows found in %s" % path)
    return rows


def dump_snapshots(path, item):
    """Yield the lists of rows after 'ITEM: <item>' of each snapshot of a LAMMPS dump file."""
    if not os.path.exists(path):
        return
    cur = None
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM:"):
                if cur is not None:
                    yield cur
                    cur = None
                if line.startswith("ITEM: " + item):
                    cur = []
                continue
            if cur is not None and line.strip():
                cur.append(line.split())
    if cur is not None:
        yield cur


def count_contacts(wd):
    """Contacts in the sampled dumps: for each kind, (distinct contacts, peak, samples, per-sample counts).
    A contact counts once from the sample where it first appears until the sample where it is gone."""
    out = {}
    for name, path, item, key in (
            ("particle-particle", "pp.local", "ENTRIES", lambda r: tuple(sorted((int(float(r[0])), int(float(r[1])))))),
            ("particle-wall", "pw.dump", "ATOMS", lambda r: int(r[0]))):
        prev, new, peak, per_sample = set(), 0, 0, []
        for snap in dump_snapshots(os.path.join(wd, path), item):
            cur = set(key(r) for r in snap)
            new += len(cur - prev)
            peak = max(peak, len(cur))
            per_sample.append(len(cur))
            prev = cur
        out[name] = (new, peak, len(per_sample), per_sample)
    return out


# ----------------------------------------------------------------------------------------- slagdem

def run_slagdem(args, wd):
    out = os.path.join(wd, "slagdem")
    cmd = [os.path.abspath(args.slagdem), "run", "case.yaml", "--out", out, "--quiet", "--force"]
    t0 = time.monotonic()
    r = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.monotonic() - t0
    with open(os.path.join(wd, "slagdem.out"), "w") as f:
        f.write(" ".join(cmd) + "\n" + r.stdout)
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-4000:])
        sys.exit("crosscheck: slagdem failed (exit %d), see %s" % (r.returncode, os.path.join(wd, "slagdem.out")))
    contacts = {}
    return parse_energy_csv(os.path.join(out, "energy.csv"), contacts), contacts, dt


def parse_energy_csv(path, contacts=None):
    """{step: (KE_t, KE_r)}; if `contacts` is a dict, it is filled with {step: (pair_contacts,
    wall_contacts)} when those columns exist."""
    if not os.path.exists(path):
        sys.exit("crosscheck: slagdem wrote no %s" % path)
    with open(path) as f:
        header = [h.strip() for h in f.readline().strip().split(",")]
        need = ("step", "kinetic_energy_translational", "kinetic_energy_rotational")
        missing = [h for h in need if h not in header]
        if missing:
            sys.exit("crosscheck: %s lacks the column(s) %s (header: %s)" % (path, ", ".join(missing), ",".join(header)))
        i_s, i_t, i_r = (header.index(h) for h in need)
        i_c = (header.index("pair_contacts"), header.index("wall_contacts")) \
            if "pair_contacts" in header and "wall_contacts" in header else None
        rows = {}
        for line in f:
            w = line.strip().split(",")
            if len(w) < len(header):
                continue
            step = int(float(w[i_s]))
            rows[step] = (float(w[i_t]), float(w[i_r]))
            if i_c is not None and contacts is not None:
                contacts[step] = (int(float(w[i_c[0]])), int(float(w[i_c[1]])))
    return rows


# ----------------------------------------------------------------------------------------- compare

def rel(a, b):
    d = abs(a - b)
    s = max(abs(a), abs(b))
    return d / s if s > 0 else 0.0


def compare(lig, sla, tol, show=0, other="slagdem", fine=1e-10):
    """Per quantity: (largest relative difference, its step, first step above tol, first step above fine)."""
    steps = sorted(set(lig) & set(sla))
    res = {}
    for k, name in ((0, "translational"), (1, "rotational")):
        worst, worst_step, first, first_fine = 0.0, None, None, None
        for s in steps:
            r = rel(sla[s][k], lig[s][1 + k])
            if r > worst:
                worst, worst_step = r, s
            if first is None and r > tol:
                first = s
            if first_fine is None and r > fine:
                first_fine = s
        res[name] = (worst, worst_step, first, first_fine)
    if show:
        print("\n%8s  %24s %24s %9s  %24s %24s %9s" % ("step", "KE_t LIGGGHTS", "KE_t " + other, "rel",
                                                      "KE_r LIGGGHTS", "KE_r " + other, "rel"))
        for s in steps[:show]:
            print("%8d  %24.17g %24.17g %9.2e  %24.17g %24.17g %9.2e" % (
                s, lig[s][1], sla[s][0], rel(sla[s][0], lig[s][1]), lig[s][2], sla[s][1], rel(sla[s][1], lig[s][2])))
    return steps, res


def print_growth(lig, sla, steps, parts=10):
    """Largest relative difference in each of `parts` consecutive pieces of the window."""
    if not steps:
        return
    print("  %-19s %14s %14s" % ("steps", "max rel KE_t", "max rel KE_r"))
    n = len(steps)
    for p in range(parts):
        chunk = steps[p * n // parts:(p + 1) * n // parts]
        if not chunk:
            continue
        mt = max(rel(sla[s][0], lig[s][1]) for s in chunk)
        mr = max(rel(sla[s][1], lig[s][2]) for s in chunk)
        print("  %8d..%-8d  %14.3e %14.3e" % (chunk[0], chunk[-1], mt, mr))


def main(argv=None):
    args = parse_args(argv)
    if not (os.path.isfile(args.liggghts) and os.access(args.liggghts, os.X_OK)):
        print("crosscheck: LIGGGHTS not found (%s): skipped" % args.liggghts)
        return 77
    if not args.liggghts_only and args.self_check is None:
        if not args.slagdem:
            sys.exit("crosscheck: --slagdem PATH is required (or --liggghts-only)")
        if not (os.path.isfile(args.slagdem) and os.access(args.slagdem, os.X_OK)):
            sys.exit("crosscheck: slagdem binary not found: %s" % args.slagdem)
    coeff = REGIMES[args.regime]
    if args.steps is None:
        args.steps = DEFAULT_STEPS[args.regime]
    wd = os.path.abspath(args.workdir)
    os.makedirs(wd, exist_ok=True)
    for stale in ("pp.local", "pw.dump", "log.liggghts"):
        if os.path.exists(os.path.join(wd, stale)):
            os.remove(os.path.join(wd, stale))

    make_state(args, wd)
    write_case(os.path.join(wd, "case.yaml"), args, coeff, "state.csv")

    lig, t_lig = run_liggghts(args, wd, coeff)
    atoms = sorted(set(v[0] for v in lig.values()))
    print("LIGGGHTS: %d thermo rows, %.2f s wall (%.3g particle-steps/s), atoms %s"
          % (len(lig), t_lig, args.n * args.steps / t_lig, atoms))
    if atoms != [args.n]:
        print("crosscheck: LIGGGHTS lost atoms (expected %d throughout)" % args.n)
    counts = None
    if not args.no_count:
        c = counts = count_contacts(wd)
        for name, (new, peak, samples, _) in c.items():
            print("LIGGGHTS %-17s contacts: %d distinct (at most %d at once; sampled every %d steps, %d samples)"
                  % (name, new, peak, args.thermo, samples))
    if args.liggghts_only:
        return 0

    if args.self_check is not None:
        wd2 = os.path.join(wd, "self-check")
        os.makedirs(wd2, exist_ok=True)
        make_state(args, wd2, args.self_check)
        lig2, t2 = run_liggghts(args, wd2, coeff, count=False)
        sla = {s: (v[1], v[2]) for s, v in lig2.items()}
        print("LIGGGHTS (velocities, spins x (1 %+.1e)): %d thermo rows, %.2f s wall" % (args.self_check, len(sla), t2))
        other = "LIGGGHTS perturbed"
    else:
        sla, sla_contacts, t_sla = run_slagdem(args, wd)
        print("slagdem : %d energy rows, %.2f s wall (%.3g particle-steps/s)"
              % (len(sla), t_sla, args.n * args.steps / t_sla))
        other = "slagdem"
        if counts and sla_contacts:
            lig_steps = sorted(lig)  # the dumps are written at the thermo steps
            for k, name in ((0, "particle-particle"), (1, "particle-wall")):
                per = counts[name][3]
                pairs = [(per[i], sla_contacts[s][k]) for i, s in enumerate(lig_steps[:len(per)]) if s in sla_contacts]
                same = sum(a == b for a, b in pairs)
                print("contacts %-17s at the compared steps: same count in both codes at %d of %d"
                      % (name, same, len(pairs)))

    steps, res = compare(lig, sla, args.tol, args.show, other)
    only_l = sorted(set(lig) - set(sla))
    only_s = sorted(set(sla) - set(lig))
    if args.rebuild_every_step:
        other += " (LIGGGHTS rebuilding its neighbour list every step)"
    print("\nLIGGGHTS vs %s, regime %s (%s rolling, body force %s): %d rows compared, steps %s..%s every %d; tol %.1e"
          % (other, args.regime, args.rolling, "off" if args.no_body_force else "on", len(steps),
             steps[0] if steps else "-", steps[-1] if steps else "-", args.thermo, args.tol))
    if only_l or only_s:
        print("  steps only in LIGGGHTS: %d %s   only in slagdem: %d %s"
              % (len(only_l), only_l[:5], len(only_s), only_s[:5]))
    print("  %-16s %13s %9s %17s %17s  %s" % ("quantity", "max rel diff", "at step", "first step > tol",
                                               "first step > 1e-10", "verdict"))
    ok = bool(steps) and atoms == [args.n]
    for name, (worst, ws, first, first_fine) in res.items():
        good = first is None
        ok = ok and good
        print("  %-16s %13.3e %9s %17s %17s  %s" % ("KE " + name, worst, ws if ws is not None else "-",
                                                  first if first is not None else "none",
                                                  first_fine if first_fine is not None else "none",
                                                  "OK" if good else "FAIL"))
    print_growth(lig, sla, steps)
    print("crosscheck %s: %s" % (args.regime, "PASS" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

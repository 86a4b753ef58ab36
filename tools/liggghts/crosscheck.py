#!/usr/bin/python3
"""Cross-check slagdem against LIGGGHTS 3.8 on one body-force regime.

Both programs start from the same state (make_state.py: particles near the cylinder wall, moving
toward it, spinning), use the study's coefficients for the chosen regime (the study's Section 3) and
run the same steps. Compared (README.md, "What is checked"):

  * the translational and rotational kinetic energies every --thermo steps (relative, --tol);
  * every particle, matched by id, every --state-every steps and at the last step: position
    |dx|/R (--tol-x), velocity |dv|/max|v| (--tol-v), spin |dw|/max|w| (--tol-w);
  * the numbers of particle-particle and particle-wall contacts every --thermo steps (equal);
  * the steps and particles present: an energy row, contact sample or particle state that one
    program has and the other lacks is a failure.

  /usr/bin/python3 crosscheck.py --regime nsp-nsw --slagdem build/dem/slagdem \
      --steps 10000 --thermo 10 --workdir /tmp/xc-nsp-nsw [--tol 1e-6]

Exit status: 0 if everything agrees, 1 if not (or if a run failed), 77 if LIGGGHTS is not
installed (CTest: skipped).
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import struct
import sys
import time

import numpy as np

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

# Default windows (dt = 1e-8, the default state of 2000 particles), chosen so that round-off-sized
# differences stay far below the tolerances. Per-particle floor = slagdem against slagdem started from
# the state with every position, velocity and spin component x (1 + 1e-15 g) (--floor 1e-15), largest
# of |dx|/R, |dv|/max|v|, |dw|/max|w| over the window:
#   nsp-nsw 10000 steps: 3e-9    sp-nsw 10000: 4e-8    nsp-sw 1000: 1e-7    sp-sw 1200: 1e-7
#   nsp-sw  beyond ~1100 steps (the 4000-particle state) a 1e-15 difference reaches 1e-3 within 100
#           steps: the sticky wall's cdt torque (mu_r = 5e3) overshoots every step, and each time a
#           spin passes near zero its direction -- and the torque's -- is set by round-off.
#   sp-sw   both programs blow up at about step 1300-1400 (wall cdt with mu_r = 5e3 at dt = 1e-8;
#           the study used dt = 1e-10 for SP-SW), so its window ends before.
DEFAULT_STEPS = {"nsp-nsw": 10000, "sp-nsw": 10000, "nsp-sw": 1000, "sp-sw": 1200}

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

# Per-particle tolerances (README.md, "What is checked"): a position difference in particle radii, a
# velocity and a spin difference relative to the largest speed and the largest spin at that step.
TOL_X = 1e-6
TOL_V = 1e-6
TOL_W = 1e-6


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--regime", required=True, choices=sorted(REGIMES))
    p.add_argument("--slagdem", help="path to the slagdem binary (omit with --liggghts-only)")
    p.add_argument("--steps", type=int, default=None,
                   help="steps to run (default per regime: %s)" % ", ".join("%s %d" % kv for kv in sorted(DEFAULT_STEPS.items())))
    p.add_argument("--thermo", type=int, default=10, help="compare every THERMO steps (default 10)")
    p.add_argument("--workdir", required=True, help="folder for state, decks, logs and outputs")
    p.add_argument("--tol", type=float, default=1e-6, help="relative tolerance of the kinetic energies (default 1e-6)")
    p.add_argument("--state-every", type=int, default=None, metavar="K",
                   help="compare every particle every K steps and at the last step (K must divide --steps; "
                        "default --steps/5 when that is a whole number, else the last step only)")
    p.add_argument("--tol-x", type=float, default=TOL_X,
                   help="largest position difference of a particle, in particle radii (default %g)" % TOL_X)
    p.add_argument("--tol-v", type=float, default=TOL_V,
                   help="largest velocity difference of a particle, relative to the largest speed (default %g)" % TOL_V)
    p.add_argument("--tol-w", type=float, default=TOL_W,
                   help="largest spin difference of a particle, relative to the largest spin (default %g)" % TOL_W)
    p.add_argument("--slagdem-set", action="append", default=[], metavar="KEY=VALUE",
                   help="pass --set KEY=VALUE to slagdem only (repeatable): shows that the check fails on a "
                        "changed coefficient, e.g. interactions.particle-wall.friction=0.303")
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
    p.add_argument("--floor", type=float, default=None, metavar="EPS",
                   help="instead of LIGGGHTS, compare slagdem with slagdem started from the state with every position, "
                        "velocity and spin component multiplied by (1 + EPS g), g standard normal (--floor-runs seeds): "
                        "how far round-off-sized differences grow per particle in this window")
    p.add_argument("--floor-runs", type=int, default=3, help="perturbed runs of --floor (default 3)")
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
output: {{energy_every: {thermo}, frame_every_tstar: {frames}, checkpoint_every_tstar: 0}}
neighbor: {{skin: {skin}}}
""".format(regime=args.regime, rc=yaml_num(CYL_RADIUS), h=yaml_num(HEIGHT), rho=yaml_num(DENSITY),
           y=yaml_num(YOUNG), nu=yaml_num(POISSON), epp=yaml_num(pp[0]), mupp=yaml_num(pp[1]),
           murpp=yaml_num(pp[2]), epw=yaml_num(pw[0]), mupw=yaml_num(pw[1]), murpw=yaml_num(pw[2]),
           coh=yaml_num(COHESION), tangential=args.tangential, rolling=args.rolling, r=yaml_num(RADIUS), csv=csv_name, bf=bf,
           dt=yaml_num(args.dt), steps=args.steps, thermo=args.thermo, skin=yaml_num(SKIN),
           frames=yaml_num(frame_every_tstar(args)))
    with open(path, "w") as f:
        f.write(text)


def t_star(args):
    """slagdem's t* = sqrt(l*/a*), l* = R, a* = (1 + a) w^2 r' (0 without the body force)."""
    if args.no_body_force:
        return 0.0
    return math.sqrt(RADIUS / ((1.0 + TANGENTIAL_RATIO) * OMEGA * OMEGA * CUTOFF))


def frame_every_tstar(args):
    """output.frame_every_tstar that makes slagdem write a frame every --state-every steps (slagdem
    rounds the interval to whole steps); 0 (the last step only) without the body force, which has no t*."""
    ts = t_star(args)
    if ts == 0.0 or args.state_every >= args.steps:
        return 0.0
    return args.state_every * args.dt / ts


def state_steps(args):
    """The steps at which both programs write every particle's state."""
    if frame_every_tstar(args) == 0.0:
        return [args.steps]
    return list(range(0, args.steps + 1, args.state_every))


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
        "RCUT": repr(CUTOFF), "SKIN": repr(SKIN), "REBUILD": "1" if args.rebuild_every_step else "0",
        "COUNT": "1" if (count and not args.no_count) else "0", "DUMPDIR": ".",
        "STATE": "1", "STATEEVERY": str(args.state_every if frame_every_tstar(args) > 0.0 else args.steps),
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


def read_liggghts_states(path):
    """{step: state} from the deck's state dump (id x y z vx vy vz omegax omegay omegaz radius)."""
    out = {}
    for step, rows in dump_snapshots(path, "ATOMS"):
        a = np.array(rows, dtype=float)
        if a.size == 0:
            a = a.reshape(0, 11)
        out[step] = make_particle_state(a[:, 0].astype(np.int64), a[:, 1:4], a[:, 4:7], a[:, 7:10], a[:, 10])
    return out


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
    """Yield (timestep, rows after 'ITEM: <item>') for each snapshot of a LAMMPS dump file."""
    if not os.path.exists(path):
        return
    cur, step, want_step = None, None, False
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM:"):
                if cur is not None:
                    yield step, cur
                    cur = None
                want_step = line.startswith("ITEM: TIMESTEP")
                if line.startswith("ITEM: " + item):
                    cur = []
                continue
            if want_step:
                step, want_step = int(line.split()[0]), False
                continue
            if cur is not None and line.strip():
                cur.append(line.split())
    if cur is not None:
        yield step, cur


def count_contacts(wd):
    """Contacts in the sampled dumps: for each kind, (distinct contacts, peak, samples, {step: count}).
    A contact counts once from the sample where it first appears until the sample where it is gone."""
    out = {}
    for name, path, item, key in (
            ("particle-particle", "pp.local", "ENTRIES", lambda r: tuple(sorted((int(float(r[0])), int(float(r[1])))))),
            ("particle-wall", "pw.dump", "ATOMS", lambda r: int(r[0]))):
        prev, new, peak, per_step = set(), 0, 0, {}
        for step, snap in dump_snapshots(os.path.join(wd, path), item):
            cur = set(key(r) for r in snap)
            new += len(cur - prev)
            peak = max(peak, len(cur))
            per_step[step] = len(cur)
            prev = cur
        out[name] = (new, peak, len(per_step), per_step)
    return out


# ----------------------------------------------------------------------------------------- slagdem

def run_slagdem(args, wd):
    out = os.path.join(wd, "slagdem")
    cmd = [os.path.abspath(args.slagdem), "run", "case.yaml", "--out", out, "--quiet", "--force"]
    for kv in args.slagdem_set:
        cmd += ["--set", kv]
    t0 = time.monotonic()
    r = subprocess.run(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.monotonic() - t0
    with open(os.path.join(wd, "slagdem.out"), "w") as f:
        f.write(" ".join(cmd) + "\n" + r.stdout)
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-4000:])
        sys.exit("crosscheck: slagdem failed (exit %d), see %s" % (r.returncode, os.path.join(wd, "slagdem.out")))
    contacts = {}
    return parse_energy_csv(os.path.join(out, "energy.csv"), contacts), contacts, read_slagdem_states(out, args.steps), dt


def make_particle_state(ids, x, v, w, r):
    """One program's particles at one step, sorted by id."""
    o = np.argsort(ids, kind="stable")
    return {"id": ids[o], "x": np.asarray(x, float)[o], "v": np.asarray(v, float)[o],
            "w": np.asarray(w, float)[o], "r": np.asarray(r, float)[o]}


VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt64": "<u8",
             "UInt32": "<u4", "Int8": "<i1", "UInt8": "<u1"}


def read_vtp(path):
    """The arrays of a slagdem frame (VTK PolyData, raw appended data, UInt64 block headers)."""
    with open(path, "rb") as f:
        data = f.read()
    i = data.index(b"<AppendedData")
    head = data[:i].decode("ascii", "replace")
    if 'header_type="UInt64"' not in head or 'byte_order="LittleEndian"' not in head:
        sys.exit("crosscheck: %s: expected raw little-endian appended data with UInt64 headers" % path)
    base = data.index(b"_", i) + 1
    arrays = {}
    for m in re.finditer(r"<DataArray\s([^>]*?)/?>", head):
        at = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        if at.get("format") != "appended":
            continue
        dt = np.dtype(VTK_TYPES[at["type"]])
        off = base + int(at["offset"])
        nbytes = struct.unpack_from("<Q", data, off)[0]
        a = np.frombuffer(data, dtype=dt, count=nbytes // dt.itemsize, offset=off + 8)
        nc = int(at.get("NumberOfComponents", "1"))
        arrays[at["Name"]] = a.reshape(-1, nc) if nc > 1 else a
    return arrays


def read_final_state_csv(path):
    with open(path) as f:
        header = [h.strip() for h in f.readline().split(",")]
        need = ("id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius")
        missing = [h for h in need if h not in header]
        if missing:
            sys.exit("crosscheck: %s lacks the column(s) %s" % (path, ", ".join(missing)))
        col = [header.index(h) for h in need]
        rows = [line.strip().split(",") for line in f if line.strip()]
    a = np.array([[float(r[c]) for c in col] for r in rows]).reshape(-1, len(need))
    return make_particle_state(a[:, 0].astype(np.int64), a[:, 1:4], a[:, 4:7], a[:, 7:10], a[:, 10])


def read_slagdem_states(out, last_step):
    """{step: state}: the VTK frames particles/frame-<step>.vtp, and final_state.csv for the last step."""
    states = {}
    pdir = os.path.join(out, "particles")
    for name in sorted(os.listdir(pdir)) if os.path.isdir(pdir) else []:
        m = re.fullmatch(r"frame-(\d+)\.vtp", name)
        if not m:
            continue
        a = read_vtp(os.path.join(pdir, name))
        states[int(m.group(1))] = make_particle_state(a["id"].astype(np.int64), a["Points"], a["velocity"],
                                                      a["omega"], a["radius"])
    final = os.path.join(out, "final_state.csv")
    if os.path.exists(final):
        fs = read_final_state_csv(final)
        fr = states.get(last_step)
        if fr is not None and not all(np.array_equal(fs[k], fr[k]) for k in ("id", "x", "v", "w", "r")):
            sys.exit("crosscheck: slagdem's final_state.csv differs from its last frame (step %d)" % last_step)
        states[last_step] = fs
    return states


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


QUANTITIES = (("x", "position", "|dx|/R"), ("v", "velocity", "|dv|/max|v|"), ("w", "spin", "|dw|/max|w|"))


def particle_differences(ref, oth):
    """The differences of the particles present in both states, matched by id: ({q: array}, common
    ids, indices into ref, indices into oth, ids only in ref, ids only in oth). Positions are compared
    across the periodic ends in z and scaled by each particle's radius; velocities and spins are scaled
    by the largest speed and the largest spin of ref at that step."""
    ids, ia, ib = np.intersect1d(ref["id"], oth["id"], assume_unique=True, return_indices=True)
    only_ref = np.setdiff1d(ref["id"], oth["id"])
    only_oth = np.setdiff1d(oth["id"], ref["id"])
    dx = oth["x"][ib] - ref["x"][ia]
    dx[:, 2] -= HEIGHT * np.round(dx[:, 2] / HEIGHT)
    vmax = float(np.max(np.linalg.norm(ref["v"], axis=1))) if len(ref["id"]) else 0.0
    wmax = float(np.max(np.linalg.norm(ref["w"], axis=1))) if len(ref["id"]) else 0.0
    d = {"x": np.linalg.norm(dx, axis=1) / ref["r"][ia],
         "v": np.linalg.norm(oth["v"][ib] - ref["v"][ia], axis=1) / (vmax if vmax > 0 else 1.0),
         "w": np.linalg.norm(oth["w"][ib] - ref["w"][ia], axis=1) / (wmax if wmax > 0 else 1.0)}
    return d, ids, ia, ib, only_ref, only_oth, vmax, wmax


def compare_states(ref, oth, steps, tols, other="slagdem"):
    """Compare every particle at each of `steps`; print a table; return (ok, worst {q: (value, step, id)})."""
    ok = True
    worst = {q: (0.0, None, None) for q, _, _ in QUANTITIES}
    missing = [s for s in steps if s not in ref or s not in oth]
    if missing:
        ok = False
        print("  particle states missing: LIGGGHTS lacks steps %s, %s lacks steps %s"
              % ([s for s in steps if s not in ref][:8], other, [s for s in steps if s not in oth][:8]))
    print("  %8s %7s  %24s %24s %24s   %s" % ("step", "matched", "max |dx|/R (id)", "max |dv|/max|v| (id)",
                                            "max |dw|/max|w| (id)", "max|v| [m/s], max|w| [rad/s]"))
    detail = {}
    for s in steps:
        if s not in ref or s not in oth:
            continue
        d, ids, ia, ib, only_ref, only_oth, vmax, wmax = particle_differences(ref[s], oth[s])
        cells = []
        for q, _, _ in QUANTITIES:
            if len(ids) == 0:
                cells.append("%24s" % "-")
                continue
            k = int(np.argmax(d[q]))
            val, pid = float(d[q][k]), int(ids[k])
            cells.append("%13.3e (%8d)" % (val, pid))
            if val > worst[q][0] or worst[q][1] is None:
                worst[q] = (val, s, pid)
                detail[q] = (s, pid, ref[s], ia[k], oth[s], ib[k], vmax, wmax)
            if not val <= tols[q]:  # NaN fails too
                ok = False
        print("  %8d %7d  %s   %.4g, %.4g" % (s, len(ids), " ".join(cells), vmax, wmax))
        if len(only_ref) or len(only_oth):
            ok = False
            print("           particles only in LIGGGHTS: %d %s   only in %s: %d %s"
                  % (len(only_ref), list(only_ref[:5]), other, len(only_oth), list(only_oth[:5])))
    # the particle farthest outside its tolerance (or closest to it), both programs' values
    if detail:
        q = max(detail, key=lambda q: worst[q][0] / tols[q])
        s, pid, a, i, b, j, vmax, wmax = detail[q]
        rho = math.hypot(a["x"][i][0], a["x"][i][1])
        print("  worst particle: id %d at step %d, %s %s = %.3e (%.2g x its tolerance %.1e); "
              "(rho + R - R_cyl)/R = %.3g (> 0: touching the wall)"
              % (pid, s, dict((k, n) for k, n, _ in QUANTITIES)[q], dict((k, t) for k, _, t in QUANTITIES)[q],
                 worst[q][0], worst[q][0] / tols[q], tols[q], (rho + a["r"][i] - CYL_RADIUS) / a["r"][i]))
        for name, st, k in (("LIGGGHTS", a, i), (other, b, j)):
            print("    %-18s x %s  v %s  w %s" % (name, fmt_vec(st["x"][k]), fmt_vec(st["v"][k]), fmt_vec(st["w"][k])))
    return ok, worst


def fmt_vec(v):
    return "(" + ", ".join("%.17g" % c for c in v) + ")"


def compare_counts(counts, sla_contacts, other="slagdem"):
    """Contacts at every sampled step: both programs must have the same steps and the same counts."""
    ok = True
    for k, name in ((0, "particle-particle"), (1, "particle-wall")):
        lig_c = counts[name][3]
        sla_c = {s: c[k] for s, c in sla_contacts.items()}
        common = sorted(set(lig_c) & set(sla_c))
        only_l, only_s = sorted(set(lig_c) - set(sla_c)), sorted(set(sla_c) - set(lig_c))
        diff = [(s, lig_c[s], sla_c[s]) for s in common if lig_c[s] != sla_c[s]]
        good = bool(common) and not diff and not only_l and not only_s
        ok = ok and good
        print("  contacts %-17s equal at %d of %d sampled steps%s%s  %s"
              % (name, len(common) - len(diff), len(common),
                 "; first differences (step, LIGGGHTS, %s): %s" % (other, diff[:4]) if diff else "",
                 "; samples only in LIGGGHTS %s, only in %s %s" % (only_l[:5], other, only_s[:5])
                 if only_l or only_s else "", "OK" if good else "FAIL"))
    return ok


def perturb_csv(src, dst, eps, seed):
    """Copy a particle CSV with x, y, z, vx, vy, vz, wx, wy, wz each multiplied by (1 + eps g)."""
    rng = np.random.default_rng(seed)
    with open(src) as f:
        lines = f.read().splitlines()
    out = [lines[0]]
    for line in lines[1:]:
        c = line.split(",")
        for k in range(1, 10):
            c[k] = "%.17g" % (float(c[k]) * (1.0 + eps * rng.standard_normal()))
        out.append(",".join(c))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


def round_off_floor(args, wd):
    """--floor: slagdem against slagdem from randomly perturbed states; the largest per-particle and
    kinetic-energy differences over the runs at each state step."""
    sla, _, ref, t = run_slagdem(args, wd)
    worst = {s: {q: 0.0 for q, _, _ in QUANTITIES} for s in ref}
    ke = [0.0, 0.0]
    for k in range(1, args.floor_runs + 1):
        wd2 = os.path.join(wd, "floor-%d" % k)
        os.makedirs(wd2, exist_ok=True)
        perturb_csv(os.path.join(wd, "state.csv"), os.path.join(wd2, "state.csv"), args.floor, k)
        shutil.copy(os.path.join(wd, "case.yaml"), os.path.join(wd2, "case.yaml"))
        sla2, _, st, _ = run_slagdem(args, wd2)
        for s in ref:
            if s in st:
                d = particle_differences(ref[s], st[s])[0]
                for q in worst[s]:
                    worst[s][q] = max(worst[s][q], float(np.max(d[q])) if len(d[q]) else 0.0)
        for s in set(sla) & set(sla2):
            ke[0] = max(ke[0], rel(sla[s][0], sla2[s][0]))
            ke[1] = max(ke[1], rel(sla[s][1], sla2[s][1]))
    print("\nslagdem against slagdem from the state with x, v, w x (1 + %.1e g), %d seeds, regime %s (%s rolling, "
          "tangential %s): largest differences" % (args.floor, args.floor_runs, args.regime, args.rolling, args.tangential))
    print("  %8s %14s %14s %14s" % ("step", "|dx|/R", "|dv|/max|v|", "|dw|/max|w|"))
    for s in sorted(worst):
        print("  %8d %14.3e %14.3e %14.3e" % (s, worst[s]["x"], worst[s]["v"], worst[s]["w"]))
    print("  largest over the window: |dx|/R %.3e, |dv|/max|v| %.3e, |dw|/max|w| %.3e; KE_t %.3e, KE_r %.3e"
          % (max(w["x"] for w in worst.values()), max(w["v"] for w in worst.values()),
             max(w["w"] for w in worst.values()), ke[0], ke[1]))
    return 0


def main(argv=None):
    args = parse_args(argv)
    if args.floor is not None:
        if not args.slagdem or not (os.path.isfile(args.slagdem) and os.access(args.slagdem, os.X_OK)):
            sys.exit("crosscheck: --floor needs --slagdem PATH")
    elif not (os.path.isfile(args.liggghts) and os.access(args.liggghts, os.X_OK)):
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
    if args.steps % args.thermo:
        sys.exit("crosscheck: --thermo (%d) must divide --steps (%d)" % (args.thermo, args.steps))
    if args.state_every is None:
        args.state_every = args.steps // 5 if args.steps % 5 == 0 and args.steps >= 5 else args.steps
    if args.state_every <= 0 or args.steps % args.state_every:
        sys.exit("crosscheck: --state-every (%d) must divide --steps (%d)" % (args.state_every, args.steps))
    tols = {"x": args.tol_x, "v": args.tol_v, "w": args.tol_w}
    wd = os.path.abspath(args.workdir)
    os.makedirs(wd, exist_ok=True)
    for stale in ("pp.local", "pw.dump", "state.dump", "log.liggghts"):
        if os.path.exists(os.path.join(wd, stale)):
            os.remove(os.path.join(wd, stale))

    make_state(args, wd)
    write_case(os.path.join(wd, "case.yaml"), args, coeff, "state.csv")
    if args.floor is not None:
        return round_off_floor(args, wd)

    t_start = time.monotonic()
    lig, t_lig = run_liggghts(args, wd, coeff)
    lig_states = read_liggghts_states(os.path.join(wd, "state.dump"))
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

    sla_contacts = None
    if args.self_check is not None:
        wd2 = os.path.join(wd, "self-check")
        os.makedirs(wd2, exist_ok=True)
        for stale in ("state.dump", "log.liggghts"):
            if os.path.exists(os.path.join(wd2, stale)):
                os.remove(os.path.join(wd2, stale))
        make_state(args, wd2, args.self_check)
        lig2, t2 = run_liggghts(args, wd2, coeff, count=False)
        sla = {s: (v[1], v[2]) for s, v in lig2.items()}
        sla_states = read_liggghts_states(os.path.join(wd2, "state.dump"))
        print("LIGGGHTS (velocities, spins x (1 %+.1e)): %d thermo rows, %.2f s wall" % (args.self_check, len(sla), t2))
        other = "LIGGGHTS perturbed"
    else:
        sla, sla_contacts, sla_states, t_sla = run_slagdem(args, wd)
        print("slagdem : %d energy rows, %.2f s wall (%.3g particle-steps/s)%s"
              % (len(sla), t_sla, args.n * args.steps / t_sla,
                 "; slagdem only: --set " + " --set ".join(args.slagdem_set) if args.slagdem_set else ""))
        other = "slagdem"

    if args.rebuild_every_step:
        other_long = other + " (LIGGGHTS rebuilding its neighbour list every step)"
    else:
        other_long = other
    ok = atoms == [args.n]

    # 1. kinetic energies every --thermo steps; a row in one program only fails
    steps, res = compare(lig, sla, args.tol, args.show, other)
    only_l = sorted(set(lig) - set(sla))
    only_s = sorted(set(sla) - set(lig))
    print("\nLIGGGHTS vs %s, regime %s (%s rolling, body force %s, slagdem tangential %s)"
          % (other_long, args.regime, args.rolling, "off" if args.no_body_force else "on", args.tangential))
    print("kinetic energies: %d rows compared, steps %s..%s every %d; tol %.1e (relative)"
          % (len(steps), steps[0] if steps else "-", steps[-1] if steps else "-", args.thermo, args.tol))
    if only_l or only_s:
        ok = False
        print("  energy rows only in LIGGGHTS: %d %s   only in %s: %d %s  FAIL"
              % (len(only_l), only_l[:5], other, len(only_s), only_s[:5]))
    ok = ok and bool(steps)
    print("  %-16s %13s %9s %17s %17s  %s" % ("quantity", "max rel diff", "at step", "first step > tol",
                                               "first step > 1e-10", "verdict"))
    for name, (worst, ws, first, first_fine) in res.items():
        good = first is None
        ok = ok and good
        print("  %-16s %13.3e %9s %17s %17s  %s" % ("KE " + name, worst, ws if ws is not None else "-",
                                                  first if first is not None else "none",
                                                  first_fine if first_fine is not None else "none",
                                                  "OK" if good else "FAIL"))
    print_growth(lig, sla, steps)

    # 2. every particle at the state steps
    st = state_steps(args)
    print("every particle, matched by id, at steps %s: tol |dx|/R %.1e, |dv|/max|v| %.1e, |dw|/max|w| %.1e"
          % (st if len(st) <= 8 else "%s..%s every %d" % (st[0], st[-1], args.state_every),
             tols["x"], tols["v"], tols["w"]))
    p_ok, pworst = compare_states(lig_states, sla_states, st, tols, other)
    ok = ok and p_ok
    for q, name, label in QUANTITIES:
        val, s, pid = pworst[q]
        print("  %-16s %13.3e  at step %s, particle %s  %s" % (name + " " + label, val, s, pid,
                                                             "OK" if val <= tols[q] else "FAIL"))

    # 3. contact counts at every --thermo step
    if counts is not None and sla_contacts is not None:
        print("contacts (LIGGGHTS: compute pair/gran/local and rho + R > R_cyl; slagdem: energy.csv), must be equal:")
        ok = compare_counts(counts, sla_contacts, other) and ok
    elif counts is not None:
        print("contacts: not compared (the perturbed LIGGGHTS run writes no contact dumps)")
    print("crosscheck %s: %s (%.1f s)" % (args.regime, "PASS" if ok else "FAIL", time.monotonic() - t_start))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

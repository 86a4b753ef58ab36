#!/usr/bin/python3
"""Generate a reproducible initial state for the slagdem <-> LIGGGHTS cross-check.

N spheres (default 1000, R = 1e-4 m, density 1100 kg/m^3) are placed without overlap
(periodic images in z included) in an annulus close to the wall of the cylinder of radius
0.02 m, inside a periodic slice z in [0, H).  Every sphere gets a velocity of 1-3 m/s whose
direction leans toward the wall and a random spin of 1e3-1e4 rad/s, so that within a few
thousand steps of 1e-8 s there are many particle-wall AND particle-particle collisions.

Two files are written from the same numbers (all printed with %.17g):
  * a slagdem particle CSV  (id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material)
  * a LIGGGHTS data file    (atom_style granular: Atoms "id type diameter density x y z",
                             Velocities "id vx vy vz wx wy wz"; type 1 = particle, 2 = wall)

Usage:
  /usr/bin/python3 make_state.py --csv state.csv --data state.data [--n 1000] [--seed 12345] ...
"""
import argparse
import math
import sys

import numpy as np


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=1000, help="number of particles (default 1000)")
    p.add_argument("--radius", type=float, default=1.0e-4, help="particle radius [m]")
    p.add_argument("--density", type=float, default=1100.0, help="particle density [kg/m^3]")
    p.add_argument("--cylinder-radius", type=float, default=0.02, help="cylinder radius [m]")
    p.add_argument("--rho-min", type=float, default=0.0185,
                   help="smallest radial position of a centre [m] (default 0.0185, below the 0.019 cut-off)")
    p.add_argument("--rho-max", type=float, default=0.0198,
                   help="largest radial position of a centre [m] (default 0.0198)")
    p.add_argument("--near-wall-fraction", type=float, default=0.0,
                   help="fraction of the particles placed first in the outer band [rho_max - near_wall_width, rho_max]")
    p.add_argument("--near-wall-width", type=float, default=2.0e-4,
                   help="radial width of that outer band [m]")
    p.add_argument("--height", type=float, default=0.001, help="periodic slice height H, z in [0,H) [m]")
    p.add_argument("--vmin", type=float, default=1.0, help="smallest initial speed [m/s]")
    p.add_argument("--vmax", type=float, default=3.0, help="largest initial speed [m/s]")
    p.add_argument("--wall-bias", type=float, default=1.0,
                   help="direction = bias*e_rho + random unit vector (>=1: never moving away from the wall)")
    p.add_argument("--wmin", type=float, default=1.0e3, help="smallest spin magnitude [rad/s]")
    p.add_argument("--wmax", type=float, default=1.0e4, help="largest spin magnitude [rad/s]")
    p.add_argument("--seed", type=int, default=12345, help="random seed (numpy PCG64)")
    p.add_argument("--max-attempts", type=int, default=2000000, help="placement attempts before giving up")
    p.add_argument("--perturb", type=float, default=0.0,
                   help="multiply every velocity and spin by (1 + PERTURB) after drawing them (round-off sensitivity tests)")
    p.add_argument("--csv", default="state.csv", help="slagdem particle CSV to write")
    p.add_argument("--data", default="state.data", help="LIGGGHTS data file to write")
    p.add_argument("--material", default="particle", help="material name written to the CSV")
    return p.parse_args(argv)


def random_unit_vectors(rng, n):
    u = rng.standard_normal((n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    return u


def place(args, rng):
    """Random sequential addition in the annulus, checked with a cell list (periodic in z)."""
    R = args.radius
    H = args.height
    dmin2 = (2.0 * R) ** 2
    if args.rho_max + R >= args.cylinder_radius:
        sys.exit("make_state: rho_max + radius must stay inside the cylinder (no initial wall contact)")
    if args.rho_min >= args.rho_max:
        sys.exit("make_state: rho_min must be smaller than rho_max")
    cell = 2.0 * R
    nz = max(1, int(math.floor(H / cell)))
    cz = H / nz
    cells = {}
    pos = np.empty((args.n, 3))
    placed = 0
    attempts = 0
    n_near = int(round(args.near_wall_fraction * args.n))
    rho_near = max(args.rho_min, args.rho_max - args.near_wall_width)
    while placed < args.n:
        lo = rho_near if placed < n_near else args.rho_min
        r2lo, r2hi = lo ** 2, args.rho_max ** 2
        attempts += 1
        if attempts > args.max_attempts:
            sys.exit("make_state: could place only %d of %d particles in the annulus" % (placed, args.n))
        rho = math.sqrt(r2lo + (r2hi - r2lo) * rng.random())
        th = 2.0 * math.pi * rng.random()
        z = H * rng.random()
        x, y = rho * math.cos(th), rho * math.sin(th)
        ix, iy, iz = int(math.floor(x / cell)), int(math.floor(y / cell)), int(math.floor(z / cz)) % nz
        ok = True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for k in cells.get((ix + dx, iy + dy, (iz + dz) % nz), ()):
                        px, py, pz = pos[k]
                        ddz = z - pz
                        ddz -= H * round(ddz / H)
                        if (x - px) ** 2 + (y - py) ** 2 + ddz ** 2 <= dmin2:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if not ok:
            continue
        pos[placed] = (x, y, z)
        cells.setdefault((ix, iy, iz), []).append(placed)
        placed += 1
    return pos


def make_state(args):
    rng = np.random.default_rng(args.seed)
    pos = place(args, rng)
    n = args.n
    rho = np.hypot(pos[:, 0], pos[:, 1])
    erho = np.column_stack((pos[:, 0] / rho, pos[:, 1] / rho, np.zeros(n)))
    d = args.wall_bias * erho + random_unit_vectors(rng, n)
    d /= np.linalg.norm(d, axis=1)[:, None]
    speed = args.vmin + (args.vmax - args.vmin) * rng.random(n)
    vel = d * speed[:, None]
    wmag = args.wmin + (args.wmax - args.wmin) * rng.random(n)
    omega = random_unit_vectors(rng, n) * wmag[:, None]
    if args.perturb:
        vel = vel * (1.0 + args.perturb)
        omega = omega * (1.0 + args.perturb)
    return pos, vel, omega


def g(v):
    return "%.17g" % v


def write_csv(path, args, pos, vel, omega):
    with open(path, "w") as f:
        f.write("id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n")
        for i in range(args.n):
            row = [str(i + 1)] + [g(v) for v in (*pos[i], *vel[i], *omega[i], args.radius)] + [args.material]
            f.write(",".join(row) + "\n")


def write_data(path, args, pos, vel, omega):
    half = args.cylinder_radius + 0.0005
    with open(path, "w") as f:
        f.write("LIGGGHTS data file written by slagdem tools/liggghts/make_state.py (seed %d)\n\n" % args.seed)
        f.write("%d atoms\n2 atom types\n\n" % args.n)
        f.write("%s %s xlo xhi\n%s %s ylo yhi\n%s %s zlo zhi\n\n" % (g(-half), g(half), g(-half), g(half), g(0.0), g(args.height)))
        f.write("Atoms\n\n")
        for i in range(args.n):
            f.write("%d 1 %s %s %s %s %s\n" % (i + 1, g(2.0 * args.radius), g(args.density), g(pos[i, 0]), g(pos[i, 1]), g(pos[i, 2])))
        f.write("\nVelocities\n\n")
        for i in range(args.n):
            f.write("%d %s\n" % (i + 1, " ".join(g(v) for v in (*vel[i], *omega[i]))))


def main(argv=None):
    args = parse_args(argv)
    pos, vel, omega = make_state(args)
    write_csv(args.csv, args, pos, vel, omega)
    write_data(args.data, args, pos, vel, omega)
    m = args.density * 4.0 / 3.0 * math.pi * args.radius ** 3
    ke = 0.5 * m * float(np.sum(vel * vel))
    rke = 0.5 * 0.4 * m * args.radius ** 2 * float(np.sum(omega * omega))
    print("make_state: %d particles, seed %d, rho in [%g, %g], z in [0, %g); KE_t = %.6e J, KE_r = %.6e J -> %s, %s"
          % (args.n, args.seed, args.rho_min, args.rho_max, args.height, ke, rke, args.csv, args.data))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Load balance of candidate domain decompositions on slagdem states.

For each state (a final_state.csv or a run's VTP frames) and each number of sub-domains K it
computes, for the decompositions a DEM code could use in the periodic cylinder,

  - z-slabs        K equal slabs of the periodic height
  - x-slabs        K equal slabs of the cylinder's width in x
  - grid           Px x Py equal boxes over the cylinder's square (Px*Py = K, as square as possible)
  - rcb            recursive coordinate bisection in x-y by particle count (median cuts along the
                   longer side of each box)
  - sectors        K equal azimuthal sectors about the axis
  - sectors-rebal  K azimuthal sectors whose boundaries are the particle-count quantiles of the
                   azimuth (what slagdem uses)

the imbalance max/mean of the particles per sub-domain, and the ghosts: particles of other
sub-domains within the cutoff c = 2 R_max + skin of a sub-domain (max over sub-domains of
ghosts/owned). A rank's work is about owned + ghosts, so the last column, max(owned + ghosts) /
mean(owned), is the slowdown against a perfect split.

  /usr/bin/python3 tools/parallel/decomposition_study.py STATE [STATE ...] [--ranks 2,3,4,8]
      [--skin 5e-5] [--cylinder-radius 0.02] [--height 0.001]

STATE: a particle CSV (header id,x,y,z,...) or a .vtp frame of a run folder.
"""
import argparse
import math
import os
import re
import sys

import numpy as np


def read_positions(path):
    if path.endswith(".vtp"):
        data = open(path, "rb").read()
        head_end = data.index(b"<AppendedData")
        head = data[:head_end].decode()
        m = re.search(r'Name="Points"[^>]*offset="(\d+)"', head)
        n = int(re.search(r'NumberOfPoints="(\d+)"', head).group(1))
        r = re.search(r'Name="radius"[^>]*offset="(\d+)"', head)
        base = data.index(b"_", head_end) + 1
        off = base + int(m.group(1)) + 8
        pos = np.frombuffer(data[off:off + 24 * n], dtype="<f8").reshape(n, 3)
        roff = base + int(r.group(1)) + 8
        rad = np.frombuffer(data[roff:roff + 8 * n], dtype="<f8")
        return pos.copy(), rad.copy()
    a = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding=None)
    pos = np.stack([a["x"], a["y"], a["z"]], axis=1).astype(float)
    return pos, a["radius"].astype(float)


def box_distance(p, lo, hi):
    d = np.maximum(0.0, np.maximum(lo[None, :] - p, p - hi[None, :]))
    return np.sqrt((d * d).sum(axis=1))


def ghosts_boxes(pos, owner, boxes, c):
    """boxes: list of (lo, hi) in x-y; ghosts of box k: particles of other boxes within c."""
    g = []
    for k, (lo, hi) in enumerate(boxes):
        d = box_distance(pos[:, :2], lo, hi)
        g.append(int(((d < c) & (owner != k)).sum()))
    return g


def wedge_distance(p, a, b):
    """Distance of x-y points p to the wedge of azimuths [a, b) (b - a <= 2 pi); 0 inside."""
    th = np.arctan2(p[:, 1], p[:, 0])
    inside = np.mod(th - a, 2 * math.pi) < np.mod(b - a, 2 * math.pi) if (b - a) < 2 * math.pi else np.ones(len(p), bool)
    out = np.full(len(p), np.inf)
    for t in (a, b):
        u = np.array([math.cos(t), math.sin(t)])
        s = p @ u
        perp = np.abs(p[:, 0] * u[1] - p[:, 1] * u[0])
        out = np.minimum(out, np.where(s >= 0, perp, np.hypot(p[:, 0], p[:, 1])))
    return np.where(inside, 0.0, out)


def sectors(pos, bounds, c):
    th = np.arctan2(pos[:, 1], pos[:, 0])
    K = len(bounds)
    owner = np.zeros(len(pos), int)
    for k in range(K):
        a, b = bounds[k], bounds[(k + 1) % K] + (2 * math.pi if k + 1 == K else 0.0)
        owner[np.mod(th - a, 2 * math.pi) < (b - a)] = k
    g = []
    for k in range(K):
        a, b = bounds[k], bounds[(k + 1) % K] + (2 * math.pi if k + 1 == K else 0.0)
        d = wedge_distance(pos[:, :2], a, b)
        g.append(int(((d < c) & (owner != k)).sum()))
    return owner, g


def rcb(pos, K):
    """Recursive bisection by count in x-y: returns owner and boxes."""
    R = 1.0
    boxes = []
    owner = np.zeros(len(pos), int)

    def split(idx, lo, hi, k0, k):
        if k == 1:
            owner[idx] = len(boxes)
            boxes.append((lo.copy(), hi.copy()))
            return
        ax = 0 if (hi[0] - lo[0]) >= (hi[1] - lo[1]) else 1
        kl = k // 2
        v = np.sort(pos[idx, ax])
        cut = v[int(len(v) * kl / k)] if len(v) else 0.5 * (lo[ax] + hi[ax])
        left = idx[pos[idx, ax] < cut]
        right = idx[pos[idx, ax] >= cut]
        hl, lr = hi.copy(), lo.copy()
        hl[ax] = cut
        lr[ax] = cut
        split(left, lo, hl, k0, kl)
        split(right, lr, hi, k0 + kl, k - kl)

    split(np.arange(len(pos)), np.array([-R, -R]), np.array([R, R]), 0, K)
    return owner, boxes


def study(pos, rad, K, args):
    c = 2 * rad.max() + args.skin
    Rc, H = args.cylinder_radius, args.height
    res = {}
    n = len(pos)
    # z slabs (periodic)
    z = np.mod(pos[:, 2], H)
    owner = np.minimum((z / H * K).astype(int), K - 1)
    g = []
    for k in range(K):
        lo, hi = k * H / K, (k + 1) * H / K
        d = np.minimum.reduce([np.maximum(0, np.maximum(lo - z, z - hi)), np.maximum(0, np.maximum(lo - (z + H), (z + H) - hi)),
                               np.maximum(0, np.maximum(lo - (z - H), (z - H) - hi))])
        g.append(int(((d < c) & (owner != k)).sum()))
    res["z-slabs"] = (owner, g)
    # x slabs
    owner = np.clip(((pos[:, 0] + Rc) / (2 * Rc) * K).astype(int), 0, K - 1)
    boxes = [(np.array([-Rc + 2 * Rc * k / K, -Rc]), np.array([-Rc + 2 * Rc * (k + 1) / K, Rc])) for k in range(K)]
    res["x-slabs"] = (owner, ghosts_boxes(pos, owner, boxes, c))
    # grid
    px = int(math.floor(math.sqrt(K)))
    while K % px:
        px -= 1
    py = K // px
    ix = np.clip(((pos[:, 0] + Rc) / (2 * Rc) * px).astype(int), 0, px - 1)
    iy = np.clip(((pos[:, 1] + Rc) / (2 * Rc) * py).astype(int), 0, py - 1)
    owner = iy * px + ix
    boxes = [(np.array([-Rc + 2 * Rc * i / px, -Rc + 2 * Rc * j / py]),
              np.array([-Rc + 2 * Rc * (i + 1) / px, -Rc + 2 * Rc * (j + 1) / py])) for j in range(py) for i in range(px)]
    res[f"grid {px}x{py}"] = (owner, ghosts_boxes(pos, owner, boxes, c))
    owner, boxes = rcb(pos[:, :2], K)
    res["rcb"] = (owner, ghosts_boxes(pos, owner, boxes, c))
    res["sectors"] = sectors(pos, [-math.pi + 2 * math.pi * k / K for k in range(K)], c)
    th = np.sort(np.arctan2(pos[:, 1], pos[:, 0]))
    b = [-math.pi] + [float(th[int(n * k / K)]) for k in range(1, K)]
    res["sectors-rebal"] = sectors(pos, b, c)
    rows = []
    for name, (owner, g) in res.items():
        cnt = np.bincount(owner, minlength=K)
        mean = n / K
        work = (cnt + np.array(g)).max() / mean
        gf = max(gk / max(1, ck) for gk, ck in zip(g, cnt))
        rows.append((name, cnt.max() / mean, gf, work))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("states", nargs="+")
    ap.add_argument("--ranks", default="2,3,4,8")
    ap.add_argument("--skin", type=float, default=5e-5)
    ap.add_argument("--cylinder-radius", type=float, default=0.02)
    ap.add_argument("--height", type=float, default=None, help="periodic height (default: from the z range, 1 mm or 10 mm)")
    args = ap.parse_args(argv)
    Ks = [int(k) for k in args.ranks.split(",")]
    print("| state | particles | K | decomposition | max/mean owned | max ghosts/owned | max(owned+ghosts)/mean |")
    print("|---|---|---|---|---|---|---|")
    for s in args.states:
        pos, rad = read_positions(s)
        h = args.height
        if h is None:
            h = 0.001 if pos[:, 2].max() <= 0.001 else 0.01
        a = argparse.Namespace(**vars(args))
        a.height = h
        for K in Ks:
            for name, imb, gf, work in study(pos, rad, K, a):
                print(f"| {os.path.relpath(s)} | {len(pos)} | {K} | {name} | {imb:.3f} | {gf:.3f} | {work:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Random non-overlapping scatterer centres for the paper's rough floor.

Random sequential addition (RSA) of N points in a periodic L x L square with
minimum (minimum-image) centre distance d, i.e. hard disks of diameter d, at
coverage N pi d^2 / (4 L^2) (paper: 4100 in 16 x 16, d = 0.2, 0.503; the RSA
jamming limit is about 0.547, so naive RSA slows down near the end).

Method (unbiased RSA, accelerated as in maximal Poisson-disk sampling):
  * a background grid of cells of side s <= d/sqrt(2) holds at most one centre
    per cell, so an overlap test looks at a 5 x 5 block of cells;
  * trial points are drawn uniformly from a set of "active" squares, all of the
    same size, whose union is a superset of the still-available area.  A square
    is dropped once a single existing disk of radius d covers all of it (all
    four corners within d of one centre).  Drawing uniformly from a superset of
    the available area and rejecting overlaps gives exactly the RSA
    distribution (each accepted point is uniform over the available area);
  * when most trials get rejected, every active square is split into four and
    covered children are dropped, which keeps the acceptance rate up.
Plain python3, no numpy; 4100 disks take well under a second.

Output (stdout or -o FILE): a LAMMPS data file for atom_style sphere holding
only the scatterers (type 2 of 2 types; type 1 = the grains, which the deck
creates itself), or with --xy a plain "x y" list.
"""
import argparse
import math
import random
import sys


def rsa(n, L, d, rng):
    ncell = int(math.floor(L / (d / math.sqrt(2.0))))  # cell side <= d/sqrt2
    ncell = max(ncell, 1)
    s = L / ncell
    reach = int(math.ceil(d / s))               # cells to look at either side
    grid = [-1] * (ncell * ncell)
    xs, ys = [], []
    d2 = d * d

    def mind2(x, y, cx, cy):
        """squared periodic distance from (x,y) to nearest centre near cell (cx,cy)"""
        best = float("inf")
        who = -1
        for ix in range(cx - reach, cx + reach + 1):
            jx = ix % ncell
            row = jx * ncell
            for iy in range(cy - reach, cy + reach + 1):
                k = grid[row + iy % ncell]
                if k >= 0:
                    dx = x - xs[k]
                    dx -= L * round(dx / L)
                    dy = y - ys[k]
                    dy -= L * round(dy / L)
                    r2 = dx * dx + dy * dy
                    if r2 < best:
                        best, who = r2, k
        return best, who

    def covered(x0, y0, a):
        """is the square [x0,x0+a]x[y0,y0+a] inside one exclusion disk?"""
        cx = int(((x0 + 0.5 * a) % L) / s) % ncell
        cy = int(((y0 + 0.5 * a) % L) / s) % ncell
        for ix in range(cx - reach - 1, cx + reach + 2):
            row = (ix % ncell) * ncell
            for iy in range(cy - reach - 1, cy + reach + 2):
                k = grid[row + iy % ncell]
                if k < 0:
                    continue
                ok = True
                for (px, py) in ((x0, y0), (x0 + a, y0), (x0, y0 + a), (x0 + a, y0 + a)):
                    dx = px - xs[k]
                    dx -= L * round(dx / L)
                    dy = py - ys[k]
                    dy -= L * round(dy / L)
                    if dx * dx + dy * dy >= d2:
                        ok = False
                        break
                if ok:
                    return True
        return False

    # active squares at the current level: list of lower-left corners, side a
    a = s
    active = [(i * s, j * s) for i in range(ncell) for j in range(ncell)]
    while len(xs) < n:
        if not active:
            raise RuntimeError("substrate jammed at %d of %d disks; try another seed"
                               % (len(xs), n))
        # a batch of trials at this level
        tries = 0
        fails = 0
        budget = 2 * len(active)
        while tries < budget and len(xs) < n and active:
            tries += 1
            idx = rng.randrange(len(active))
            x0, y0 = active[idx]
            x = x0 + a * rng.random()
            y = y0 + a * rng.random()
            x %= L
            y %= L
            cx = int(x / s) % ncell
            cy = int(y / s) % ncell
            r2, who = mind2(x, y, cx, cy)
            if r2 >= d2:
                xs.append(x)
                ys.append(y)
                grid[cx * ncell + cy] = len(xs) - 1
                # this square now contains a centre: its diagonal a*sqrt2 <= d, covered
                active[idx] = active[-1]
                active.pop()
            else:
                fails += 1
                if covered(x0, y0, a):
                    active[idx] = active[-1]
                    active.pop()
        if len(xs) >= n:
            break
        if fails > 0.5 * tries:
            # refine: split each active square into four, keep the uncovered ones
            a *= 0.5
            nxt = []
            for (x0, y0) in active:
                for (qx, qy) in ((x0, y0), (x0 + a, y0), (x0, y0 + a), (x0 + a, y0 + a)):
                    if not covered(qx, qy, a):
                        nxt.append((qx, qy))
            active = nxt
    return xs, ys


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-n", type=int, default=4100, help="number of scatterers (4100)")
    p.add_argument("-L", type=float, default=16.0, help="box side, cm (16)")
    p.add_argument("-d", type=float, default=0.2,
                   help="scatterer diameter = minimum centre distance, cm (0.2)")
    p.add_argument("--dmin", type=float, default=None,
                   help="minimum centre distance if different from -d")
    p.add_argument("--density", type=float, default=7.8,
                   help="density written for the scatterer atoms (irrelevant: they never move)")
    p.add_argument("--zlo", type=float, default=-0.3)
    p.add_argument("--zhi", type=float, default=1.1)
    p.add_argument("-s", "--seed", type=int, default=1)
    p.add_argument("--xy", action="store_true", help="write plain 'x y' lines instead")
    p.add_argument("-o", "--output", default="-")
    a = p.parse_args()
    dmin = a.dmin if a.dmin is not None else a.d
    rng = random.Random(a.seed)
    xs, ys = rsa(a.n, a.L, dmin, rng)

    out = sys.stdout if a.output == "-" else open(a.output, "w")
    cov = a.n * math.pi * a.d ** 2 / (4 * a.L ** 2)
    if a.xy:
        out.write("# %d scatterer centres, L = %.17g, dmin = %.17g, seed = %d, coverage %.4f\n"
                  % (a.n, a.L, dmin, a.seed, cov))
        for x, y in zip(xs, ys):
            out.write("%.17g %.17g\n" % (x, y))
    else:
        out.write("LAMMPS data file: %d scatterers, L %r, d %r, dmin %r, "
                  "seed %d, coverage %.4f (mksub.py)\n\n" % (a.n, a.L, a.d, dmin, a.seed, cov))
        out.write("%d atoms\n2 atom types\n\n" % a.n)
        out.write("0 %r xlo xhi\n0 %r ylo yhi\n%r %r zlo zhi\n\n"
                  % (a.L, a.L, a.zlo, a.zhi))
        out.write("Atoms # sphere\n\n")
        # atom_style sphere: id type diameter density x y z
        for i, (x, y) in enumerate(zip(xs, ys)):
            out.write("%d 2 %r %r %.17g %.17g 0\n" % (i + 1, a.d, a.density, x, y))
    if out is not sys.stdout:
        out.close()


if __name__ == "__main__":
    main()

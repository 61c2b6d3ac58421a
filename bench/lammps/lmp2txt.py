#!/usr/bin/python3
"""Convert paper.in's LAMMPS dump to our text trajectory format.

    lmp2txt.py PARAMS DUMP [-o OUT] [--check]

PARAMS is the 'key = value' file paper.in writes (dt, amplitude, freq, scene);
DUMP the 'dump custom id xu yu zu vx vy vz omegax omegay omegaz' file.

paper.in runs in the frame of the plates (fixed plates and scatterers,
gravity g - A w^2 sin(w t)), so z and vz are converted to the lab frame:
    t = step * dt,  z_lab = z + A sin(w t),  vz_lab = vz + A w cos(w t),
w = 2 pi f; z_lab is measured from the plates' mean floor level, the floor
being at z_floor(t) = A sin(w t).  x, y are unwrapped (xu, yu).  Particle ids
are the LAMMPS grain ids in increasing order, renumbered 0..N-1.
Output: '#' header with '# key = value' scene parameters, last header line
'# columns: t id x y z vx vy vz wx wy wz', then one line per particle per
frame, numbers with %.17g.  --check prints sanity statistics to stderr.
"""
import argparse
import math
import re
import sys


def num(s):
    """a parameter as a short exact decimal: 16.0 -> 16, 7.1e-07 -> 7.1e-7"""
    x = float(s)
    r = repr(x)
    if r.endswith(".0"):
        r = r[:-2]
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m.group(1) == "-" else "") + m.group(2), r)


def read_params(path):
    p = {}
    for line in open(path):
        if "=" in line:
            k, v = line.split("=", 1)
            p[k.strip()] = v.strip()
    return p


def substrate_info(path):
    """count and diameter of the scatterers in the substrate data file"""
    n = 0
    diam = None
    in_atoms = False
    for line in open(path):
        f = line.split("#")[0].split()
        if not f:
            continue
        if f[0] == "Atoms":
            in_atoms = True
            continue
        if in_atoms:
            if not f[0].isdigit():
                break
            n += 1
            d = float(f[2])
            if diam is None:
                diam = d
            elif d != diam:
                raise SystemExit("substrate has scatterers of different diameters")
    return n, diam


def frames(path):
    """yield (step, rows) per snapshot; rows = list of field lists, sorted by id"""
    with open(path) as fh:
        while True:
            line = fh.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                raise SystemExit("unexpected dump line: " + line)
            step = int(fh.readline())
            assert fh.readline().startswith("ITEM: NUMBER OF ATOMS")
            n = int(fh.readline())
            assert fh.readline().startswith("ITEM: BOX BOUNDS")
            for _ in range(3):
                fh.readline()
            cols = fh.readline().split()[2:]
            if cols != ["id", "xu", "yu", "zu", "vx", "vy", "vz", "omegax", "omegay", "omegaz"]:
                raise SystemExit("unexpected dump columns: %s" % cols)
            rows = [fh.readline().split() for _ in range(n)]
            rows.sort(key=lambda r: int(r[0]))
            yield step, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("params")
    ap.add_argument("dump")
    ap.add_argument("-o", "--output", default="-")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()

    p = read_params(a.params)
    dt = float(p["dt"])
    A = float(p["amplitude"])
    f = float(p["freq"])
    w = 2 * math.pi * f
    h = float(p["gap"])
    R = float(p["sigma"]) / 2
    nsub, dsub = substrate_info(p["substrate"])

    out = sys.stdout if a.output == "-" else open(a.output, "w")
    W = out.write
    W("# granular trajectory: vertically shaken quasi-2D granular gas (doc/model.md)\n")
    W("# produced by LAMMPS (29 Sep 2021, pair granular) via bench/lammps/paper.in;\n")
    W("# run in the plates' frame, z and vz converted here to the lab frame\n")
    for key, val in (("L", num(p["L"])), ("n", str(int(float(p["n"])))),
                     ("sigma", num(p["sigma"])), ("density", num(p["density"])),
                     ("gap", num(p["gap"])), ("freq", num(p["freq"])),
                     ("amplitude", num(p["amplitude"])), ("gravity", num(p["gravity"])),
                     ("tn", num(p["tn"])), ("en", num(p["en"])),
                     ("en-scatterer", num(p["en-scatterer"])), ("en-plate", num(p["en-plate"])),
                     ("mu", num(p["mu"])), ("dt", num(p["dt"])),
                     ("n-scatterers", str(nsub)), ("scatterer-diameter", num(dsub)),
                     ("engine", "lammps")):
        W("# %s = %s\n" % (key, val))
    W("# lammps run: seed %s, substrate %s, transient %s s before the first frame,\n"
      % (p["seed"], p["substrate"], num(p["transient"])))
    W("# mu scatterer/floor/ceiling %s/%s/%s, friction regularisation %s (0: pure Coulomb)\n"
      % (p["mu-scatterer"], p["mu-floor"], p["mu-ceiling"], p["friction-regularisation"]))
    W("# columns: t id x y z vx vy vz wx wy wz\n")

    nfr = 0
    ids0 = None
    bad = 0
    T_sum = 0.0
    T_min, T_max = float("inf"), 0.0
    zmin = zmax = None   # plate-frame extremes
    t0 = t1 = None
    for step, rows in frames(a.dump):
        ids = [r[0] for r in rows]
        if ids0 is None:
            ids0 = ids
        elif ids != ids0:
            raise SystemExit("frame at step %d has a different set of ids" % step)
        t = step * dt
        s, c = A * math.sin(w * t), A * w * math.cos(w * t)
        tt = "%.17g" % t
        Tf = 0.0
        for k, r in enumerate(rows):
            x, y, z, vx, vy, vz, ox, oy, oz = (float(v) for v in r[1:])
            if a.check:
                vals = (x, y, z, vx, vy, vz, ox, oy, oz)
                if any(math.isnan(v) or math.isinf(v) for v in vals):
                    bad += 1
                zmin = z if zmin is None else min(zmin, z)
                zmax = z if zmax is None else max(zmax, z)
                Tf += vx * vx + vy * vy
            W("%s %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n"
              % (tt, k, x, y, z + s, vx, vy, vz + c, ox, oy, oz))
        if a.check:
            Tf /= len(rows)
            T_sum += Tf
            T_min, T_max = min(T_min, Tf), max(T_max, Tf)
        nfr += 1
        t0 = t if t0 is None else t0
        t1 = t
    if out is not sys.stdout:
        out.close()
    msg = "lmp2txt: %d frames of %d grains, t = %.6f .. %.6f s" % (nfr, len(ids0 or []), t0 or 0, t1 or 0)
    print(msg, file=sys.stderr)
    if a.check:
        ok = bad == 0 and zmin >= R - 0.01 * R and zmax <= h - R + 0.01 * R
        print("check: non-finite values %d; plate-frame centre height %.5f .. %.5f cm "
              "(contact with floor/ceiling at %.3f / %.3f)" % (bad, zmin, zmax, R, h - R), file=sys.stderr)
        print("check: horizontal temperature <vx^2+vy^2> mean %.4g, per-frame %.4g .. %.4g cm^2/s^2"
              % (T_sum / max(nfr, 1), T_min, T_max), file=sys.stderr)
        print("check: %s" % ("OK" if ok and 1 <= T_sum / max(nfr, 1) <= 100 else "SUSPICIOUS"),
              file=sys.stderr)
        sys.exit(0 if ok else 2)


if __name__ == "__main__":
    main()

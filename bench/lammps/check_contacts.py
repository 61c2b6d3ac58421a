#!/usr/bin/python3
"""Check paper.in's contact conversion: run single collisions in LAMMPS
(collide.in, same coefficient block as paper.in) and compare with
contactref.py, an independent implementation of doc/model.md's contact law.

For each case it prints LAMMPS's outcome against
  ref-lammps : doc/model.md's law, integrated like fix nve/sphere (half-step
               velocity in the forces) with LAMMPS's torque lever (R - xi/2
               for grain-grain and grain-scatterer, R for the plates);
               must agree to rounding -- this tests kn, eta_n, x_gamma_t, mu;
  ref-model  : doc/model.md's law AND doc/model.md's integrator (full-step predictor),
               lever R -- the difference is the engines' discretisation;
  continuous : for head-on impacts, the exact clamped-model restitution.
Usage: check_contacts.py [workdir]   (needs /usr/bin/lmp)
"""
import math, os, subprocess, sys
here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
import contactref as ref

work = sys.argv[1] if len(sys.argv) > 1 else "/tmp/lammps-work/check"
os.makedirs(work, exist_ok=True)
env = dict(os.environ, OMPI_MCA_mtl="^ofi,psm", OMPI_MCA_btl="^ofi")


def lammps(kind, s1, s2, extra):
    out = os.path.join(work, "final.dump")
    args = ["lmp", "-in", os.path.join(here, "collide.in"), "-log", "none", "-screen",
            os.path.join(work, "screen.txt"), "-var", "kind", kind, "-var", "out", out]
    for pre, s in (("1", s1), ("2", s2)):
        for key, val in zip(("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"), s):
            args += ["-var", key + pre, repr(val)]
    for k, v in extra.items():
        args += ["-var", k, str(v)]
    subprocess.run(args, check=True, env=env, cwd=work)
    rows = [l.split() for l in open(out) if l.strip() and l.split()[0].isdigit()
            and len(l.split()) == 8]
    steps = 0
    for l in open(os.path.join(work, "screen.txt")):
        f = l.split()
        if len(f) == 2 and f[0].isdigit():
            steps += int(float(f[1]) > 0.5)
    st = {int(r[0]): [float(c) for c in r[2:]] for r in rows}
    return st, steps


def compare(name, kind, s1, s2=None, en=0.36, enp=0.878, mu=0.25, treg=0, nsteps=400,
            mu_other_plate=None):
    s2 = s2 or [2.0, 2.0, 0.0] + [0.0] * 6
    extra = dict(en=en, enp=enp, mu=mu, treg=treg, nsteps=nsteps)
    if mu_other_plate is not None:   # separate floor and ceiling fixes
        extra["mufl" if kind == "ceil" else "muce"] = mu_other_plate
    st, nin = lammps(kind, s1, s2, extra)
    e = en if kind in ("ss", "sh") else enp
    res = {}
    for label, integ, lever in (("ref-lammps", "lammps", "Rmd"), ("ref-model", "model", "R")):
        r = ref.collide(kind, s1[0:3], s1[3:6], s1[6:9], s2[0:3], s2[3:6], s2[6:9], en=e, mu=mu,
                        treg=(treg if treg > 0 else None), integ=integ, lever=lever, nmax=nsteps)
        res[label] = r
    got = st[1]
    print("== %s (%s, e_n %g, mu %g, treg %g): contact steps LAMMPS %d, ref-lammps %d, ref-model %d"
          % (name, kind, e, mu, treg, nin, res["ref-lammps"]["steps_in"], res["ref-model"]["steps_in"]))
    print("   LAMMPS     v1 = %s  w1 = %s" % (fmt(got[0:3]), fmt(got[3:6])))
    worst = 0.0
    for label in ("ref-lammps", "ref-model"):
        r = res[label]
        want = r["v1"] + r["w1"]
        scale = max(1e-300, max(abs(c) for c in s1[3:9]))
        err = max(abs(a - b) for a, b in zip(got, want)) / scale
        if kind == "ss":
            want2 = r["v2"] + r["w2"]
            err = max(err, max(abs(a - b) for a, b in zip(st[2], want2)) / scale)
        print("   %-10s v1 = %s  w1 = %s   max|diff|/max|initial| = %.2e"
              % (label, fmt(want[0:3]), fmt(want[3:6]), err))
        if label == "ref-lammps":
            worst = err
    return worst, got, res


def fmt(v):
    return "(" + ", ".join("%+.6f" % c for c in v) + ")"


R = ref.R
worst = 0.0
print("continuous clamped model: e_n 0.36 -> e_eff %.5f, force %.4f t_n, geometric contact %.4f t_n"
      % ref.analytic(0.36))
print("                          e_n 0.878 -> e_eff %.5f, force %.4f t_n, geometric contact %.4f t_n"
      % ref.analytic(0.878))
gap = 1e-4
# head-on, grain-grain, closing speed 100
w, got, res = compare("head-on grain-grain", "ss", [2 - R - gap, 2, 0.377, 50, 0, 0, 0, 0, 0],
                      [2 + R + gap, 2, 0.377, -50, 0, 0, 0, 0, 0])
print("   restitution LAMMPS %.5f" % (-(got[0] - (-got[0])) / 100.0)); worst = max(worst, w)
# head-on grain on scatterer (below it), speed 50
w, got, res = compare("head-on grain-scatterer", "sh", [2, 2, 0.32 + gap, 0, 0, -50, 0, 0, 0])
print("   restitution LAMMPS %.5f" % (got[2] / 50.0)); worst = max(worst, w)
w, got, res = compare("head-on floor", "floor", [2, 2, R + gap, 0, 0, -50, 0, 0, 0])
print("   restitution LAMMPS %.5f" % (got[2] / 50.0)); worst = max(worst, w)
w, got, res = compare("head-on ceiling", "ceil", [2, 2, 0.754 - R - gap, 0, 0, 50, 0, 0, 0])
print("   restitution LAMMPS %.5f" % (-got[2] / 50.0)); worst = max(worst, w)
# sliding throughout: dvx = -mu dvz exactly (lever does not enter v)
w, got, res = compare("sliding on floor", "floor", [2, 2, R + gap, 200, 30, -50, 0, 0, 0])
dvn = got[2] + 50; dvt = math.hypot(got[0] - 200, got[1] - 30)
print("   |dv_t|/dv_n = %.6f (mu = 0.25)" % (dvt / dvn)); worst = max(worst, w)
# reaches rolling during contact: pure Coulomb chatter, and the regularised law
w, got, res = compare("floor, sticks (pure Coulomb)", "floor", [2, 2, R + gap, 10, 0, -50, 0, 5, 0])
worst = max(worst, w)
w, got, res = compare("floor, sticks (treg 1)", "floor", [2, 2, R + gap, 10, 0, -50, 0, 5, 0], treg=1)
print("   contact-point slip after: %.3e cm/s" % (got[0] - R * got[4])); worst = max(worst, w)
# oblique grain-grain with spins
w, got, res = compare("oblique grain-grain with spin", "ss",
                      [2 - 0.3, 2 - 0.1, 0.40, 40, 10, -5, 30, -20, 50],
                      [2 + 0.3 - 0.3 + 0.0, 2 + 0.2, 0.36, -20, -5, 3, -10, 40, -60], nsteps=3000)
worst = max(worst, w)
u = [0.4, 0.3, math.sqrt(1 - 0.25)]
w, got, res = compare("oblique grain-scatterer with spin", "sh",
                      [2 + 0.3201 * u[0], 2 + 0.3201 * u[1], 0.3201 * u[2], -20, 5, -40, 10, 30, -5])
worst = max(worst, w)
w, got, res = compare("oblique ceiling, regularised (treg 0.5)", "ceil",
                      [2, 2, 0.754 - R - gap, 15, -12, 40, 5, 5, 5], treg=0.5)
worst = max(worst, w)
w, got, res = compare("oblique ceiling, own mu 0.1 (separate wall fixes)", "ceil",
                      [2, 2, 0.754 - R - gap, 15, -12, 40, 5, 5, 5], mu=0.1, mu_other_plate=0.25)
worst = max(worst, w)
w, got, res = compare("oblique floor, own mu 0 (separate wall fixes)", "floor",
                      [2, 2, R + gap, 15, -12, -40, 5, 5, 5], mu=0.0, mu_other_plate=0.25)
worst = max(worst, w)
w, got, res = compare("head-on grain-grain, e_n = 1", "ss", [2 - R - gap, 2, 0.377, 50, 0, 0, 0, 0, 0],
                      [2 + R + gap, 2, 0.377, -50, 0, 0, 0, 0, 0], en=1.0)
print("   restitution LAMMPS %.12f" % (-(got[0] - (-got[0])) / 100.0)); worst = max(worst, w)
print("WORST LAMMPS vs ref-lammps relative difference: %.2e" % worst)
sys.exit(0 if worst < 1e-9 else 1)

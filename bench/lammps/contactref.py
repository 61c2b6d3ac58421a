#!/usr/bin/python3
"""Independent reference for single collisions under doc/model.md's contact law.

Body 1 is a free sphere; body 2 is a free sphere ('ss'), a fixed scatterer
('sh', centre fixed) or a plate ('floor' at z=0, normal +z; 'ceil' at z=h,
normal -z).  Integrators: 'model' = doc/model.md velocity Verlet with a
full-step velocity predictor; 'lammps' = fix nve/sphere (half kick, drift,
force with the half-step velocity, half kick).  lever: 'R' (doc/model.md) or
'Rmd' (R - xi/2 for sphere-sphere and sphere-scatterer, R for the plates:
what LAMMPS 29Sep2021 pair granular and fix wall/gran granular do).
"""
import math, sys, json

sig = 0.44; R = sig / 2; rho = 7.8
m = rho * math.pi * sig ** 3 / 6; I = m * sig ** 2 / 10
sh = 0.2; h = 0.754
tn = 7.1e-5; dt = tn / 100


def consts(meff, en):
    l = math.log(en)
    return meff * (math.pi ** 2 + l * l) / tn ** 2, -2 * meff * l / tn


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def forces(kind, x1, v1, w1, x2, v2, w2, p, lever):
    """force and torque on body 1 and on body 2 (sphere only)"""
    k, g, mu, etat = p['k'], p['g'], p['mu'], p['etat']
    if kind == 'ss':
        d = [x1[i] - x2[i] for i in range(3)]; r = math.sqrt(dot(d, d))
        xi = sig - r
    elif kind == 'sh':
        d = [x1[i] - x2[i] for i in range(3)]; r = math.sqrt(dot(d, d))
        xi = (sig + sh) / 2 - r
    elif kind == 'floor':
        d = [0, 0, x1[2]]; r = x1[2]; xi = R - r
    else:
        d = [0, 0, x1[2] - h]; r = h - x1[2]; xi = R - r
    z = [0.0] * 3
    if xi <= 0:
        return z, z, z, z, 0.0
    n = [c / r for c in d] if kind in ('ss', 'sh') else ([0, 0, 1.0] if kind == 'floor' else [0, 0, -1.0])
    if kind == 'ss':
        wsum = [w1[i] + w2[i] for i in range(3)]
        vrel = [v1[i] - v2[i] for i in range(3)]
    else:
        wsum = w1[:]
        vrel = v1[:]
    rot = cross(wsum, n)
    vrel = [vrel[i] - R * rot[i] for i in range(3)]
    vn = dot(vrel, n)
    xidot = -vn
    Fn = max(0.0, k * xi + g * xidot)
    vt = [vrel[i] - vn * n[i] for i in range(3)]
    vtm = math.sqrt(dot(vt, vt))
    if vtm > 0 and Fn > 0:
        ft = min(etat * vtm, mu * Fn)
        Ft = [-ft * vt[i] / vtm for i in range(3)]
    else:
        Ft = [0.0] * 3
    F1 = [Fn * n[i] + Ft[i] for i in range(3)]
    arm = R if (lever == 'R' or kind in ('floor', 'ceil')) else R - xi / 2
    T = cross([-arm * c for c in n], Ft)
    return F1, T, [-c for c in F1], T[:], xi


def collide(kind, x1, v1, w1, x2=None, v2=None, w2=None, en=0.36, mu=0.25,
            treg=None, integ='model', lever='R', nmax=2000):
    meff = m / 2 if kind == 'ss' else m
    k, g = consts(meff, en)
    mt = m / 7 if kind == 'ss' else m / 3.5   # tangential effective mass
    etat = 1e3 * mt / dt if treg is None else treg * mt / dt
    p = dict(k=k, g=g, mu=mu, etat=etat)
    x2 = x2 or [0.0] * 3; v2 = v2 or [0.0] * 3; w2 = w2 or [0.0] * 3
    free2 = kind == 'ss'
    x1, v1, w1, x2, v2, w2 = map(list, (x1, v1, w1, x2, v2, w2))
    F1, T1, F2, T2, xi = forces(kind, x1, v1, w1, x2, v2, w2, p, lever)
    steps_in = 0
    for step in range(nmax):
        if integ == 'model':
            a1 = [c / m for c in F1]; al1 = [c / I for c in T1]
            a2 = [c / m for c in F2]; al2 = [c / I for c in T2]
            x1 = [x1[i] + v1[i] * dt + a1[i] * dt * dt / 2 for i in range(3)]
            vp1 = [v1[i] + a1[i] * dt for i in range(3)]; wp1 = [w1[i] + al1[i] * dt for i in range(3)]
            if free2:
                x2 = [x2[i] + v2[i] * dt + a2[i] * dt * dt / 2 for i in range(3)]
                vp2 = [v2[i] + a2[i] * dt for i in range(3)]; wp2 = [w2[i] + al2[i] * dt for i in range(3)]
            else:
                vp2, wp2 = v2, w2
            F1n, T1n, F2n, T2n, xi = forces(kind, x1, vp1, wp1, x2, vp2, wp2, p, lever)
            v1 = [v1[i] + (F1[i] + F1n[i]) / m * dt / 2 for i in range(3)]
            w1 = [w1[i] + (T1[i] + T1n[i]) / I * dt / 2 for i in range(3)]
            if free2:
                v2 = [v2[i] + (F2[i] + F2n[i]) / m * dt / 2 for i in range(3)]
                w2 = [w2[i] + (T2[i] + T2n[i]) / I * dt / 2 for i in range(3)]
            F1, T1, F2, T2 = F1n, T1n, F2n, T2n
        else:
            v1 = [v1[i] + F1[i] / m * dt / 2 for i in range(3)]
            w1 = [w1[i] + T1[i] / I * dt / 2 for i in range(3)]
            x1 = [x1[i] + v1[i] * dt for i in range(3)]
            if free2:
                v2 = [v2[i] + F2[i] / m * dt / 2 for i in range(3)]
                w2 = [w2[i] + T2[i] / I * dt / 2 for i in range(3)]
                x2 = [x2[i] + v2[i] * dt for i in range(3)]
            F1, T1, F2, T2, xi = forces(kind, x1, v1, w1, x2, v2, w2, p, lever)
            v1 = [v1[i] + F1[i] / m * dt / 2 for i in range(3)]
            w1 = [w1[i] + T1[i] / I * dt / 2 for i in range(3)]
            if free2:
                v2 = [v2[i] + F2[i] / m * dt / 2 for i in range(3)]
                w2 = [w2[i] + T2[i] / I * dt / 2 for i in range(3)]
        if xi > 0:
            steps_in += 1
    return dict(v1=v1, w1=w1, v2=v2, w2=w2, steps_in=steps_in)


def analytic(en, v0=1.0):
    """clamped linear spring-dashpot, head-on: (effective restitution, force
    duration / tn, geometric contact duration / tn)"""
    b = -math.log(en) / tn; w = math.pi / tn
    k_over_m = (math.pi ** 2 + math.log(en) ** 2) / tn ** 2; g_over_m = 2 * b
    xi = lambda t: v0 / w * math.exp(-b * t) * math.sin(w * t)
    xid = lambda t: v0 * math.exp(-b * t) * (math.cos(w * t) - b / w * math.sin(w * t))
    F = lambda t: k_over_m * xi(t) + g_over_m * xid(t)
    lo, hi = 0.5 * tn, tn
    for _ in range(200):
        mid = (lo + hi) / 2
        if F(mid) > 0: lo = mid
        else: hi = mid
    t0 = lo
    e = -xid(t0) / v0
    tgeo = t0 + xi(t0) / (-xid(t0))
    return e, t0 / tn, tgeo / tn


if __name__ == '__main__':
    for en in (0.36, 0.878, 0.66):
        print('analytic en=%g: e_eff=%.6f  force duration=%.4f tn  geometric=%.4f tn' % ((en,) + analytic(en)))

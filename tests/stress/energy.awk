# energy.awk -- the mechanical energy of every frame of a dump (columns t id
# x y z vx vy vz [wx wy wz]; plates still, floor at z = 0), prepended with
# model.awk.  Set with -v: N (grains), L, GAP, EN (grains and scatterers),
# ENP (plates), DT, SUBFILE (gframe dump --substrate text, optional) and MODE.
# E = sum of m v^2/2 + I w^2/2 + m g z + kappa xi^2/2 over grains and
# contacts (doc/model.md's kappa of each type).  For every frame it also sums
# E_c, the normal energy m_eff v_n^2/2 + kappa xi^2/2 of the contacts in
# progress, and for every contact not in progress at the previous frame
# adds K E_c to S1 (and (K E_c)^2 to S2), K = (pi dt/t_n)^2/2 (energy.sh).
# MODE conserve: the largest |E - E0| against S1 + Kc E_c + 1e-12 E0, Kc =
#   (w0 dt)^2/4, and the drift (mean of the last tenth of frames minus the
#   first tenth) against 5 sqrt(S2).
# MODE norise: the largest rise E(k+1) - E(k) against Kc (E_c(k) + E_c(k+1))
#   + 1e-12 E.
function img(d) { return d - L * int(d / L + (d >= 0 ? 0.5 : -0.5)) }
function cellof(a,   c) { a -= L * int(a / L); if (a < 0) a += L; c = int(a / CS); return c >= NC ? NC - 1 : c }
function contact(key, En) { cur[key] = 1; ec += En; if (!(key in prev)) { S1 += K * En; S2 += (K * En) ^ 2; ncoll++ } }
function frame(   i, j, E, dx, dy, dz, r, xi, vn, cx, cy, ax, ay, q, c, k, key) {
    E = 0; ec = 0; delete cur
    for (i = 0; i < N; i++) E += 0.5 * MASS * (vx[i] ^ 2 + vy[i] ^ 2 + vz[i] ^ 2) + 0.5 * INERTIA * (wx[i] ^ 2 + wy[i] ^ 2 + wz[i] ^ 2) + MASS * G * z[i]
    for (i = 0; i < N; i++) {
        for (j = i + 1; j < N; j++) {
            dx = img(x[i] - x[j]); dy = img(y[i] - y[j]); dz = z[i] - z[j]; r = sqrt(dx * dx + dy * dy + dz * dz)
            if (r < SIGMA) { xi = SIGMA - r; E += 0.5 * KS * xi * xi
                vn = ((vx[i] - vx[j]) * dx + (vy[i] - vy[j]) * dy + (vz[i] - vz[j]) * dz) / r
                contact(i " " j, 0.25 * MASS * vn * vn + 0.5 * KS * xi * xi) }
        }
        if (z[i] < RADIUS) { xi = RADIUS - z[i]; E += 0.5 * KP * xi * xi; contact(i " f", 0.5 * MASS * vz[i] ^ 2 + 0.5 * KP * xi * xi) }
        if (GAP - z[i] < RADIUS) { xi = RADIUS - GAP + z[i]; E += 0.5 * KP * xi * xi; contact(i " c", 0.5 * MASS * vz[i] ^ 2 + 0.5 * KP * xi * xi) }
        if (NSUB && z[i] < RC) {
            cx = cellof(x[i]); cy = cellof(y[i])
            for (ax = -1; ax <= 1; ax++) for (ay = -1; ay <= 1; ay++) {
                c = ((cx + ax + NC) % NC) * NC + (cy + ay + NC) % NC
                for (q = 1; q <= cnt[c]; q++) { k = cell[c, q]
                    dx = img(x[i] - sx[k]); dy = img(y[i] - sy[k]); r = sqrt(dx * dx + dy * dy + z[i] * z[i])
                    if (r < RC) { xi = RC - r; E += 0.5 * KH * xi * xi; vn = (vx[i] * dx + vy[i] * dy + vz[i] * z[i]) / r
                        contact(i " s" k, 0.5 * MASS * vn * vn + 0.5 * KH * xi * xi) } }
            }
        }
    }
    delete prev; for (key in cur) prev[key] = 1
    nf++
    if (nf == 1) E0 = E
    if (MODE == "conserve") {
        d = absv(E - E0); allow = S1 + KC * ec + 1e-12 * E0
        if (d > worst) { worst = d; wt = tt }
        if (d / allow > ratio) ratio = d / allow
        if (d > allow) bad++
        dev[nf] = E - E0
    } else if (nf > 1) {
        rise = E - Eprev; allow = KC * (ec + ecprev) + 1e-12 * E
        if (rise > worst) { worst = rise; wt = tt }
        if (rise > allow) bad++
    }
    Eprev = E; ecprev = ec
}
BEGIN {
    model_init(); nf = 0; ncoll = 0; bad = 0; worst = -1e300; ratio = 0; tt = "none"
    KS = kappa(MASS / 2, EN); KH = kappa(MASS, EN); KP = kappa(MASS, ENP)
    K = (PI * DT / TN) ^ 2 / 2; KC = (w0(EN < ENP ? EN : ENP) * DT) ^ 2 / 4
    NSUB = 0; NC = int(L / 0.4); CS = L / NC
    if (SUBFILE != "") while ((getline line < SUBFILE) > 0) {
        if (line ~ /^#/) continue
        split(line, f, " "); sx[NSUB] = f[2]; sy[NSUB] = f[3]; c = cellof(f[2]) * NC + cellof(f[3]); cell[c, ++cnt[c]] = NSUB; NSUB++
    }
}
/^#/ { next }
$1 != tt { if (tt != "none") frame(); tt = $1 }
{ i = $2; x[i] = $3; y[i] = $4; z[i] = $5; vx[i] = $6; vy[i] = $7; vz[i] = $8; wx[i] = $9 + 0; wy[i] = $10 + 0; wz[i] = $11 + 0 }
END {
    frame()
    if (MODE == "conserve") {
        k = int(nf / 10); a = 0; b = 0
        for (q = 1; q <= k; q++) { a += dev[q]; b += dev[nf - k + q] }
        drift = (b - a) / k
        printf "frames %d collisions %d E0 %.6g worst %.3g ratio %.3g S1 %.3g S2 %.3g drift %.3g bad %d at %s\n", nf, ncoll, E0, worst, ratio, S1, sqrt(S2), drift, bad, wt
    } else
        printf "frames %d E0 %.6g Eend %.6g rise %.3g bad %d at %s\n", nf, E0, Eprev, worst, bad, wt
}
